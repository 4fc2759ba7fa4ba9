#pragma once
// Exit codes (one enum, shared by every command) and the errors the I/O
// layer raises. The library never prints or exits; the CLI maps these.
#include <stdexcept>
#include <string>

namespace cfcert {

enum class ExitCode : int {
  ok = 0,            // success; certify: every selected principle certified
  violated = 1,      // certify: at least one principle violated
  usage = 2,         // bad input: command line, spec file, parameter values
  inconclusive = 3,  // certify: none violated, some inconclusive
  io_error = 4,      // a file could not be written
  undefined = 5,     // simulate: the model became undefined during the run
  rejected = 6,      // check: the certificate does not prove what it claims
  internal = 7,      // an internal error (a bug or out of memory): no verdict
};

// Bad input: names where (a file or "command line"), the JSON path or
// option, and what was expected.
class InputError : public std::runtime_error {
 public:
  // after: more lines for the message (a formula with a caret under the column).
  InputError(std::string source, std::string path, std::string expected, std::string got = {},
             const std::string& after = {});
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string source_, path_, expected_;
};

// A file that could not be read or written.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cfcert
