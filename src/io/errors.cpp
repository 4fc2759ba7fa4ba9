#include "cfcert/io/errors.hpp"

namespace cfcert {

namespace {
// A quoted value or path is cut to a readable length: a 100 MB number in a
// spec must not become a 100 MB line on stderr.
std::string cut(const std::string& s, std::size_t n = 160) {
  return s.size() > n ? s.substr(0, n - 3) + "..." + " (" + std::to_string(s.size()) + " characters)" : s;
}

std::string compose(const std::string& source, const std::string& path, const std::string& expected,
                    const std::string& got) {
  std::string s = cut(source, 1000);
  if (!path.empty()) s += ": " + cut(path);
  s += ": expected " + cut(expected, 1000);
  if (!got.empty()) s += ", got " + cut(got);
  return s;
}
}  // namespace

InputError::InputError(std::string source, std::string path, std::string expected, std::string got,
                       const std::string& after)
    : std::runtime_error(compose(source, path, expected, got) + (after.empty() ? "" : "\n" + cut(after, 9000))),
      source_(std::move(source)),
      path_(std::move(path)),
      expected_(std::move(expected)) {}

}  // namespace cfcert
