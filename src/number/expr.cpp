#include "cfcert/number/expr.hpp"

#include <map>
#include <optional>

#include <algorithm>
#include <stdexcept>

namespace cfcert::sym {

namespace {
thread_local Program* current = nullptr;

const char* op_key(Op op) {
  switch (op) {
    case Op::constant: return "c";
    case Op::variable: return "x";
    case Op::add: return "+";
    case Op::sub: return "-";
    case Op::mul: return "*";
    case Op::div: return "/";
    case Op::neg: return "neg";
    case Op::min: return "min";
    case Op::max: return "max";
    case Op::sqrt: return "sqrt";
    case Op::square: return "sq";
    case Op::pow_int: return "pow";
    case Op::exp: return "exp";
    case Op::log: return "log";
    case Op::tanh: return "tanh";
    case Op::floor: return "floor";
    case Op::less: return "<";
    case Op::less_equal: return "<=";
    case Op::logical_and: return "and";
    case Op::logical_or: return "or";
    case Op::logical_not: return "not";
    case Op::select: return "if";
  }
  return "?";
}
}  // namespace

ScopedProgram::ScopedProgram(Program& p) : saved_(current) { current = &p; }
ScopedProgram::~ScopedProgram() { current = saved_; }

Program& current_program() {
  if (!current) throw std::logic_error("Expr used without a current sym::Program");
  return *current;
}

Expr::Expr(int n) : id(current_program().constant(Rational(n))) {}

int Program::intern(Node n) {
  std::string key = op_key(n.op);
  key += ':';
  if (n.op == Op::constant) key += to_exact_string(n.value);
  else key += std::to_string(n.index);
  for (int a : n.args) key += ',' + std::to_string(a);
  const auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(std::move(n));
  index_.emplace(std::move(key), id);
  return id;
}

bool Program::is_constant(int id, const Rational& q) const {
  const Node& n = node(id);
  return n.op == Op::constant && n.value == q;
}

int Program::constant(const Rational& q) {
  Node n{Op::constant, {}, 0, q};
  return intern(std::move(n));
}

int Program::variable(int slot) { return intern(Node{Op::variable, {}, slot, Rational(0)}); }

int Program::add(int a, int b) {
  const Node &na = node(a), &nb = node(b);
  if (na.op == Op::constant && nb.op == Op::constant) return constant(na.value + nb.value);
  if (is_constant(a, Rational(0))) return b;
  if (is_constant(b, Rational(0))) return a;
  // Canonical order, so that a + b and b + a are one node.
  return intern(Node{Op::add, {std::min(a, b), std::max(a, b)}, 0, Rational(0)});
}

int Program::sub(int a, int b) {
  if (a == b) return constant(Rational(0));
  const Node &na = node(a), &nb = node(b);
  if (na.op == Op::constant && nb.op == Op::constant) return constant(na.value - nb.value);
  if (is_constant(b, Rational(0))) return a;
  // (x + y) - x = y and x - (x + y) = -y: v(t) + e alpha (...) - v(t).
  if (na.op == Op::add && (na.args[0] == b || na.args[1] == b)) return na.args[0] == b ? na.args[1] : na.args[0];
  if (nb.op == Op::add && (nb.args[0] == a || nb.args[1] == a)) return neg(nb.args[0] == a ? nb.args[1] : nb.args[0]);
  // (x - y) - x = -y and x - (x - y) = y: a branch minus the state it starts from.
  if (na.op == Op::sub && na.args[0] == b) return neg(na.args[1]);
  if (nb.op == Op::sub && nb.args[0] == a) return nb.args[1];
  // (x - a) - (x - b) = b - a: a branch's margin minus a premise's margin
  // on the same quantity (the simplified Gipps speed against its solved
  // stopping-distance premise).
  if (na.op == Op::sub && nb.op == Op::sub && na.args[0] == nb.args[0]) {
    const int x_a = na.args[1], x_b = nb.args[1];
    return sub(x_b, x_a);
  }
  // (x + y) - (x - w) = y + w: a bound minus the model's other branch.
  if (na.op == Op::add && nb.op == Op::sub && (na.args[0] == nb.args[0] || na.args[1] == nb.args[0])) {
    const int y = na.args[0] == nb.args[0] ? na.args[1] : na.args[0], w = nb.args[1];
    return add(y, w);
  }
  // min(x_i) - b = min(x_i - b); b - min(x_i) = max(b - x_i); likewise max.
  // This is what lets a bound cancel against the branch equal to it.
  // (Copies first: building nodes may move the node vector.)
  const Op op_a = na.op, op_b = nb.op;
  if (op_a == Op::min || op_a == Op::max) {
    std::vector<int> parts;
    const std::vector<int> xs = na.args;
    for (int x : xs) parts.push_back(sub(x, b));
    return op_a == Op::min ? min(parts) : max(parts);
  }
  if (op_b == Op::min || op_b == Op::max) {
    std::vector<int> parts;
    const std::vector<int> xs = nb.args;
    for (int x : xs) parts.push_back(sub(a, x));
    return op_b == Op::min ? max(parts) : min(parts);
  }
  return intern(Node{Op::sub, {a, b}, 0, Rational(0)});
}

namespace {
// A monomial: sorted (variable slot, power) pairs; the empty one is 1.
using Monomial = std::vector<std::pair<int, unsigned>>;
using Polynomial = std::map<Monomial, Rational>;

Monomial times(const Monomial& a, const Monomial& b) {
  Monomial out;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) out.push_back(a[i++]);
    else if (i == a.size() || b[j].first < a[i].first) out.push_back(b[j++]);
    else out.push_back({a[i].first, a[i].second + b[j].second}), ++i, ++j;
  }
  return out;
}

