#include "cfcert/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "cfcert/io/errors.hpp"

namespace cfcert {

namespace {

// The registry of temporaries: fixed slots of fixed size, so that the
// signal handler reads it without allocating.
constexpr std::size_t slots = 64, path_max = 4096;
struct Slot {
  std::atomic<bool> used{false};
  bool folder = false;
  char path[path_max] = {};
};
std::array<Slot, slots> registry;
std::mutex registry_mutex;

void on_signal(int sig) {
  for (int pass = 0; pass < 2; ++pass)  // files, then the folders they were in
    for (auto& s : registry)
      if (s.used.load() && s.folder == (pass == 1)) (pass == 0 ? ::unlink(s.path) : ::rmdir(s.path));
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void register_temporary(const std::string& path, bool folder) {
  if (path.size() >= path_max) return;
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (auto& s : registry)
    if (!s.used.load()) {
      std::memcpy(s.path, path.c_str(), path.size() + 1);
      s.folder = folder;
      s.used.store(true);
      return;
    }
}

void unregister_temporary(const std::string& path) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (auto& s : registry)
    if (s.used.load() && path == s.path) s.used.store(false);
}

void remove_temporaries_on_signal() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string output_target(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::path(path), ec);
  return ec ? path : p.string();
}

void check_output_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {  // a new file: its folder must be there
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
      throw IoError("cannot write " + path + ": no folder " + parent.string());
    return;
  }
  if (S_ISDIR(st.st_mode)) throw IoError("cannot write " + path + ": it is a folder");
  if (!S_ISREG(st.st_mode)) throw IoError("cannot write " + path + ": not a regular file (a device or a FIFO); refusing to replace it");
  // By its mode bits, not access(): root may write anything, but a file
  // made read-only is not one to replace.
  if ((st.st_mode & 0222) == 0 || ::access(path.c_str(), W_OK) != 0)
    throw IoError("cannot write " + path + ": the file is read-only");
}

AtomicFile::AtomicFile(std::string path) : path_(output_target(path)) {
  check_output_file(path_);
  std::string pattern = path_ + ".tmp.XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw IoError("cannot write " + path + ": " + std::strerror(errno));
  ::close(fd);
  temp_ = pattern;
  register_temporary(temp_);
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int err = errno;
    unregister_temporary(temp_);
    std::remove(temp_.c_str());
    throw IoError("cannot write " + path + ": " + std::strerror(err));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
    unregister_temporary(temp_);
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written || out_.fail()) throw IoError("cannot write " + path_ + ": write failed");
  // The permissions a new file would have (mkstemp makes it 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat st {};
  ::chmod(temp_.c_str(), ::stat(path_.c_str(), &st) == 0 ? (st.st_mode & 07777) : (0666 & ~mask));
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw IoError("cannot write " + path_ + ": " + std::strerror(errno));
  unregister_temporary(temp_);
  committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text << std::flush;
    return;
  }
  AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

}  // namespace cfcert
