#pragma once
// A parsed formula evaluated on any of the models' number types: double,
// Interval, FastInterval and RationalInterval. Enclosures stay rigorous:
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

#include "cfcert/formula/formula.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert::formula {

// Rigorous enclosures of the increasing functions exp, log (argument > 0)
// and tanh on [lo, hi], as [down(lo), up(hi)].
enum class Increasing { exp, log, tanh };
std::pair<double, double> enclose_increasing(Increasing f, double lo, double hi);
std::pair<Rational, Rational> enclose_increasing(Increasing f, const Rational& lo, const Rational& hi);

namespace detail {
template <class N> N hull(const N& a, const N& b);
template <> inline double hull<double>(const double& a, const double&) { return a; }  // doubles always decide
template <> inline Interval hull<Interval>(const Interval& a, const Interval& b) {
  return Interval(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
template <> inline FastInterval hull<FastInterval>(const FastInterval& a, const FastInterval& b) {
  return FastInterval(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
template <> inline RationalInterval hull<RationalInterval>(const RationalInterval& a, const RationalInterval& b) {
  return RationalInterval(a.lower() < b.lower() ? a.lower() : b.lower(), a.upper() < b.upper() ? b.upper() : a.upper());
}

template <class N> N increasing(Increasing f, const N& x);
template <> inline double increasing<double>(Increasing f, const double& x) {
  switch (f) {
    case Increasing::exp: return std::exp(x);
    case Increasing::log: return std::log(x);
    case Increasing::tanh: return std::tanh(x);
  }
  return x;
}
template <> inline Interval increasing<Interval>(Increasing f, const Interval& x) {
  const auto [lo, hi] = enclose_increasing(f, x.inf(), x.sup());
  return Interval(lo, hi);
}
template <> inline FastInterval increasing<FastInterval>(Increasing f, const FastInterval& x) {
  const auto [lo, hi] = enclose_increasing(f, x.inf(), x.sup());
  return FastInterval(lo, hi);
}
template <> inline RationalInterval increasing<RationalInterval>(Increasing f, const RationalInterval& x) {
  const auto [lo, hi] = enclose_increasing(f, x.lower(), x.upper());
  return RationalInterval(lo, hi);
}

inline double abs(double x) { return std::fabs(x); }
inline Interval abs(const Interval& x) { return CGAL::abs(x); }
inline FastInterval abs(const FastInterval& x) { return CGAL::abs(x); }
inline RationalInterval abs(const RationalInterval& x) {
  const Rational zero(0), lo = x.lower(), hi = x.upper();
  if (!(lo < zero)) return x;
  if (!(zero < hi)) return RationalInterval(zero - hi, zero - lo);
  return RationalInterval(zero, zero - lo < hi ? hi : zero - lo);
}

// log on an enclosure that reaches 0 or below, where the formula is defined
// only on its positive part: unbounded below.
template <class N> N log_of_positive_part(const N& x) {
  if constexpr (std::is_same_v<N, RationalInterval>) {
    (void)x;
    throw std::domain_error("log of an enclosure reaching 0 (no rational lower bound)");
  } else {
    return N(-INFINITY, increasing(Increasing::log, N(num::upper(x))).sup());
  }
}
}  // namespace detail

template <class N> struct Evaluation {
  N value{};
  Tri defined{true};
};

// slots: the value of every name the formula was parsed against (and of
// the let definitions after them).
template <class N> Evaluation<N> evaluate(const Formula& f, const std::vector<N>& slots) {
  std::vector<N> value(f.nodes.size(), N(0));
  std::vector<Tri> truth(f.nodes.size(), Tri(true));
  Tri defined(true);
  const N zero(0);
  for (std::size_t i = 0; i < f.nodes.size(); ++i) {
    const Node& n = f.nodes[i];
    auto v = [&](std::size_t k) -> const N& { return value[static_cast<std::size_t>(n.args[k])]; };
    auto t = [&](std::size_t k) { return truth[static_cast<std::size_t>(n.args[k])]; };
    switch (n.op) {
      case Op::number: value[i] = num::lift<N>(n.value); break;
      case Op::name: value[i] = slots.at(static_cast<std::size_t>(n.slot)); break;
      case Op::neg: value[i] = zero - v(0); break;
      case Op::add: value[i] = v(0) + v(1); break;
      case Op::sub: value[i] = v(0) - v(1); break;
      case Op::mul: value[i] = v(0) * v(1); break;
      case Op::div: {
        // Undefined where the divisor is 0: certainly when it is 0, possibly
        // when an enclosure reaches it (whose quotient is then unbounded:
        // the whole line for intervals, an error for exact rationals).
        const Tri is_zero = Tri(v(1) >= zero) & Tri(v(1) <= zero);
        defined = defined & !is_zero;
        value[i] = certainly(is_zero) ? zero : v(0) / v(1);
        break;
      }
      case Op::pow_int: {
        const unsigned k = static_cast<unsigned>(n.exponent < 0 ? -n.exponent : n.exponent);
        const N p = num::pow_int(v(0), k);
        if (n.exponent >= 0) {
          value[i] = p;
        } else {
          const Tri is_zero = Tri(p >= zero) & Tri(p <= zero);
          defined = defined & !is_zero;
          value[i] = certainly(is_zero) ? zero : N(1) / p;
        }
        break;
      }
      case Op::sqrt: {
        const auto r = num::sqrt_checked(v(0));
        defined = defined & r.defined;
        value[i] = r.root;
        break;
      }
      case Op::abs: value[i] = detail::abs(v(0)); break;
      case Op::exp: value[i] = detail::increasing(Increasing::exp, v(0)); break;
      case Op::tanh: value[i] = detail::increasing(Increasing::tanh, v(0)); break;
      case Op::log: {
        const Tri positive(v(0) > zero);
        defined = defined & positive;
        if (certainly(positive)) {
          value[i] = detail::increasing(Increasing::log, v(0));
        } else if (certainly_not(positive)) {
          value[i] = zero;
        } else if constexpr (num::is_enclosure<N>) {
          value[i] = detail::log_of_positive_part(v(0));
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
        value[i] = certainly(t(0)) ? v(1) : certainly_not(t(0)) ? v(2) : detail::hull(v(1), v(2));
        break;
      case Op::less: truth[i] = Tri(v(0) < v(1)); break;
      case Op::less_equal: truth[i] = Tri(v(0) <= v(1)); break;
      case Op::greater: truth[i] = Tri(v(0) > v(1)); break;
      case Op::greater_equal: truth[i] = Tri(v(0) >= v(1)); break;
      case Op::logical_and: truth[i] = t(0) & t(1); break;
      case Op::logical_or: truth[i] = t(0) | t(1); break;
      case Op::logical_not: truth[i] = !t(0); break;
    }
  }
  return {value.empty() ? zero : value.back(), defined};
}

}  // namespace cfcert::formula