void add_to(Polynomial& p, const Monomial& m, const Rational& c) {
  auto [it, fresh] = p.emplace(m, c);
  if (!fresh) it->second = it->second + c;
  if (it->second == Rational(0)) p.erase(it);
}

std::optional<Polynomial> product(const Polynomial& a, const Polynomial& b, std::size_t max_terms) {
  Polynomial out;
  for (const auto& [ma, ca] : a)
    for (const auto& [mb, cb] : b) {
      add_to(out, times(ma, mb), ca * cb);
      if (out.size() > max_terms) return std::nullopt;
    }
  return out;
}

// A square root sqrt(X) whose X expands is an atom of the polynomial, at
// slot atom_slot + its node; atom^2 is reduced to X. That is exact wherever
// the root is defined, the only place the expression means anything (a
// Gipps-type template: (sqrt(X) - b)^2 + 2 b sqrt(X) = X + b^2).
constexpr int atom_slot = 1 << 24;
// With opaque atoms, any other node that does not expand (a division by a
// variable, a min, a root of what does not expand) is an atom too, at slot
// opaque_slot + its node: a polynomial identity over such atoms is exact
// algebra, so x - y with x, y sharing a node cancels (the IDM's v(t+e) = v +
// e a, with a its acceleration node, in a template's step).
constexpr int opaque_slot = 1 << 26;

struct Expander {
  const Program& g;
  std::size_t max_terms;
  bool opaque = false;
  std::map<int, std::optional<Polynomial>> memo;  // the DAG shares nodes: expand each once
  std::map<int, Polynomial> atoms;                 // slot -> the root's argument

