#pragma once
// Files and folders written whole or not at all (docs/cli.md, "Outputs").
//
// A file is written to a fresh temporary beside its target (mkstemp, so two
// outputs never share one) and renamed into place on commit(); without
// commit() (an error, an exception) the temporary is removed, and on
// SIGINT or SIGTERM the handler the CLI installs removes every temporary
// still open. A target that is a symbolic link is written through the
// link; one that is a device, a FIFO or a folder, or a file that may not be
// written, is refused.
#include <fstream>
#include <string>
#include <vector>

namespace cfcert {

class AtomicFile {
 public:
  // Throws IoError if the target is refused or the temporary cannot be made.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, closes and renames; throws IoError on any failure.
  void commit();

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes text to path atomically ("-" writes to standard output).
void write_file_atomically(const std::string& path, const std::string& text);

// Where an output would land (a symbolic link's target): the path to
// compare outputs and inputs by.
std::string output_target(const std::string& path);

// Throws IoError naming the output if it is refused: a device, a FIFO, a
// folder where a file is wanted, or an existing file that may not be written.
void check_output_file(const std::string& path);

// Temporaries being written, for the signal handler: registered while they
// exist. Thread-safe; the handler only reads and unlinks.
void register_temporary(const std::string& path, bool folder = false);
void unregister_temporary(const std::string& path);
// Installs handlers for SIGINT and SIGTERM that remove every registered
// temporary (files first, then folders) and then end the process as the
// signal would.
void remove_temporaries_on_signal();

}  // namespace cfcert
