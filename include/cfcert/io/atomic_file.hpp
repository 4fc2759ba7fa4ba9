#pragma once
// A file written to a temporary beside its target and renamed into place on
// commit(), so a reader never sees half a report; without commit() (an
// error, an exception) the temporary is removed.
#include <fstream>
#include <string>

namespace cfcert {

class AtomicFile {
 public:
  // Throws IoError if the temporary cannot be created.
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

}  // namespace cfcert
