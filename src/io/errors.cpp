#include "cfcert/io/errors.hpp"

namespace cfcert {

namespace {
std::string compose(const std::string& source, const std::string& path, const std::string& expected,
                    const std::string& got) {
  std::string s = source;
  if (!path.empty()) s += ": " + path;
  s += ": expected " + expected;
  if (!got.empty()) s += ", got " + got;
  return s;
}
}  // namespace

InputError::InputError(std::string source, std::string path, std::string expected, std::string got)
    : std::runtime_error(compose(source, path, expected, got)),
      source_(std::move(source)),
      path_(std::move(path)),
      expected_(std::move(expected)) {}

}  // namespace cfcert
