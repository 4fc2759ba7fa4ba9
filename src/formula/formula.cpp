#include "cfcert/formula/formula.hpp"

#include "cfcert/util/edit_distance.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <optional>
#include <set>

namespace cfcert::formula {

namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string caret_lines(const std::string& text, std::size_t column) {
  // The text on one line (newlines and tabs as spaces, so the caret lines up).
  std::string shown = text.size() > 200 ? text.substr(0, 200) + "..." : text;
  for (char& c : shown)
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
  const std::size_t at = std::min(column == 0 ? 0 : column - 1, shown.size());
  return "\n  " + shown + "\n  " + std::string(at, ' ') + "^";
}

struct FunctionInfo {
  const char* name;
  Op op;
  int min_args, max_args;  // max -1: any
};
const FunctionInfo functions[] = {
    {"sqrt", Op::sqrt, 1, 1}, {"abs", Op::abs, 1, 1},   {"exp", Op::exp, 1, 1},
    {"log", Op::log, 1, 1},   {"tanh", Op::tanh, 1, 1}, {"floor", Op::floor, 1, 1}, {"min", Op::min, 2, -1},
    {"max", Op::max, 2, -1},  {"if", Op::if_then_else, 3, 3},
};

bool is_condition_op(Op op) {
  switch (op) {
    case Op::less: case Op::less_equal: case Op::greater: case Op::greater_equal:
    case Op::logical_and: case Op::logical_or: case Op::logical_not:
      return true;
    default:
      return false;
  }
}

enum class Tok { number, name, op, end };
struct Token {
  Tok kind;
  std::string text;
  std::size_t column;  // 1-based
};

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> out;
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::isspace(c)) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    if (std::isdigit(c) || (c == '.' && i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
      if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
        if (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) {
          i = j;
          while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
        }
      }
      out.push_back({Tok::number, text.substr(start, i - start), start + 1});
      continue;
    }
    if (std::isalpha(c) || c == '_') {
      while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
      out.push_back({Tok::name, text.substr(start, i - start), start + 1});
      continue;
    }
    if ((c == '<' || c == '>') && i + 1 < text.size() && text[i + 1] == '=') {
      out.push_back({Tok::op, text.substr(i, 2), start + 1});
      i += 2;
      continue;
    }
    if (std::string("+-*/^(),<>").find(static_cast<char>(c)) != std::string::npos) {
      out.push_back({Tok::op, std::string(1, static_cast<char>(c)), start + 1});
      ++i;
      continue;
    }
    const std::string shown = c < 0x20 || c >= 0x7f ? "a byte outside printable ASCII" : quoted(std::string(1, static_cast<char>(c)));
    throw FormulaError(text, start + 1, "a number, a name, an operator or a parenthesis", shown);
  }
  out.push_back({Tok::end, "", text.size() + 1});
  return out;
}

