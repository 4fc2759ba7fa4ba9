#pragma once
// JUnit XML for CI systems (docs/ci.md): one test suite per spec, one test
// case per principle and question (one step; for all time), so any CI shows
// verdicts and counterexamples without a plugin.
#include <string>
#include <vector>

namespace cfcert {

struct JunitCase {
  std::string name;       // "comfort-jam-spacing (one step)"
  std::string classname;  // the spec
  double seconds = 0;
  enum Outcome { passed, failure, error } outcome = passed;  // certified, violated, inconclusive or bad input
  std::string type;     // "violated", "inconclusive", "bad input"
  std::string message;  // one line
  std::string details;  // the body: the counterexample to replay, or what is unresolved
};

struct JunitSuite {
  std::string name;  // the spec
  std::vector<JunitCase> cases;
};

// The XML document (UTF-8), every text escaped.
std::string junit_xml(const std::vector<JunitSuite>& suites);

}  // namespace cfcert
