#pragma once
// A parsed formula evaluated on any of the models' number types: double,
// Interval, FastInterval, RationalInterval, and sym::Expr (which records it
// as an expression DAG, conditions and if() included, for the engines that
// run a model symbolically). Enclosures stay rigorous:
// exp, log and tanh are computed by MPFR rounding down at the lower end and
// up at the upper end (they are increasing), and exact rationals get the
// same two-sided enclosure at 128 bits.
//
// Undefinedness is reported, never a NaN: a division by 0, sqrt of a
// negative, log of a non-positive number make the formula undefined there
// (`defined` false; unknown when an enclosure only possibly reaches them).
// `if` on an undecided condition (an enclosure across its boundary) takes
// the hull of both branches.
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>
#include <type_traits>

#include "cfcert/formula/formula.hpp"
#include "cfcert/number/ops.hpp"
#include "cfcert/number/transcendental.hpp"
#include "cfcert/number/rational_interval.hpp"

namespace cfcert::formula {

// Bits an exact node value may take before it is rounded outward to
// exact_keep_bits significant bits per end.
inline constexpr std::size_t exact_max_bits = 8192;
inline constexpr unsigned exact_keep_bits = 512;

template <class N> struct Evaluation {
  N value{};
  Tri defined{true};
};

// Every node's value (numbers) or truth (conditions), and whether the
// formula is defined. For sym::Expr a condition's truth is unknown and its
// DAG node is in `condition`.
//
// Definedness is per node and lazy: an if() is undefined only where the
// branch it takes is (and its condition), `a and b` only where b is
// evaluated (a true), `a or b` where a is false; an enclosure on which the
// condition is undecided joins both ways (unknown unless they agree).
template <class N> struct NodeValues {
  std::vector<N> value;
  std::vector<Tri> truth;
  std::vector<Tri> def;        // is the node defined?
  std::vector<int> condition;  // sym::Expr only
  Tri defined{true};           // the last node's def
};

namespace detail {
template <class N> inline constexpr bool is_symbolic = std::is_same_v<N, sym::Expr>;

// Is x certainly 0, certainly not, or unknown? A symbolic value is decided
// only when it is a constant node.
template <class N> Tri is_zero(const N& x) {
  if constexpr (is_symbolic<N>) {
    const sym::Node& n = sym::current_program().node(x.id);
    if (n.op != sym::Op::constant) return tri_unknown();
    return Tri(n.value == Rational(0));
  } else {
    const N zero(0);
    return Tri(x >= zero) & Tri(x <= zero);
  }
}
// Is x > 0 (log) or >= 0 (sqrt)?
template <class N> Tri is_positive(const N& x, bool strict) {
  if constexpr (is_symbolic<N>) {
    const sym::Node& n = sym::current_program().node(x.id);
    if (n.op != sym::Op::constant) return tri_unknown();
    return Tri(strict ? Rational(0) < n.value : !(n.value < Rational(0)));
  } else {
    const N zero(0);
    return strict ? Tri(x > zero) : Tri(x >= zero);
  }
}
template <class N> N increasing(num::Increasing f, const N& x) {
  if constexpr (is_symbolic<N>) {
    const sym::Op op = f == num::Increasing::exp ? sym::Op::exp : f == num::Increasing::log ? sym::Op::log : sym::Op::tanh;
    return sym::Expr::of(sym::current_program().unary(op, x.id));
  } else {
    return num::increasing(f, x);
  }
}
}  // namespace detail

// slots: the value of every name the formula was parsed against (and of
// the let definitions after them).
//
// evaluate_into does the same for the first `end` nodes into a buffer the
// caller keeps (no allocation once it is large enough). A name node whose
// slot is negative, -1 - k, takes the value of node k (a definition
// evaluated earlier in the same node array).
// Nodes [begin, end): a later call may go on where an earlier one stopped.
// constants, when given, holds every number node's value lifted into N
// already (a cache: lifting an exact rational costs more than the node).
template <class N>
void evaluate_into(const Formula& f, const std::vector<N>& slots, NodeValues<N>& out, std::size_t begin,
                   std::size_t end, const std::vector<N>* constants = nullptr) {
  if (out.value.size() < end) out.value.resize(end, N(0));
  if (out.truth.size() < end) out.truth.resize(end, Tri(true));
  if (out.def.size() < end) out.def.resize(end, Tri(true));
  if constexpr (detail::is_symbolic<N>) {
    if (out.condition.size() < end) out.condition.resize(end, -1);
  }
  auto& value = out.value;
  auto& truth = out.truth;
  auto& def = out.def;
  const N zero(0);
  // Defined either way: certain only where both ways agree.
  const auto join = [](Tri x, Tri y) {
    if (certainly(x) && certainly(y)) return Tri(true);
    if (certainly_not(x) && certainly_not(y)) return Tri(false);
    return tri_unknown();
  };
  for (std::size_t i = begin; i < end; ++i) {
    const Node& n = f.nodes[i];
    auto df = [&](std::size_t k) { return def[static_cast<std::size_t>(n.args[k])]; };
    Tri defined(true);
    if (n.op == Op::if_then_else) {
      const Tri c = truth[static_cast<std::size_t>(n.args[0])];
      defined = df(0) & (certainly(c) ? df(1) : certainly_not(c) ? df(2) : join(df(1), df(2)));
    } else if (n.op == Op::logical_and || n.op == Op::logical_or) {
      const Tri a = truth[static_cast<std::size_t>(n.args[0])];
      const bool decides = n.op == Op::logical_and ? certainly_not(a) : certainly(a);
      const bool evaluates = n.op == Op::logical_and ? certainly(a) : certainly_not(a);
      defined = df(0) & (decides ? Tri(true) : evaluates ? df(1) : join(Tri(true), df(1)));
    } else {
      for (std::size_t k = 0; k < n.args.size(); ++k) defined = defined & df(k);
    }
    auto v = [&](std::size_t k) -> const N& { return value[static_cast<std::size_t>(n.args[k])]; };
    auto t = [&](std::size_t k) { return truth[static_cast<std::size_t>(n.args[k])]; };
    [[maybe_unused]] auto c = [&](std::size_t k) { return out.condition[static_cast<std::size_t>(n.args[k])]; };
    // A comparison: a < b (strict) or a <= b, arguments possibly swapped.
    auto compare = [&](const N& a, const N& b, bool strict) {
      if constexpr (detail::is_symbolic<N>) {
        out.condition[i] = sym::current_program().less(a.id, b.id, strict);
        truth[i] = tri_unknown();
      } else {
        truth[i] = strict ? Tri(a < b) : Tri(a <= b);
      }
    };
    auto logical = [&](sym::Op op, Tri result) {
      truth[i] = result;
      if constexpr (detail::is_symbolic<N>) {
        std::vector<int> args;
        for (std::size_t k = 0; k < n.args.size(); ++k) args.push_back(c(k));
        out.condition[i] = sym::current_program().logical(op, std::move(args));
        truth[i] = tri_unknown();
      }
    };
    switch (n.op) {
      case Op::number: value[i] = constants ? (*constants)[i] : num::lift<N>(n.value); break;
      case Op::name:
        value[i] = n.slot >= 0 ? slots[static_cast<std::size_t>(n.slot)] : value[static_cast<std::size_t>(-1 - n.slot)];
        if (n.slot < 0) defined = def[static_cast<std::size_t>(-1 - n.slot)];
        break;
      case Op::neg: value[i] = zero - v(0); break;
      case Op::add: value[i] = v(0) + v(1); break;
      case Op::sub: value[i] = v(0) - v(1); break;
      case Op::mul: value[i] = v(0) * v(1); break;
      case Op::div: {
        // Undefined where the divisor is 0: certainly when it is 0, possibly
        // when an enclosure reaches it (whose quotient is then unbounded:
        // the whole line for intervals, an error for exact rationals).
        // A guarded division is never evaluated where its divisor is 0.
        const Tri z = detail::is_zero(v(1));
        if (!n.guarded) defined = defined & !z;
        value[i] = certainly(z) ? zero : v(0) / v(1);
        break;
      }
      case Op::pow_int: {
        const unsigned k = static_cast<unsigned>(n.exponent < 0 ? -n.exponent : n.exponent);
        const N p = num::pow_int(v(0), k);
        if (n.exponent >= 0) {
          value[i] = p;
        } else {
          const Tri z = detail::is_zero(p);
          defined = defined & !z;
          value[i] = certainly(z) ? zero : N(1) / p;
        }
        break;
      }
      case Op::sqrt: {
        const auto r = num::sqrt_checked(v(0));
        defined = defined & (detail::is_symbolic<N> ? detail::is_positive(v(0), false) : r.defined);
        value[i] = r.root;
        break;
      }
      case Op::abs: value[i] = num::abs(v(0)); break;
      case Op::exp: value[i] = detail::increasing(num::Increasing::exp, v(0)); break;
      case Op::tanh: value[i] = detail::increasing(num::Increasing::tanh, v(0)); break;
      case Op::floor:
        if constexpr (detail::is_symbolic<N>) {
          value[i] = sym::Expr::of(sym::current_program().unary(sym::Op::floor, v(0).id));
        } else {
          value[i] = num::floor(v(0));
        }
        break;
      case Op::log: {
        const Tri positive = detail::is_positive(v(0), true);
        defined = defined & positive;
        if constexpr (detail::is_symbolic<N>) {
          value[i] = detail::increasing(num::Increasing::log, v(0));
        } else if (certainly(positive)) {
          value[i] = detail::increasing(num::Increasing::log, v(0));
        } else if (certainly_not(positive)) {
          value[i] = zero;
        } else {
          value[i] = num::log_of_positive_part(v(0));
        }
        break;
      }
      case Op::min: {
        N m = v(0);
        for (std::size_t k = 1; k < n.args.size(); ++k) m = num::min(m, v(k));
        value[i] = m;
        break;
      }
      case Op::max: {
        N m = v(0);
        for (std::size_t k = 1; k < n.args.size(); ++k) m = num::max(m, v(k));
        value[i] = m;
        break;
      }
      case Op::if_then_else:
        if constexpr (detail::is_symbolic<N>) {
          value[i] = sym::Expr::of(sym::current_program().select(c(0), v(1).id, v(2).id));
        } else {
          value[i] = certainly(t(0)) ? v(1) : certainly_not(t(0)) ? v(2) : num::hull(v(1), v(2));
        }
        break;
      case Op::less: compare(v(0), v(1), true); break;
      case Op::less_equal: compare(v(0), v(1), false); break;
      case Op::greater: compare(v(1), v(0), true); break;
      case Op::greater_equal: compare(v(1), v(0), false); break;
      case Op::logical_and: logical(sym::Op::logical_and, t(0) & t(1)); break;
      case Op::logical_or: logical(sym::Op::logical_or, t(0) | t(1)); break;
      case Op::logical_not: logical(sym::Op::logical_not, !t(0)); break;
    }
    def[i] = defined;
    // Exact values stay exact while short; a long chain of products (SUMO's
    // IDM sub-steps, two steps for the jerk) would grow without bound, so
    // beyond exact_max_bits each end is rounded outward (still an enclosure).
    if constexpr (std::is_same_v<N, RationalInterval>) value[i] = value[i].bounded(exact_max_bits, exact_keep_bits);
  }
  if (end > 0) out.defined = def[end - 1];
}

template <class N> NodeValues<N> evaluate_nodes(const Formula& f, const std::vector<N>& slots) {
  for (const Node& n : f.nodes)
    if (n.op == Op::name && (n.slot < 0 || static_cast<std::size_t>(n.slot) >= slots.size()))
      throw std::out_of_range("formula::evaluate: a name without a slot");
  NodeValues<N> out;
  evaluate_into(f, slots, out, 0, f.nodes.size());
  return out;
}

template <class N> Evaluation<N> evaluate(const Formula& f, const std::vector<N>& slots) {
  NodeValues<N> all = evaluate_nodes(f, slots);
  return {all.value.empty() ? N(0) : all.value.back(), all.defined};
}

}  // namespace cfcert::formula