class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& names) : text_(text), names_(names) {
    if (text.size() > max_formula_length)
      throw FormulaError(text, max_formula_length + 1, "a formula of at most " + std::to_string(max_formula_length) + " characters",
                         std::to_string(text.size()) + " characters");
    tokens_ = tokenize(text);
  }

  Formula run(bool condition) {
    const int root = expression(0);
    if (peek().kind != Tok::end)
      fail(peek(), peek().text == ")" ? "the end of the formula (this ')' closes nothing)" : "an operator or the end of the formula");
    if (is_condition_op(f_.nodes[static_cast<std::size_t>(root)].op) != condition)
      throw FormulaError(text_, f_.nodes[static_cast<std::size_t>(root)].column,
                         condition ? "a condition (a comparison, and, or, not)" : "a number-valued formula",
                         condition ? "a number" : "a condition");
    f_.text = text_;
    return std::move(f_);
  }

 private:
  const Token& peek() const { return tokens_[pos_]; }
  const Token& take() { return tokens_[pos_++]; }
  bool at(const char* op) const { return peek().kind == Tok::op && peek().text == op; }
  bool at_word(const char* w) const { return peek().kind == Tok::name && peek().text == w; }

  [[noreturn]] void fail(const Token& t, const std::string& expected) const {
    const std::string found = t.kind == Tok::end ? "the end of the formula" : quoted(t.text);
    throw FormulaError(text_, t.column, expected, found);
  }

  int add(Node n) {
    if (f_.nodes.size() >= max_formula_nodes)
      throw FormulaError(text_, n.column, "a formula of at most " + std::to_string(max_formula_nodes) + " nodes", "more");
    f_.nodes.push_back(std::move(n));
    return static_cast<int>(f_.nodes.size()) - 1;
  }
  const Node& node(int id) const { return f_.nodes[static_cast<std::size_t>(id)]; }

  void deeper(int depth, const Token& t) const {
    if (depth > max_formula_depth)
      throw FormulaError(text_, t.column, "a formula nested at most " + std::to_string(max_formula_depth) + " deep", "deeper");
  }

  // Operands of arithmetic must be numbers, of logic conditions.
  void want_number(int id) const {
    if (is_condition_op(node(id).op))
      throw FormulaError(text_, node(id).column, "a number here", "a condition (use if(condition, a, b))");
  }
  void want_condition(int id) const {
    if (!is_condition_op(node(id).op))
      throw FormulaError(text_, node(id).column, "a condition here (a comparison, and, or, not)", "a number");
  }

  int expression(int depth) {
    deeper(depth, peek());
    int left = conjunction(depth);
    while (at_word("or")) {
      const Token& t = take();
      const int right = conjunction(depth);
      want_condition(left), want_condition(right);
      left = add({Op::logical_or, {left, right}, {}, 0, -1, t.column});
    }
    return left;
  }
  int conjunction(int depth) {
    int left = negation(depth);
    while (at_word("and")) {
      const Token& t = take();
      const int right = negation(depth);
      want_condition(left), want_condition(right);
      left = add({Op::logical_and, {left, right}, {}, 0, -1, t.column});
    }
    return left;
  }
  int negation(int depth) {
    deeper(depth, peek());
    if (at_word("not")) {
      const Token& t = take();
      const int a = negation(depth + 1);
      want_condition(a);
      return add({Op::logical_not, {a}, {}, 0, -1, t.column});
    }
    const int left = sum(depth);
    static const std::map<std::string, Op> comparisons = {
        {"<", Op::less}, {"<=", Op::less_equal}, {">", Op::greater}, {">=", Op::greater_equal}};
    if (peek().kind == Tok::op && comparisons.count(peek().text)) {
      const Token& t = take();
      const int right = sum(depth);
      want_number(left), want_number(right);
      if (peek().kind == Tok::op && comparisons.count(peek().text))
        fail(peek(), "and/or between comparisons (a < b and b < c)");
      return add({comparisons.at(t.text), {left, right}, {}, 0, -1, t.column});
    }
    return left;
  }
  int sum(int depth) {
    deeper(depth, peek());
    int left = product(depth);
    while (at("+") || at("-")) {
      const Token& t = take();
      const int right = product(depth);
      want_number(left), want_number(right);
      left = add({t.text == "+" ? Op::add : Op::sub, {left, right}, {}, 0, -1, t.column});
    }
    return left;
  }
  int product(int depth) {
    deeper(depth, peek());
    int left = unary(depth);
    while (at("*") || at("/")) {
      const Token& t = take();
      const int right = unary(depth);
      want_number(left), want_number(right);
      left = add({t.text == "*" ? Op::mul : Op::div, {left, right}, {}, 0, -1, t.column});
    }
    return left;
  }
  int unary(int depth) {
    deeper(depth, peek());
    if (at("-")) {
      const Token& t = take();
      const int a = unary(depth + 1);
      want_number(a);
      return add({Op::neg, {a}, {}, 0, -1, t.column});
    }
    return power(depth);
  }
  int power(int depth) {
    const int base = primary(depth);
    if (!at("^")) return base;
    const Token& t = take();
    want_number(base);
    bool negative = false;
    if (at("-")) take(), negative = true;
    const Token& e = peek();
    if (e.kind != Tok::number || e.text.find_first_not_of("0123456789") != std::string::npos)
      fail(e, "an integer exponent (x^2, x^-1; use exp and log for others)");
    if (e.text.size() > 3 || std::stol(e.text) > 64) fail(e, "an exponent of at most 64");
    take();
    const long n = std::stol(e.text);
    return add({Op::pow_int, {base}, {}, negative ? -n : n, -1, t.column});
  }
  int primary(int depth) {
    deeper(depth, peek());
    const Token& t = take();
    if (t.kind == Tok::number) {
      const auto q = parse_rational(t.text);
      if (!q) fail(t, "a number (digits, one '.', an optional exponent: 0.73, 1e-4)");
      return add({Op::number, {}, *q, 0, -1, t.column});
    }
    if (t.kind == Tok::op && t.text == "(") {
      const int inner = expression(depth + 1);
      if (!at(")")) fail(peek(), "')' closing the '(' at column " + std::to_string(t.column));
      take();
      return inner;
    }
    if (t.kind == Tok::name) {
      if (t.text == "and" || t.text == "or" || t.text == "not")
        fail(t, "a number, a name or '(' before " + quoted(t.text));
      if (at("(")) return call(t, depth);
      for (const auto& f : functions)
        if (t.text == f.name) fail(peek(), "'(' after the function " + t.text);
      const auto it = std::find(names_.begin(), names_.end(), t.text);
      if (it == names_.end()) unknown_name(t);
      return add({Op::name, {}, {}, 0, static_cast<int>(it - names_.begin()), t.column});
    }
    fail(t, "a number, a name or '('");
  }
  int call(const Token& name, int depth) {
    const FunctionInfo* info = nullptr;
    for (const auto& f : functions)
      if (name.text == f.name) info = &f;
    if (!info) {
      std::string nearest;
      for (const auto& f : functions)
        if (nearest.empty() || edit_distance(name.text, f.name) < edit_distance(name.text, nearest)) nearest = f.name;
      throw FormulaError(text_, name.column,
                         "a function (sqrt, abs, exp, log, tanh, floor, min, max, if)" +
                             (edit_distance(name.text, nearest) <= 2 ? "; did you mean " + nearest + "?" : std::string()),
                         quoted(name.text));
    }
    take();  // (
    std::vector<int> args;
    if (!at(")")) {
      for (;;) {
        args.push_back(expression(depth + 1));
        if (at(",")) {
          take();
          continue;
        }
        break;
      }
    }
    if (!at(")")) fail(peek(), "',' or ')' in the arguments of " + name.text);
    take();
    const int n = static_cast<int>(args.size());
    if (n < info->min_args || (info->max_args >= 0 && n > info->max_args)) {
      const std::string want = info->max_args < 0 ? "at least " + std::to_string(info->min_args)
                               : info->min_args == info->max_args ? std::to_string(info->min_args)
                                                                 : std::to_string(info->min_args) + " to " + std::to_string(info->max_args);
      throw FormulaError(text_, name.column, name.text + " with " + want + " argument" + (want == "1" ? "" : "s"),
                         std::to_string(n));
    }
    if (info->op == Op::if_then_else) {
      want_condition(args[0]), want_number(args[1]), want_number(args[2]);
    } else {
      for (int a : args) want_number(a);
    }
    return add({info->op, args, {}, 0, -1, name.column});
  }
  [[noreturn]] void unknown_name(const Token& t) const {
    std::string nearest;
    for (const auto& n : names_)
      if (nearest.empty() || edit_distance(t.text, n) < edit_distance(t.text, nearest)) nearest = n;
    std::string expected = "a known name";
    if (!nearest.empty() && edit_distance(t.text, nearest) <= std::max<std::size_t>(2, t.text.size() / 3))
      expected += "; did you mean " + nearest + "?";
    else if (!names_.empty()) {
      expected += " (";
      for (std::size_t i = 0; i < names_.size() && i < 24; ++i) expected += (i ? ", " : "") + names_[i];
      expected += names_.size() > 24 ? ", ...)" : ")";
    }
    throw FormulaError(text_, t.column, expected, quoted(t.text));
  }

  const std::string& text_;
  const std::vector<std::string>& names_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  Formula f_;
};

}  // namespace

