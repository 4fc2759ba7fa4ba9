#pragma once
// XML text for the reports, figures and JUnit files.
#include <string>

namespace cfcert {

// Text escaped for XML character data and attribute values: & < > " ' as
// entities; the control characters XML 1.0 forbids are dropped.
std::string xml_escape(const std::string& text);

}  // namespace cfcert
