#pragma once
// Evaluates a sym::Program on any number type with the operations of
// num:: (Interval, RationalInterval, Grad<C>), in node order.
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/gradient.hpp"
#include "cfcert/number/transcendental.hpp"

namespace cfcert::sym {

enum class EvalStatus {
  ok,       // every node is an enclosure of its value over the inputs
  partial,  // a sqrt (log) argument straddled 0: values enclose the defined part
  failed,   // a sqrt argument was certainly negative (a log's not positive),
            // or a division (or a derivative) was not bounded: no values
};

// The value a condition compares: the enclosure itself, or a gradient's value.
template <class N> const N& compared(const N& x) { return x; }
template <class C> const C& compared(const Grad<C>& x) { return x.v; }

// Lifts an exact constant into N (constants carry no derivative).
template <class N> struct ConstantLifter {
  static N lift(const Rational& q) { return num::lift<N>(q); }
};
template <class C> struct ConstantLifter<Grad<C>> {
  static Grad<C> lift(const Rational& q) { return Grad<C>::constant(num::lift<C>(q)); }
};
template <class C> struct ConstantLifter<Grad<Grad<C>>> {
  static Grad<Grad<C>> lift(const Rational& q) { return Grad<Grad<C>>::constant(Grad<C>::constant(num::lift<C>(q))); }
};

// Division where the quotient is defined. A division by 0 leaves the
// expression (and the model that computes it) undefined at that point, so
// for a denominator [0, w] or [-w, 0] the enclosure need only hold for
// denominators in (0, w] or [-w, 0): x / (0, w] with x >= 0 is
// [x_lo / w, +inf), not the whole line. Other types divide as they do.
template <class N> N divide_where_defined(const N& a, const N& b) { return a / b; }
template <class I> I divide_interval_where_defined(const I& a, const I& b) {
  const bool zero_lower = b.inf() == 0 && b.sup() > 0, zero_upper = b.sup() == 0 && b.inf() < 0;
  if (!zero_lower && !zero_upper) return a / b;
  const double inf = std::numeric_limits<double>::infinity();
  // a / (0, w]: the end nearest 0 is a / w (rounded outward), the other unbounded.
  const I edge = a / I(zero_lower ? b.sup() : b.inf());
  const bool same_sign = zero_lower ? a.inf() >= 0 : a.sup() <= 0;  // quotient >= 0
  const bool opposite = zero_lower ? a.sup() <= 0 : a.inf() >= 0;   // quotient <= 0
  if (same_sign) return I(std::max(0.0, edge.inf()), inf);
  if (opposite) return I(-inf, std::min(0.0, edge.sup()));
  return I(-inf, inf);
}
template <> inline Interval divide_where_defined<Interval>(const Interval& a, const Interval& b) {
  return divide_interval_where_defined(a, b);
}
template <> inline FastInterval divide_where_defined<FastInterval>(const FastInterval& a, const FastInterval& b) {
  return divide_interval_where_defined(a, b);
}

// log over the positive part of an enclosure reaching 0 (a gradient there
// has no bound: failed).
template <class N> N log_where_positive(const N& x) { return num::log_of_positive_part(x); }
template <class C> Grad<C> log_where_positive(const Grad<C>&) {
  throw std::domain_error("gradient: log of an enclosure that may be <= 0");
}

// Which argument each min and max took, and which way each if() went (1:
// then, 0: else), per node (-1: undecided): recorded over a box, then
// replayed at a point of it, so that the point's derivatives are those of
// the branch that holds on the whole box (where two arguments tie at the
// point, either could otherwise be taken).
struct Branches {
  enum Mode { record, replay } mode = record;
  std::vector<signed char> taken;
};

template <class N> class Evaluator {
 public:
  explicit Evaluator(const Program& p) : program_(p), constants_(p.size()) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.node(static_cast<int>(i)).op == Op::constant)
        constants_[i] = ConstantLifter<N>::lift(p.node(static_cast<int>(i)).value);
    if (p.has_conditions()) {
      consumed_.assign(p.size(), 0);
      for (std::size_t i = 0; i < p.size(); ++i)
        for (int a : p.node(static_cast<int>(i)).args) consumed_[static_cast<std::size_t>(a)] = 1;
    }
  }

  // variables[slot] is the value of variable `slot`; values gets one entry
  // per node.
  EvalStatus run(const std::vector<N>& variables, std::vector<N>& values, Branches* branches = nullptr) const {
    if (values.size() != program_.size()) values.resize(program_.size());
    const bool recording = branches && branches->mode == Branches::record;
    const bool replaying = branches && branches->mode == Branches::replay && branches->taken.size() == program_.size();
    if (recording) branches->taken.assign(program_.size(), -1);
    EvalStatus status = EvalStatus::ok;
    // Truth values of condition nodes (only programs with if() have any).
    std::vector<Tri> truth(program_.has_conditions() ? program_.size() : 0, Tri(true));
    // With if(): a sqrt or log certainly outside its domain leaves its node
    // (and what uses it) without a value, which matters only if it reaches
    // a node nothing uses (a result) other than through a decided if().
    const bool lazy = program_.has_conditions();
    std::vector<char> invalid(lazy ? program_.size() : 0, 0);
    try {
      for (std::size_t i = 0; i < program_.size(); ++i) {
        const Node& n = program_.node(static_cast<int>(i));
        auto at = [&](std::size_t k) -> const N& { return values[static_cast<std::size_t>(n.args[k])]; };
        if (lazy) {
          auto bad = [&](std::size_t k) { return invalid[static_cast<std::size_t>(n.args[k])] != 0; };
          if (n.op == Op::select) {
            const Tri c = truth[static_cast<std::size_t>(n.args[0])];
            const bool none = bad(0) || (certainly(c) ? bad(1) : certainly_not(c) ? bad(2) : bad(1) || bad(2));
            if (none) {
              invalid[i] = 1;
              continue;
            }
          } else {
            bool none = false;
            for (std::size_t k = 0; k < n.args.size(); ++k) none = none || bad(k);
            if (none) {
              invalid[i] = 1;
              continue;
            }
          }
        }
        switch (n.op) {
          case Op::constant: values[i] = constants_[i]; break;
          case Op::variable: values[i] = variables.at(static_cast<std::size_t>(n.index)); break;
          case Op::add: values[i] = at(0) + at(1); break;
          case Op::sub: values[i] = at(0) - at(1); break;
          case Op::mul: values[i] = at(0) * at(1); break;
          case Op::div: values[i] = divide_where_defined(at(0), at(1)); break;
          case Op::neg: values[i] = -at(0); break;
          case Op::min:
          case Op::max: {
            if (replaying && branches->taken[i] >= 0) {
              values[i] = at(static_cast<std::size_t>(branches->taken[i]));
              break;
            }
            N acc = at(0);
            int which = 0;
            for (std::size_t k = 1; k < n.args.size(); ++k) {
              if (recording && which >= 0) {
                const bool keep = n.op == Op::min ? certainly(compared(acc) <= compared(at(k))) : certainly(compared(acc) >= compared(at(k)));
                const bool take = n.op == Op::min ? certainly(compared(at(k)) <= compared(acc)) : certainly(compared(at(k)) >= compared(acc));
                which = keep ? which : take ? static_cast<int>(k) : -1;
              }
              acc = n.op == Op::min ? num::min(acc, at(k)) : num::max(acc, at(k));
            }
            if (recording) branches->taken[i] = static_cast<signed char>(n.args.size() < 127 ? which : -1);
            values[i] = acc;
            break;
          }
          case Op::sqrt: {
            const auto r = num::sqrt_checked(at(0));
            if (certainly_not(r.defined)) {
              if (!lazy) return EvalStatus::failed;
              invalid[i] = 1;
              break;
            }
            if (!certainly(r.defined)) status = EvalStatus::partial;
            values[i] = r.root;
            break;
          }
          case Op::square: values[i] = num::square(at(0)); break;
          case Op::pow_int: values[i] = num::pow_int(at(0), static_cast<unsigned>(n.index)); break;
          case Op::exp: values[i] = num::increasing(num::Increasing::exp, at(0)); break;
          case Op::tanh: values[i] = num::increasing(num::Increasing::tanh, at(0)); break;
          case Op::floor: values[i] = num::floor(at(0)); break;
          case Op::log: {
            const Tri positive(compared(at(0)) > compared(N(0)));
            if (certainly_not(positive)) {
              if (!lazy) return EvalStatus::failed;
              invalid[i] = 1;
              break;
            }
            if (certainly(positive)) {
              values[i] = num::increasing(num::Increasing::log, at(0));
            } else {
              status = EvalStatus::partial;
              values[i] = log_where_positive(at(0));
            }
            break;
          }
          case Op::less: truth[i] = Tri(compared(at(0)) < compared(at(1))); break;
          case Op::less_equal: truth[i] = Tri(compared(at(0)) <= compared(at(1))); break;
          case Op::logical_and: truth[i] = truth[static_cast<std::size_t>(n.args[0])] & truth[static_cast<std::size_t>(n.args[1])]; break;
          case Op::logical_or: truth[i] = truth[static_cast<std::size_t>(n.args[0])] | truth[static_cast<std::size_t>(n.args[1])]; break;
          case Op::logical_not: truth[i] = !truth[static_cast<std::size_t>(n.args[0])]; break;
          case Op::select: {
            Tri c = truth[static_cast<std::size_t>(n.args[0])];
            if (replaying && branches->taken[i] >= 0) c = Tri(branches->taken[i] == 1);
            if (recording) branches->taken[i] = certainly(c) ? 1 : certainly_not(c) ? 0 : -1;
            values[i] = certainly(c) ? at(1) : certainly_not(c) ? at(2) : num::hull(at(1), at(2));
            break;
          }
        }
      }
    } catch (const std::domain_error&) {
      return EvalStatus::failed;
    }
    for (std::size_t i = 0; i < invalid.size(); ++i)
      if (invalid[i] && !consumed_[i]) return EvalStatus::failed;
    return status;
  }

 private:
  const Program& program_;
  std::vector<N> constants_;
  std::vector<char> consumed_;  // with if(): is the node an argument of another?
};

}  // namespace cfcert::sym