const char* to_string(Op op) {
  switch (op) {
    case Op::number: return "number";
    case Op::name: return "name";
    case Op::neg: return "-";
    case Op::add: return "+";
    case Op::sub: return "-";
    case Op::mul: return "*";
    case Op::div: return "/";
    case Op::pow_int: return "^";
    case Op::sqrt: return "sqrt";
    case Op::abs: return "abs";
    case Op::exp: return "exp";
    case Op::log: return "log";
    case Op::tanh: return "tanh";
    case Op::floor: return "floor";
    case Op::min: return "min";
    case Op::max: return "max";
    case Op::if_then_else: return "if";
    case Op::less: return "<";
    case Op::less_equal: return "<=";
    case Op::greater: return ">";
    case Op::greater_equal: return ">=";
    case Op::logical_and: return "and";
    case Op::logical_or: return "or";
    case Op::logical_not: return "not";
  }
  return "?";
}

namespace {

int resolved(const Formula& f, int i) {
  while (f.nodes[static_cast<std::size_t>(i)].op == Op::name && f.nodes[static_cast<std::size_t>(i)].slot < 0)
    i = -1 - f.nodes[static_cast<std::size_t>(i)].slot;
  return i;
}

bool same_expression(const Formula& f, int a, int b) {
  a = resolved(f, a), b = resolved(f, b);
  if (a == b) return true;
  const Node &x = f.nodes[static_cast<std::size_t>(a)], &y = f.nodes[static_cast<std::size_t>(b)];
  if (x.op != y.op || x.args.size() != y.args.size() || x.exponent != y.exponent) return false;
  if (x.op == Op::number) return x.value == y.value;
  if (x.op == Op::name) return x.slot == y.slot;
  for (std::size_t k = 0; k < x.args.size(); ++k)
    if (!same_expression(f, x.args[k], y.args[k])) return false;
  return true;
}

// Does the condition, holding (holds) or failing (!holds), imply den != 0?
bool keeps_off_zero(const Formula& f, int condition, bool holds, int den) {
  const Node& c = f.nodes[static_cast<std::size_t>(resolved(f, condition))];
  switch (c.op) {
    case Op::logical_not: return keeps_off_zero(f, c.args[0], !holds, den);
    case Op::logical_and:
    case Op::logical_or: {
      const bool a = keeps_off_zero(f, c.args[0], holds, den), b = keeps_off_zero(f, c.args[1], holds, den);
      return (c.op == Op::logical_and) == holds ? a || b : a && b;
    }
    case Op::less: case Op::less_equal: case Op::greater: case Op::greater_equal: {
      // As "den OP k" with k a number; failing, the opposite comparison.
      // den may be compared itself (d > 0), or, when it is a - b, as a
      // against b (z > 7 for z - 7, x > y for x - y).
      bool below = c.op == Op::less || c.op == Op::less_equal, strict = c.op == Op::less || c.op == Op::greater;
      const int l = resolved(f, c.args[0]), r = resolved(f, c.args[1]);
      const Node& d = f.nodes[static_cast<std::size_t>(resolved(f, den))];
      const bool difference = d.op == Op::sub;
      const auto part = [&](int k) { return resolved(f, d.args[static_cast<std::size_t>(k)]); };
      std::optional<Rational> k;
      const auto as_den = [&](int side, int other, bool swapped) {
        const Node& o = f.nodes[static_cast<std::size_t>(other)];
        std::optional<Rational> bound;
        if (o.op == Op::number && same_expression(f, side, den)) bound = o.value;
        else if (difference && same_expression(f, side, part(0)) && same_expression(f, other, part(1))) bound = Rational(0);
        else if (difference && o.op == Op::number && same_expression(f, side, part(0)) &&
                 f.nodes[static_cast<std::size_t>(part(1))].op == Op::number)
          bound = o.value - f.nodes[static_cast<std::size_t>(part(1))].value;
        if (bound) k = bound, below = swapped ? !below : below;
        return bound.has_value();
      };
      if (!as_den(l, r, false) && !as_den(r, l, true)) return false;
      if (!holds) below = !below, strict = !strict;
      const Rational zero(0);
      // den < k or den <= k keeps off 0 when 0 is above; den > k, den >= k when below.
      return below ? (strict ? !(zero < *k) : *k < zero) : (strict ? !(*k < zero) : zero < *k);
    }
    default: return false;
  }
}

}  // namespace

