#pragma once
// Formulas written in a spec (a model's update, its `let` definitions):
// parsed into a small expression tree, never compiled or executed as code.
//
//   sum     := product (("+" | "-") product)*
//   product := unary (("*" | "/") unary)*
//   unary   := "-" unary | power
//   power   := primary ("^" ["-"] INTEGER)?
//   primary := NUMBER | NAME | NAME "(" args ")" | "(" expr ")"
//   expr    := or;  or := and ("or" and)*;  and := not ("and" not)*
//   not     := "not" not | sum (("<" | "<=" | ">" | ">=") sum)?
//
// Functions: sqrt, abs, exp, log, tanh (one argument), min and max (two or
// more), if(condition, then, else). Numbers are exact: "0.73" is 73/100.
// A formula is at most max_formula_length characters, max_formula_depth
// deep and max_formula_nodes nodes.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfcert/number/rational.hpp"

namespace cfcert::formula {

inline constexpr std::size_t max_formula_length = 4000;
inline constexpr int max_formula_depth = 100;
inline constexpr std::size_t max_formula_nodes = 5000;
inline constexpr std::size_t max_let_definitions = 64;

enum class Op {
  number, name,                      // leaves
  neg, add, sub, mul, div, pow_int,  // arithmetic
  sqrt, abs, exp, log, tanh, floor, min, max,
  if_then_else,                      // if(condition, then, else)
  less, less_equal, greater, greater_equal, logical_and, logical_or, logical_not,
};
const char* to_string(Op op);

struct Node {
  Op op;
  std::vector<int> args;  // children, by index into Formula::nodes (smaller)
  Rational value;         // number
  long exponent = 0;      // pow_int
  int slot = -1;          // name: its index in the names the formula was parsed against
  std::size_t column = 0; // 1-based, where the node starts in its text
  // div: every way to it from a root passes an if() branch whose condition
  // keeps the divisor off 0 (mark_guarded_divisions), so the division is
  // never evaluated where its divisor is 0.
  bool guarded = false;
};

struct Formula {
  std::string text;
  std::vector<Node> nodes;  // children precede parents; the root is last
  int root() const { return static_cast<int>(nodes.size()) - 1; }
  bool is_condition() const;  // a comparison or logical operator at the root
};

// A formula that cannot be read: where (1-based column) and what was
// expected. what() is "column C: expected E, got G" with the text and a caret
// under the column on the next lines.
class FormulaError : public std::runtime_error {
 public:
  FormulaError(const std::string& text, std::size_t column, const std::string& expected, const std::string& found);
  std::size_t column() const { return column_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }

 private:
  std::size_t column_;
  std::string expected_, found_;
};

// Parses a numeric formula whose names are `names` (slot = index). An
// unknown name is an error that suggests the nearest known one.
Formula parse(const std::string& text, const std::vector<std::string>& names);
// The same for a condition (a comparison, and, or, not at the root).
Formula parse_condition(const std::string& text, const std::vector<std::string>& names);

// Marks the divisions of a node array that no root reaches but through an
// if() branch taken only where the divisor is not 0: `if(d > 0, x / d, 0)`,
// `if(d <= 0, 0, x / d)`, with and, or and not of such comparisons (d the
// same expression, a number on the other side). Name nodes with slot -1 - k
// stand for node k. An enclosure evaluation may then count such a division
// defined where its divisor reaches 0, as the branch is not taken there.
void mark_guarded_divisions(Formula& f, const std::vector<int>& roots);

// `let` definitions: each may use `names` and the definitions before or
// after it, but not itself through any chain. Returns them in an order
// where each comes after every definition it uses; their slots continue
// the names' (definition k of the result has slot names.size() + k).
// Throws FormulaError (with the definition's name in `found` for a cycle).
struct Definition {
  std::string name;
  std::string text;
};
struct ParsedDefinitions {
  std::vector<std::string> order;   // definition names, dependencies first
  std::vector<Formula> formulas;    // in that order
};
ParsedDefinitions parse_definitions(const std::vector<Definition>& definitions, const std::vector<std::string>& names);

// The formula as text again (fully parenthesised where needed), names
// from `names`: a formula of this text parses to the same tree.
std::string to_text(const Formula& f, const std::vector<std::string>& names);

}  // namespace cfcert::formula
