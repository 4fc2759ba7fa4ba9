#pragma once
// JUnit XML for CI systems (docs/ci.md): one test suite per spec, one test
// case per principle and question (one step; for all time), so any CI shows
// verdicts and counterexamples without a plugin.
#include <string>
#include <utility>
#include <vector>

namespace cfcert {

struct JunitCase {
  std::string name;       // "comfort-jam-spacing (one step)"
  std::string classname;  // junit_classname(spec)
  double seconds = 0;
  enum Outcome { passed, failure, error } outcome = passed;  // certified, violated, inconclusive or bad input
  std::string type;     // "violated", "inconclusive", "bad input"
  std::string message;  // one line
  std::string details;  // the body: the counterexample to replay, or what is unresolved
};

struct JunitSuite {
  std::string name;  // the spec
  std::string timestamp;  // when its run began, ISO 8601 local time ("2026-12-15T09:30:00")
  std::string hostname;
  std::vector<std::pair<std::string, std::string>> properties;  // spec path, its SHA-256, ...
  std::vector<JunitCase> cases;
};

// "cfcert.idm-all-time" for "specs/idm-all-time.json": a classname without
// the path's dots, which CI tools read as package separators (Jenkins shows
// "specs/x.json" as class "json"); the path itself is a suite property.
std::string junit_classname(const std::string& spec_path);

// The current local time as JUnit's timestamp wants it, and this host's name.
std::string junit_timestamp();
std::string host_name();

// The XML document (UTF-8), every text escaped.
std::string junit_xml(const std::vector<JunitSuite>& suites);

}  // namespace cfcert