  // Every atom^k, k >= 2, replaced by atom^(k mod 2) X^(k div 2).
  std::optional<Polynomial> reduced(Polynomial p) {
    for (int round = 0; round < 8; ++round) {
      bool again = false;
      Polynomial out;
      for (const auto& [m, c] : p) {
        Monomial rest;
        std::optional<Polynomial> factor;
        for (const auto& [slot, power] : m) {
          if (slot < atom_slot || slot >= opaque_slot || power < 2) {
            rest.push_back({slot, power});
            continue;
          }
          if (power % 2) rest.push_back({slot, 1u});
          Polynomial x{{Monomial{}, Rational(1)}};
          for (unsigned i = 0; i < power / 2; ++i) {
            auto q = product(x, atoms.at(slot), max_terms);
            if (!q) return std::nullopt;
            x = std::move(*q);
          }
          if (factor) {
            auto q = product(*factor, x, max_terms);
            if (!q) return std::nullopt;
            factor = std::move(*q);
          } else {
            factor = std::move(x);
          }
        }
        if (!factor) {
          add_to(out, m, c);
          continue;
        }
        again = true;
        auto q = product(Polynomial{{rest, c}}, *factor, max_terms);
        if (!q) return std::nullopt;
        for (const auto& [mq, cq] : *q) add_to(out, mq, cq);
        if (out.size() > max_terms) return std::nullopt;
      }
      p = std::move(out);
      if (!again) return p;
    }
    return std::nullopt;
  }

  std::optional<Polynomial> of(int id) {
    if (auto it = memo.find(id); it != memo.end()) return it->second;
    std::optional<Polynomial> r = compute(id);
    if (r && r->size() > max_terms) r.reset();
    return memo[id] = r;
  }
  std::optional<Polynomial> compute(int id) {
    std::optional<Polynomial> r = compute_polynomial(id);
    if (!r && opaque && !is_condition(g.node(id).op)) r = Polynomial{{Monomial{{opaque_slot + id, 1u}}, Rational(1)}};
    return r;
  }
  std::optional<Polynomial> compute_polynomial(int id) {
    const Node& n = g.node(id);
    switch (n.op) {
      case Op::constant: {
        Polynomial p;
        if (n.value != Rational(0)) p[{}] = n.value;
        return p;
      }
      case Op::variable: return Polynomial{{Monomial{{n.index, 1u}}, Rational(1)}};
      case Op::add:
      case Op::sub: {
        const auto a = of(n.args[0]), b = of(n.args[1]);
        if (!a || !b) return std::nullopt;
        Polynomial p = *a;
        for (const auto& [m, c] : *b) add_to(p, m, n.op == Op::add ? c : -c);
        return p;
      }
      case Op::neg: {
        auto a = of(n.args[0]);
        if (!a) return std::nullopt;
        for (auto& [m, c] : *a) c = -c;
        return a;
      }
      case Op::mul: {
        const auto a = of(n.args[0]), b = of(n.args[1]);
        if (!a || !b) return std::nullopt;
        auto q = product(*a, *b, max_terms);
        if (!q || atoms.empty()) return q;
        return reduced(std::move(*q));
      }
      case Op::sqrt: {
        const auto a = of(n.args[0]);
        if (!a) return std::nullopt;
        const int slot = atom_slot + id;
        atoms[slot] = *a;
        return Polynomial{{Monomial{{slot, 1u}}, Rational(1)}};
      }
      case Op::div: {
        const Node& d = g.node(n.args[1]);
        // 0 / d is 0 wherever it is defined (a stationary leader's braking
        // distance 0^2 / (2 beta) with beta ranging).
        if (g.node(n.args[0]).op == Op::constant && g.node(n.args[0]).value == Rational(0)) return Polynomial{};
        if (d.op != Op::constant || d.value == Rational(0)) return std::nullopt;
        auto a = of(n.args[0]);
        if (!a) return std::nullopt;
        for (auto& [m, c] : *a) c = c / d.value;
        return a;
      }
      case Op::square:
      case Op::pow_int: {
        const auto a = of(n.args[0]);
        if (!a) return std::nullopt;
        const unsigned k = n.op == Op::square ? 2u : static_cast<unsigned>(n.index);
        Polynomial p{{Monomial{}, Rational(1)}};
        for (unsigned i = 0; i < k; ++i) {
          auto q = product(p, *a, max_terms);
          if (!q) return std::nullopt;
          p = std::move(*q);
          if (!atoms.empty()) {
            auto r = reduced(std::move(p));
            if (!r) return std::nullopt;
            p = std::move(*r);
          }
        }
        return p;
      }
      default: return std::nullopt;  // min, max
    }
  }
};
}  // namespace