void mark_guarded_divisions(Formula& f, const std::vector<int>& roots) {
  for (std::size_t d = 0; d < f.nodes.size(); ++d) {
    if (f.nodes[d].op != Op::div) continue;
    const int den = f.nodes[d].args[1];
    std::vector<char> seen(f.nodes.size(), 0);
    std::vector<int> stack;
    for (const int r : roots)
      if (r >= 0) stack.push_back(r);
    bool reached = false;
    while (!stack.empty() && !reached) {
      const int i = stack.back();
      stack.pop_back();
      if (seen[static_cast<std::size_t>(i)]) continue;
      seen[static_cast<std::size_t>(i)] = 1;
      if (static_cast<std::size_t>(i) == d) reached = true;
      const Node& n = f.nodes[static_cast<std::size_t>(i)];
      if (n.op == Op::name && n.slot < 0) {
        stack.push_back(-1 - n.slot);
      } else if (n.op == Op::if_then_else) {
        stack.push_back(n.args[0]);
        if (!keeps_off_zero(f, n.args[0], true, den)) stack.push_back(n.args[1]);
        if (!keeps_off_zero(f, n.args[0], false, den)) stack.push_back(n.args[2]);
      } else {
        for (const int a : n.args) stack.push_back(a);
      }
    }
    f.nodes[d].guarded = !reached;
  }
}

bool Formula::is_condition() const { return !nodes.empty() && is_condition_op(nodes.back().op); }

