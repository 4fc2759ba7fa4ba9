#pragma once
// exp, log and tanh on every number type, rigorously: they are increasing,
// so an enclosure of f over [lo, hi] is [down(f(lo)), up(f(hi))], each end
// computed by MPFR rounding in its direction (53 bits for doubles, 128 bits
// for exact rationals, read back exactly). Also abs and the hull of two
// enclosures.
//
// Edge cases: log needs an argument > 0; the callers (formula evaluation,
// the symbolic evaluator) decide definedness first. On an enclosure that
// only partly lies above 0, log_of_positive_part is unbounded below for
// intervals and throws std::domain_error for exact rationals (no finite
// lower bound exists).
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "cfcert/number/interval.hpp"
#include "cfcert/number/rational.hpp"
#include "cfcert/number/rational_interval.hpp"

namespace cfcert::num {

enum class Increasing { exp, log, tanh };
std::pair<double, double> enclose_increasing(Increasing f, double lo, double hi);
std::pair<Rational, Rational> enclose_increasing(Increasing f, const Rational& lo, const Rational& hi);

inline double increasing(Increasing f, double x) {
  switch (f) {
    case Increasing::exp: return std::exp(x);
    case Increasing::log: return std::log(x);
    case Increasing::tanh: return std::tanh(x);
  }
  return x;
}
template <bool P> CGAL::Interval_nt<P> increasing(Increasing f, const CGAL::Interval_nt<P>& x) {
  const auto [lo, hi] = enclose_increasing(f, x.inf(), x.sup());
  return CGAL::Interval_nt<P>(lo, hi);
}
inline RationalInterval increasing(Increasing f, const RationalInterval& x) {
  const auto [lo, hi] = enclose_increasing(f, x.lower(), x.upper());
  return RationalInterval(lo, hi);
}

inline double abs(double x) { return std::fabs(x); }
template <bool P> CGAL::Interval_nt<P> abs(const CGAL::Interval_nt<P>& x) { return CGAL::abs(x); }
inline RationalInterval abs(const RationalInterval& x) {
  const Rational zero(0), lo = x.lower(), hi = x.upper();
  if (!(lo < zero)) return x;
  if (!(zero < hi)) return RationalInterval(zero - hi, zero - lo);
  return RationalInterval(zero, zero - lo < hi ? hi : zero - lo);
}

// The smallest enclosure holding both (doubles: the first; a double
// comparison always decides, so callers never need it).
inline double hull(double a, double) { return a; }
template <bool P> CGAL::Interval_nt<P> hull(const CGAL::Interval_nt<P>& a, const CGAL::Interval_nt<P>& b) {
  return CGAL::Interval_nt<P>(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
inline RationalInterval hull(const RationalInterval& a, const RationalInterval& b) {
  return RationalInterval(a.lower() < b.lower() ? a.lower() : b.lower(), a.upper() < b.upper() ? b.upper() : a.upper());
}

// log over the part of x above 0, x reaching 0 or below.
template <class N> N log_of_positive_part(const N& x) {
  if constexpr (std::is_same_v<N, RationalInterval>) {
    (void)x;
    throw std::domain_error("log of an enclosure reaching 0 (no rational lower bound)");
  } else if constexpr (std::is_same_v<N, double>) {
    return std::log(x);
  } else {
    return N(-INFINITY, increasing(Increasing::log, N(x.sup())).sup());
  }
}

}  // namespace cfcert::num
