#pragma once
// JSON reading that keeps the exact text of every number, so a decimal such
// as 0.73 becomes 73/100 and never passes through a binary double.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfcert/number/rational.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

struct ExactJson {
  std::string source;   // file name for messages
  nlohmann::json value;
  std::map<std::string, std::string> number_text;  // JSON pointer -> literal
  // The keys of every object named "phases", in the order written (a
  // custom model's phases are tried in that order).
  std::map<std::string, std::vector<std::string>> key_order;
};

// Parses text; throws InputError naming source, line and column on a syntax
// error, and on a duplicate key in an object.
ExactJson parse_exact_json(const std::string& text, const std::string& source);

// Reads a file; throws InputError if it cannot be read.
ExactJson read_exact_json_file(const std::string& path);

// The exact value of a number or numeric string at `pointer`; throws
// InputError (expected: a decimal number or fraction) otherwise.
Rational exact_number(const ExactJson& doc, const nlohmann::json& node, const std::string& pointer);

// "got" text for messages: the JSON type and a short rendering.
std::string describe_json(const nlohmann::json& node);

// The pointer of a child: pointer + "/" + escaped key.
std::string child_pointer(const std::string& pointer, const std::string& key);

// The open ends of v and z, {"v": ["below"], "z": ["below", "above"]}, as
// certificates and reports write them.
nlohmann::json unbounded_json(const Unbounded& u);

}  // namespace cfcert