FormulaError::FormulaError(const std::string& text, std::size_t column, const std::string& expected,
                           const std::string& found)
    : std::runtime_error("column " + std::to_string(column) + ": expected " + expected + ", got " + found +
                         caret_lines(text, column)),
      column_(column),
      expected_(expected),
      found_(found) {}

Formula parse(const std::string& text, const std::vector<std::string>& names) { return Parser(text, names).run(false); }

Formula parse_condition(const std::string& text, const std::vector<std::string>& names) {
  return Parser(text, names).run(true);
}

ParsedDefinitions parse_definitions(const std::vector<Definition>& definitions, const std::vector<std::string>& names) {
  if (definitions.size() > max_let_definitions)
    throw FormulaError("", 0, "at most " + std::to_string(max_let_definitions) + " definitions",
                       std::to_string(definitions.size()));
  std::vector<std::string> all = names;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < definitions.size(); ++i) {
    const std::string& n = definitions[i].name;
    if (std::find(names.begin(), names.end(), n) != names.end() || index.count(n))
      throw FormulaError(n, 1, "a name not already taken by a variable, parameter or definition", quoted(n));
    index[n] = i;
    all.push_back(n);
  }
  // Parse each against every name, then order them by their uses.
  std::vector<Formula> parsed;
  for (const auto& d : definitions) parsed.push_back(parse(d.text, all));
  std::vector<std::set<std::size_t>> uses(definitions.size());
  for (std::size_t i = 0; i < parsed.size(); ++i)
    for (const auto& n : parsed[i].nodes)
      if (n.op == Op::name && n.slot >= static_cast<int>(names.size())) uses[i].insert(static_cast<std::size_t>(n.slot) - names.size());
  std::vector<int> state(definitions.size(), 0);  // 0 new, 1 on the path, 2 done
  std::vector<std::size_t> order;
  std::vector<std::size_t> path;
  auto visit = [&](auto&& self, std::size_t i) -> void {
    if (state[i] == 2) return;
    if (state[i] == 1) {
      std::string chain;
      bool on = false;
      for (std::size_t k : path) {
        if (k == i) on = true;
        if (on) chain += definitions[k].name + " -> ";
      }
      chain += definitions[i].name;
      throw FormulaError(definitions[i].text, 1, "definitions that do not use themselves", "the cycle " + chain);
    }
    state[i] = 1;
    path.push_back(i);
    for (std::size_t j : uses[i]) self(self, j);
    path.pop_back();
    state[i] = 2;
    order.push_back(i);
  };
  for (std::size_t i = 0; i < definitions.size(); ++i) visit(visit, i);
  // Renumber: definition order[k] gets slot names.size() + k.
  std::vector<int> slot_of(definitions.size());
  for (std::size_t k = 0; k < order.size(); ++k) slot_of[order[k]] = static_cast<int>(names.size() + k);
  ParsedDefinitions out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    Formula f = std::move(parsed[order[k]]);
    for (auto& n : f.nodes)
      if (n.op == Op::name && n.slot >= static_cast<int>(names.size()))
        n.slot = slot_of[static_cast<std::size_t>(n.slot) - names.size()];
    out.order.push_back(definitions[order[k]].name);
    out.formulas.push_back(std::move(f));
  }
  return out;
}

std::string to_text(const Formula& f, const std::vector<std::string>& names) {
  std::vector<std::string> text(f.nodes.size());
  for (std::size_t i = 0; i < f.nodes.size(); ++i) {
    const Node& n = f.nodes[i];
    auto arg = [&](std::size_t k) { return text[static_cast<std::size_t>(n.args[k])]; };
    switch (n.op) {
      case Op::number: text[i] = "(" + to_exact_string(n.value) + ")"; break;
      case Op::name: text[i] = names.at(static_cast<std::size_t>(n.slot)); break;
      case Op::neg: text[i] = "(-" + arg(0) + ")"; break;
      case Op::logical_not: text[i] = "(not " + arg(0) + ")"; break;
      case Op::pow_int: text[i] = "(" + arg(0) + "^" + std::to_string(n.exponent) + ")"; break;
      case Op::add: case Op::sub: case Op::mul: case Op::div: case Op::less: case Op::less_equal:
      case Op::greater: case Op::greater_equal: case Op::logical_and: case Op::logical_or:
        text[i] = "(" + arg(0) + " " + to_string(n.op) + " " + arg(1) + ")";
        break;
      default: {
        std::string s = std::string(to_string(n.op)) + "(";
        for (std::size_t k = 0; k < n.args.size(); ++k) s += (k ? ", " : "") + arg(k);
        text[i] = s + ")";
      }
    }
  }
  return text.empty() ? "" : text.back();
}

}  // namespace cfcert::formula