namespace {
// a - b expanded, or -1 when a side does not expand or nothing cancels.
int expanded_difference(Program& g, int a, int b, std::size_t max_terms, bool opaque) {
  Expander ex{g, max_terms, opaque, {}, {}};
  const auto pa = ex.of(a), pb = ex.of(b);
  if (!pa || !pb) return -1;
  Polynomial d = *pa;
  for (const auto& [m, c] : *pb) add_to(d, m, -c);
  if (d.size() >= pa->size() + pb->size()) return -1;  // nothing cancelled
  // Rebuild: the sum of c * x_1^k_1 * ... in a fixed order.
  int sum = g.constant(Rational(0));
  for (const auto& [m, c] : d) {
    int term = g.constant(c);
    for (const auto& [slot, power] : m) {
      const int base = slot >= opaque_slot ? slot - opaque_slot : slot >= atom_slot ? slot - atom_slot : g.variable(slot);
      term = g.mul(term, power == 1 ? base : g.pow_int(base, power));
    }
    sum = g.add(sum, term);
  }
  return sum;
}
}  // namespace

int Program::expanded_sub(int a, int b, std::size_t max_terms) {
  const int d = expanded_difference(*this, a, b, max_terms, false);
  return d >= 0 ? d : sub(a, b);
}

int Program::expanded_sub_opaque(int a, int b, std::size_t max_terms) {
  if (expanded_difference(*this, a, b, max_terms, false) >= 0) return -1;  // expanded_sub has it
  return expanded_difference(*this, a, b, max_terms, true);
}

int Program::mul(int a, int b) {
  const Node &na = node(a), &nb = node(b);
  if (na.op == Op::constant && nb.op == Op::constant) return constant(na.value * nb.value);
  if (is_constant(a, Rational(1))) return b;
  if (is_constant(b, Rational(1))) return a;
  if (is_constant(a, Rational(0)) || is_constant(b, Rational(0))) return constant(Rational(0));
  return intern(Node{Op::mul, {std::min(a, b), std::max(a, b)}, 0, Rational(0)});
}

int Program::div(int a, int b) {
  const Node &na = node(a), &nb = node(b);
  if (na.op == Op::constant && nb.op == Op::constant && nb.value != Rational(0))
    return constant(na.value / nb.value);
  if (is_constant(b, Rational(1))) return a;
  return intern(Node{Op::div, {a, b}, 0, Rational(0)});
}

int Program::neg(int a) {
  const Node& na = node(a);
  if (na.op == Op::constant) return constant(-na.value);
  if (na.op == Op::neg) return na.args[0];
  return intern(Node{Op::neg, {a}, 0, Rational(0)});
}

int Program::lattice(Op op, std::vector<int> args) {
  // Flatten nested min/max of the same kind, fold the constants into one,
  // and sort, so that min(a, min(b, c)) and min(c, b, a) are one node.
  std::vector<int> flat;
  std::optional<Rational> folded;
  for (int a : args) {
    const Node& n = node(a);
    if (n.op == op) {
      for (int c : n.args) flat.push_back(c);
    } else {
      flat.push_back(a);
    }
  }
  std::vector<int> kept;
  for (int a : flat) {
    const Node& n = node(a);
    if (n.op == Op::constant) {
      if (!folded) folded = n.value;
      else if (op == Op::min ? n.value < *folded : *folded < n.value) folded = n.value;
    } else {
      kept.push_back(a);
    }
  }
  if (folded) kept.push_back(constant(*folded));
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  if (kept.size() == 1) return kept[0];
  return intern(Node{op, std::move(kept), 0, Rational(0)});
}

int Program::min(std::vector<int> args) { return lattice(Op::min, std::move(args)); }
int Program::max(std::vector<int> args) { return lattice(Op::max, std::move(args)); }

