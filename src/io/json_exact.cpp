#include "cfcert/io/json_exact.hpp"

#include <cctype>
#include <cstdlib>
#include <filesystem>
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

// Deeper nesting is refused: no spec or certificate needs it, and the
// DOM's size and every pointer's length grow with it.
constexpr std::size_t max_depth = 256;

// The literal text of every number, in order, outside strings. A literal
// a double cannot hold (1e400, a 5000-digit integer) is replaced in `text`
// by 1e300 padded with blanks, so that the JSON library, which parses
// numbers to doubles, does not refuse it: its exact value comes from here.
std::vector<std::string> number_literals(std::string& text) {
  std::vector<std::string> out;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      continue;
    }
    if (c != '-' && !(c >= '0' && c <= '9')) continue;
    std::size_t j = i;
    while (j < text.size() && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-' || text[j] == '+' ||
                               text[j] == '.' || text[j] == 'e' || text[j] == 'E'))
      ++j;
    const std::string literal = text.substr(i, j - i);
    out.push_back(literal);
    // Too large or too small for a double: more than 300 digits, or an
    // exponent past 300 either way.
    std::size_t digits = 0;
    for (char d : literal) digits += std::isdigit(static_cast<unsigned char>(d)) ? 1 : 0;
    const auto e = literal.find_first_of("eE");
    long exponent = 0;
    if (e != std::string::npos) {
      const std::string tail = literal.substr(e + 1);
      exponent = tail.size() > 6 ? 1000000 : std::labs(std::strtol(tail.c_str(), nullptr, 10));
    }
    if ((digits > 300 || exponent > 300) && literal.size() >= 5)
      text.replace(i, j - i, "1e300" + std::string(j - i - 5, ' '));
    i = j - 1;
  }
  return out;
}

// Builds the DOM with nlohmann's own SAX DOM builder while tracking the
// JSON pointer of each value, to record the literal text of numbers.
class ExactSax {
 public:
  ExactSax(json& root, std::map<std::string, std::string>& numbers, std::vector<std::string> literals,
           std::map<std::string, std::vector<std::string>>& key_order)
      : dom_(root, false), numbers_(numbers), literals_(std::move(literals)), key_order_(key_order) {}

  bool null() { return leaf() && dom_.null(); }
  bool boolean(bool b) { return leaf() && dom_.boolean(b); }
  bool number_integer(json::number_integer_t n) { return literal() && leaf() && dom_.number_integer(n); }
  bool number_unsigned(json::number_unsigned_t n) { return literal() && leaf() && dom_.number_unsigned(n); }
  bool number_float(json::number_float_t x, const std::string& text) {
    return literal() && leaf() && dom_.number_float(x, text);
  }
  bool string(std::string& s) { return leaf() && dom_.string(s); }
  bool binary(json::binary_t& b) { return leaf() && dom_.binary(b); }
  bool start_object(std::size_t n) {
    if (!deeper()) return false;
    frames_.push_back(Frame{false, 0, {}, {}});
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) {
      const std::string at = pointer_of(frames_.size() - 1);
      error_ = "duplicate key \"" + cut(k) + "\" in the object at " + (at.empty() ? "/" : cut(at));
      return false;
    }
    f.key = k;
    if (frames_.size() >= 2 && !frames_[frames_.size() - 2].array && frames_[frames_.size() - 2].key == "phases")
      key_order_[pointer_of(frames_.size() - 1)].push_back(k);
    return dom_.key(k);
  }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) {
    if (!deeper()) return false;
    frames_.push_back(Frame{true, 0, {}, {}});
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
  // Each open array or object: where it stands is its parent's pointer
  // plus its own step, built only when a number or an error needs it.
  struct Frame {
    bool array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys;
  };

  static std::string cut(const std::string& s) { return s.size() > 80 ? s.substr(0, 77) + "..." : s; }
  // The pointer of the value frame `upto` holds now (its current key or index).
  std::string pointer_of(std::size_t upto) const {
    std::string p;
    for (std::size_t i = 0; i < upto && i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      p = f.array ? p + "/" + std::to_string(f.index) : child_pointer(p, f.key);
    }
    return p;
  }
  std::string pointer() const { return pointer_of(frames_.size()); }
  bool deeper() {
    if (frames_.size() < max_depth) return true;
    error_ = "at most " + std::to_string(max_depth) + " nested arrays and objects";
    return false;
  }
  bool literal() {
    if (next_literal_ < literals_.size()) numbers_[pointer()] = literals_[next_literal_];
    ++next_literal_;
    return true;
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
  std::vector<std::string> literals_;
  std::map<std::string, std::vector<std::string>>& key_order_;
  std::size_t next_literal_ = 0;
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

ExactJson parse_exact_json(const std::string& original, const std::string& source) {
  ExactJson doc;
  doc.source = source;
  std::string text = original;
  ExactSax sax(doc.value, doc.number_text, number_literals(text), doc.key_order);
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
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "a file", "a directory");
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
  std::string literal;
  if (node.is_number()) {
    // Its literal text, read exactly (never the library's double).
    const auto it = doc.number_text.find(pointer);
    literal = it != doc.number_text.end() ? it->second : node.dump();
    q = parse_rational(literal);
  } else if (node.is_string()) {
    literal = node.get<std::string>();
    q = parse_rational(literal);
  }
  if (!q) {
    const auto e = literal.find_first_of("eE");
    if (e != std::string::npos && literal.size() - e > 5 && literal.find('/') == std::string::npos)
      throw InputError(doc.source, pointer, "a number whose exponent has at most 4 digits",
                       literal.size() > 40 ? literal.substr(0, 37) + "..." : literal);
    throw InputError(doc.source, pointer, expected, describe_json(node));
  }
  return *q;
}

nlohmann::json unbounded_json(const Unbounded& u) {
  nlohmann::json out = nlohmann::json::object();
  for (Var x : {Var::v, Var::z}) {
    const auto k = static_cast<std::size_t>(x);
    nlohmann::json ends = nlohmann::json::array();
    if (u.below[k]) ends.push_back("below");
    if (u.above[k]) ends.push_back("above");
    if (!ends.empty()) out[var_name(x)] = ends;
  }
  return out;
}

}  // namespace cfcert
