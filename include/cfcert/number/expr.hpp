#pragma once
// A symbolic number type: running a model on Expr records its update as an
// expression DAG over named variables, once, so that an engine can then
// evaluate the same expression on intervals, gradients and exact points.
//
// Why: interval arithmetic cannot see that `min(a, b) - a <= 0` or that
// `a - a = 0`; the builder hash-conses nodes (the same sub-expression built
// twice is one node) and rewrites differences of min/max into min/max of
// differences, so that a principle's bound cancels against the model's own
// branch exactly.
//
// Edge cases:
//  - comparisons of Expr are always indeterminate (the DAG has no branches;
//    models' phase and domain tests see "unknown" and take every branch);
//  - sqrt_checked returns an indeterminate `defined` (the engine decides
//    definedness by running the model itself on enclosures);
//  - an Expr is only meaningful while the Program that built it is the
//    current one (ScopedProgram); building without one throws logic_error.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/number/ops.hpp"
#include "cfcert/number/rational.hpp"
#include "cfcert/number/tri.hpp"

namespace cfcert::sym {

enum class Op : std::uint8_t {
  constant, variable, add, sub, mul, div, neg, min, max, sqrt, square, pow_int,
  exp, log, tanh,                            // rigorous enclosures (number/transcendental.hpp)
  floor,                                     // exact on every number type (number/ops.hpp)
  less, less_equal, logical_and, logical_or, logical_not,  // conditions: truth values, not numbers
  select,                                    // args {condition, then, else}
};
// Does the node hold a truth value (a condition) rather than a number?
inline bool is_condition(Op op) { return op >= Op::less && op <= Op::logical_not; }

struct Node {
  Op op;
  std::vector<int> args;  // children, all of smaller id
  int index = 0;          // variable slot, or the exponent of pow_int
  Rational value;         // for constants
};

// The DAG. Node ids are indices; children always precede parents, so
// evaluating nodes in id order is a topological order.
class Program {
 public:
  int constant(const Rational& q);
  int variable(int slot);
  int add(int a, int b);
  int sub(int a, int b);
  int mul(int a, int b);
  int div(int a, int b);
  int neg(int a);
  int min(std::vector<int> args);
  int max(std::vector<int> args);
  int sqrt(int a);
  int square(int a);
  int pow_int(int a, unsigned n);
  int unary(Op op, int a);  // exp, log, tanh, floor
  // Conditions: a < b (strict) or a <= b; and, or, not of conditions.
  int less(int a, int b, bool strict);
  int logical(Op op, std::vector<int> args);
  // if(condition, a, b); a itself when both branches are one node.
  int select(int condition, int a, int b);
  bool has_conditions() const { return has_conditions_; }

  const Node& node(int id) const { return nodes_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return nodes_.size(); }
  bool is_constant(int id, const Rational& q) const;

  // a - b with both sides expanded into a sum of monomials (rational
  // coefficients, products of variable powers) when both are polynomial:
  // built from constants, variables, +, -, *, negation, squares, integer
  // powers and division by a constant (0 / d counts as 0). Then terms that cancel are gone
  // ((c - e (v - e b)) - (v - e b)^2/(2 b) - (c - v^2/(2 b)) = e^2 b/2).
  // Otherwise, or when nothing cancels or the expansion would pass
  // max_terms, it is sub(a, b).
  int expanded_sub(int a, int b, std::size_t max_terms = 64);
  // a - b expanded with every node that does not expand as an atom (a
  // division by a variable, a min, ...), where that cancels something and
  // expanded_sub does not expand; else -1.
  int expanded_sub_opaque(int a, int b, std::size_t max_terms = 512);
  // A readable infix form, for reports and tests.
  std::string to_string(int id, const std::vector<std::string>& variable_names) const;

 private:
  int intern(Node n);
  int lattice(Op op, std::vector<int> args);
  std::vector<Node> nodes_;
  std::map<std::string, int> index_;  // structural key -> id
  bool has_conditions_ = false;
};

// Makes a Program the one Expr operations build into, for a scope.
class ScopedProgram {
 public:
  explicit ScopedProgram(Program& p);
  ~ScopedProgram();
  ScopedProgram(const ScopedProgram&) = delete;
  ScopedProgram& operator=(const ScopedProgram&) = delete;

 private:
  Program* saved_;
};
Program& current_program();

// A node of the current program.
struct Expr {
  int id = -1;
  Expr() = default;
  Expr(int n);  // NOLINT: numeric literal, as the other number types allow
  static Expr of(int node_id) { Expr e; e.id = node_id; return e; }
  static Expr constant(const Rational& q) { return of(current_program().constant(q)); }
  static Expr variable(int slot) { return of(current_program().variable(slot)); }

  Expr operator-() const { return of(current_program().neg(id)); }
  Expr& operator+=(const Expr& b) { return *this = of(current_program().add(id, b.id)); }
  Expr& operator-=(const Expr& b) { return *this = of(current_program().sub(id, b.id)); }
  Expr& operator*=(const Expr& b) { return *this = of(current_program().mul(id, b.id)); }
  Expr& operator/=(const Expr& b) { return *this = of(current_program().div(id, b.id)); }
  friend Expr operator+(Expr a, const Expr& b) { return a += b; }
  friend Expr operator-(Expr a, const Expr& b) { return a -= b; }
  friend Expr operator*(Expr a, const Expr& b) { return a *= b; }
  friend Expr operator/(Expr a, const Expr& b) { return a /= b; }
  friend Tri operator<(const Expr&, const Expr&) { return tri_unknown(); }
  friend Tri operator<=(const Expr&, const Expr&) { return tri_unknown(); }
  friend Tri operator>(const Expr&, const Expr&) { return tri_unknown(); }
  friend Tri operator>=(const Expr&, const Expr&) { return tri_unknown(); }
  friend Tri operator==(const Expr&, const Expr&) { return tri_unknown(); }
};

}  // namespace cfcert::sym

namespace cfcert::num {
template <> inline sym::Expr lift<sym::Expr>(const Rational& q) { return sym::Expr::constant(q); }
template <> inline sym::Expr from_count<sym::Expr>(long k) { return sym::Expr::constant(Rational(k)); }
inline sym::Expr min(const sym::Expr& a, const sym::Expr& b) {
  return sym::Expr::of(sym::current_program().min({a.id, b.id}));
}
inline sym::Expr max(const sym::Expr& a, const sym::Expr& b) {
  return sym::Expr::of(sym::current_program().max({a.id, b.id}));
}
inline sym::Expr square(const sym::Expr& x) { return sym::Expr::of(sym::current_program().square(x.id)); }
template <> inline sym::Expr pow_int<sym::Expr>(const sym::Expr& x, unsigned n) {
  return sym::Expr::of(sym::current_program().pow_int(x.id, n));
}
// |x| = max(x, -x): a lattice node, so that its slopes stay sound.
inline sym::Expr abs(const sym::Expr& x) {
  return sym::Expr::of(sym::current_program().max({x.id, sym::current_program().neg(x.id)}));
}
inline sym::Expr floor(const sym::Expr& x) {
  return sym::Expr::of(sym::current_program().unary(sym::Op::floor, x.id));
}
inline CheckedRoot<sym::Expr> sqrt_checked(const sym::Expr& x) {
  return {sym::Expr::of(sym::current_program().sqrt(x.id)), tri_unknown()};
}
}  // namespace cfcert::num