int Program::sqrt(int a) { return intern(Node{Op::sqrt, {a}, 0, Rational(0)}); }

int Program::square(int a) {
  const Node& na = node(a);
  if (na.op == Op::constant) return constant(na.value * na.value);
  return intern(Node{Op::square, {a}, 0, Rational(0)});
}

int Program::pow_int(int a, unsigned n) {
  if (n == 0) return constant(Rational(1));
  if (n == 1) return a;
  const Node& na = node(a);
  if (na.op == Op::constant) {
    Rational r(1);
    for (unsigned i = 0; i < n; ++i) r = r * na.value;
    return constant(r);
  }
  return intern(Node{Op::pow_int, {a}, static_cast<int>(n), Rational(0)});
}

int Program::unary(Op op, int a) {
  if (op != Op::exp && op != Op::log && op != Op::tanh && op != Op::floor)
    throw std::logic_error("Program::unary: not exp, log, tanh or floor");
  if (op == Op::floor && node(a).op == Op::constant) {
    const Rational q = node(a).value;
    return constant(Rational(floor_of(q)));
  }
  return intern(Node{op, {a}, 0, Rational(0)});
}

int Program::less(int a, int b, bool strict) {
  has_conditions_ = true;
  return intern(Node{strict ? Op::less : Op::less_equal, {a, b}, 0, Rational(0)});
}

int Program::logical(Op op, std::vector<int> args) {
  if (!is_condition(op) || op == Op::less || op == Op::less_equal)
    throw std::logic_error("Program::logical: not and, or or not");
  has_conditions_ = true;
  return intern(Node{op, std::move(args), 0, Rational(0)});
}

int Program::select(int condition, int a, int b) {
  if (a == b) return a;
  has_conditions_ = true;
  return intern(Node{Op::select, {condition, a, b}, 0, Rational(0)});
}

std::string Program::to_string(int id, const std::vector<std::string>& names) const {
  const Node& n = node(id);
  auto arg = [&](std::size_t i) { return to_string(n.args[i], names); };
  auto list = [&]() {
    std::string s;
    for (std::size_t i = 0; i < n.args.size(); ++i) s += (i ? ", " : "") + arg(i);
    return s;
  };
  switch (n.op) {
    case Op::constant: return to_exact_string(n.value);
    case Op::variable:
      return static_cast<std::size_t>(n.index) < names.size() ? names[static_cast<std::size_t>(n.index)]
                                                              : "x" + std::to_string(n.index);
    case Op::add: return "(" + arg(0) + " + " + arg(1) + ")";
    case Op::sub: return "(" + arg(0) + " - " + arg(1) + ")";
    case Op::mul: return arg(0) + "*" + arg(1);
    case Op::div: return arg(0) + "/" + arg(1);
    case Op::neg: return "-" + arg(0);
    case Op::min: return "min(" + list() + ")";
    case Op::max: return "max(" + list() + ")";
    case Op::sqrt: return "sqrt(" + arg(0) + ")";
    case Op::square: return arg(0) + "^2";
    case Op::pow_int: return arg(0) + "^" + std::to_string(n.index);
    case Op::exp: return "exp(" + arg(0) + ")";
    case Op::log: return "log(" + arg(0) + ")";
    case Op::tanh: return "tanh(" + arg(0) + ")";
    case Op::floor: return "floor(" + arg(0) + ")";
    case Op::less: return "(" + arg(0) + " < " + arg(1) + ")";
    case Op::less_equal: return "(" + arg(0) + " <= " + arg(1) + ")";
    case Op::logical_and: return "(" + arg(0) + " and " + arg(1) + ")";
    case Op::logical_or: return "(" + arg(0) + " or " + arg(1) + ")";
    case Op::logical_not: return "not " + arg(0);
    case Op::select: return "if(" + list() + ")";
  }
  return "?";
}

}  // namespace cfcert::sym
