#include "cfcert/io/junit.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "cfcert/io/xml.hpp"

namespace cfcert {

namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

}  // namespace

std::string junit_classname(const std::string& spec_path) {
  std::string stem = std::filesystem::path(spec_path).stem().string();
  if (stem.empty()) stem = spec_path;
  // Letters, digits, '-' and '_' only: no dots, spaces or control bytes.
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '_';
  return "cfcert." + stem;
}

std::string junit_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &local);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf[0] ? buf : "localhost";
}

std::string junit_xml(const std::vector<JunitSuite>& suites) {
  std::size_t tests = 0, failures = 0, errors = 0;
  double total = 0;
  for (const auto& s : suites)
    for (const auto& c : s.cases) {
      ++tests, total += c.seconds;
      failures += c.outcome == JunitCase::failure;
      errors += c.outcome == JunitCase::error;
    }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"cfcert\" tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\"" << errors
      << "\" time=\"" << seconds(total) << "\">\n";
  for (const auto& s : suites) {
    std::size_t f = 0, e = 0;
    double t = 0;
    for (const auto& c : s.cases) f += c.outcome == JunitCase::failure, e += c.outcome == JunitCase::error, t += c.seconds;
    out << "  <testsuite name=\"" << xml_attribute(s.name) << "\" tests=\"" << s.cases.size() << "\" failures=\"" << f
        << "\" errors=\"" << e << "\" time=\"" << seconds(t) << "\"";
    if (!s.timestamp.empty()) out << " timestamp=\"" << xml_attribute(s.timestamp) << "\"";
    if (!s.hostname.empty()) out << " hostname=\"" << xml_attribute(s.hostname) << "\"";
    out << ">\n";
    if (!s.properties.empty()) {
      out << "    <properties>\n";
      for (const auto& [name, value] : s.properties)
        out << "      <property name=\"" << xml_attribute(name) << "\" value=\"" << xml_attribute(value) << "\"/>\n";
      out << "    </properties>\n";
    }
    for (const auto& c : s.cases) {
      out << "    <testcase name=\"" << xml_attribute(c.name) << "\" classname=\"" << xml_attribute(c.classname) << "\" time=\""
          << seconds(c.seconds) << "\"";
      if (c.outcome == JunitCase::passed) {
        out << "/>\n";
        continue;
      }
      const char* tag = c.outcome == JunitCase::failure ? "failure" : "error";
      out << ">\n      <" << tag << " type=\"" << xml_attribute(c.type) << "\" message=\"" << xml_attribute(c.message) << "\">"
          << xml_escape(c.details) << "</" << tag << ">\n    </testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  return out.str();
}

}  // namespace cfcert
