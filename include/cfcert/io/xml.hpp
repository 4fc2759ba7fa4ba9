#pragma once
// XML text for the reports, figures and JUnit files.
#include <string>

namespace cfcert {

// The text with every byte that is not part of well-formed UTF-8 replaced
// by U+FFFD (a file name may be any bytes; XML and HTML must be UTF-8).
std::string valid_utf8(const std::string& text);

// Text escaped for XML character data: invalid UTF-8 replaced as by
// valid_utf8, & < > " ' as entities; the control characters XML 1.0 forbids,
// U+FFFE and U+FFFF replaced by U+FFFD.
std::string xml_escape(const std::string& text);

// The same for an attribute value, with newlines, carriage returns and tabs
// as character references (a parser reads them raw as spaces).
std::string xml_attribute(const std::string& text);

}  // namespace cfcert
