#include "cfcert/io/json_exact.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "cfcert/io/errors.hpp"

namespace cfcert {

using nlohmann::json;

std::string child_pointer(const std::string& pointer, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return pointer + "/" + escaped;
}

namespace {

// Builds the DOM with nlohmann's own SAX DOM builder while tracking the
// JSON pointer of each value, to record the literal text of numbers.
class ExactSax {
 public:
  ExactSax(json& root, std::map<std::string, std::string>& numbers) : dom_(root, false), numbers_(numbers) {}

  bool null() { return leaf() && dom_.null(); }
  bool boolean(bool b) { return leaf() && dom_.boolean(b); }
  bool number_integer(json::number_integer_t n) { return leaf() && dom_.number_integer(n); }
  bool number_unsigned(json::number_unsigned_t n) { return leaf() && dom_.number_unsigned(n); }
  bool number_float(json::number_float_t x, const std::string& text) {
    numbers_[pointer()] = text;
    return leaf() && dom_.number_float(x, text);
  }
  bool string(std::string& s) { return leaf() && dom_.string(s); }
  bool binary(json::binary_t& b) { return leaf() && dom_.binary(b); }
  bool start_object(std::size_t n) {
    frames_.push_back(Frame{false, 0, {}, {}, pointer()});
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) {
      error_ = "duplicate key \"" + k + "\" in the object at " + (f.pointer.empty() ? "/" : f.pointer);
      return false;
    }
    f.key = k;
    return dom_.key(k);
  }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) {
    frames_.push_back(Frame{true, 0, {}, {}, pointer()});
    return dom_.start_array(n);
  }
  bool end_array() { return close() && dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    error_position_ = position;
    error_ = ex.what();
    return false;
  }

  const std::string& error() const { return error_; }
  std::size_t error_position() const { return error_position_; }

 private:
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys;
    std::string pointer;
  };

  std::string pointer() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.array ? f.pointer + "/" + std::to_string(f.index) : child_pointer(f.pointer, f.key);
  }
  bool leaf() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool close() {
    frames_.pop_back();
    return leaf();
  }

  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::map<std::string, std::string>& numbers_;
  std::vector<Frame> frames_;
  std::string error_;
  std::size_t error_position_ = 0;
};

std::string line_column(const std::string& text, std::size_t position) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i + 1 < position && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

}  // namespace

ExactJson parse_exact_json(const std::string& text, const std::string& source) {
  ExactJson doc;
  doc.source = source;
  ExactSax sax(doc.value, doc.number_text);
  const bool ok = json::sax_parse(text, &sax);
  if (!ok) {
    if (sax.error_position() > 0)
      throw InputError(source + ":" + line_column(text, sax.error_position()), "", "valid JSON",
                       sax.error());
    throw InputError(source, "", "valid JSON", sax.error());
  }
  return doc;
}

ExactJson read_exact_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "a readable file", "it cannot be opened");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_exact_json(buffer.str(), path);
}

std::string describe_json(const json& node) {
  std::string text = node.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return std::string(node.type_name()) + " " + text;
}

Rational exact_number(const ExactJson& doc, const json& node, const std::string& pointer) {
  const char* expected = "a decimal number such as 0.73, or a fraction string such as \"100/3\"";
  std::optional<Rational> q;
  if (node.is_number_integer()) {
    q = parse_rational(node.dump());
  } else if (node.is_number_float()) {
    const auto it = doc.number_text.find(pointer);
    if (it != doc.number_text.end()) q = parse_rational(it->second);
  } else if (node.is_string()) {
    q = parse_rational(node.get<std::string>());
  }
  if (!q) throw InputError(doc.source, pointer, expected, describe_json(node));
  return *q;
}

}  // namespace cfcert
