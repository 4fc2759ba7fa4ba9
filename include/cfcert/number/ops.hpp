#pragma once
// The operations every model is written against, for the three number types
// double, Interval and RationalInterval. Models use +, -, *, / and the
// comparison operators directly (wrapped in Tri) and the functions below.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "cfcert/number/interval.hpp"
#include "cfcert/number/rational.hpp"
#include "cfcert/number/rational_interval.hpp"
#include "cfcert/number/tri.hpp"

namespace cfcert::num {

// ---- lifting exact constants into a number type --------------------------
// double: the nearest double; Interval: the tightest enclosing interval;
// RationalInterval: the exact point.
template <class N> N lift(const Rational& q);
template <> inline double lift<double>(const Rational& q) { return to_nearest_double(q); }
template <> inline Interval lift<Interval>(const Rational& q) {
  const auto [lo, hi] = enclosing_doubles(q);
  return Interval(lo, hi);
}
template <> inline FastInterval lift<FastInterval>(const Rational& q) {
  const auto [lo, hi] = enclosing_doubles(q);
  return FastInterval(lo, hi);
}
template <> inline RationalInterval lift<RationalInterval>(const Rational& q) {
  return RationalInterval(q);
}

// An integer count (a step number) as a number type, exactly (|k| < 2^53).
template <class N> N from_count(long k);
template <> inline double from_count<double>(long k) { return static_cast<double>(k); }
template <> inline Interval from_count<Interval>(long k) { return Interval(static_cast<double>(k)); }
template <> inline FastInterval from_count<FastInterval>(long k) { return FastInterval(static_cast<double>(k)); }
template <> inline RationalInterval from_count<RationalInterval>(long k) { return RationalInterval(Rational(k)); }

// ---- min / max ------------------------------------------------------------
inline double min(double a, double b) { return std::min(a, b); }
inline double max(double a, double b) { return std::max(a, b); }
// Exact on the ends, no rounding involved.
inline Interval min(const Interval& a, const Interval& b) {
  return Interval(std::min(a.inf(), b.inf()), std::min(a.sup(), b.sup()));
}
inline Interval max(const Interval& a, const Interval& b) {
  return Interval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
inline FastInterval min(const FastInterval& a, const FastInterval& b) {
  return FastInterval(std::min(a.inf(), b.inf()), std::min(a.sup(), b.sup()));
}
inline FastInterval max(const FastInterval& a, const FastInterval& b) {
  return FastInterval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
inline RationalInterval min(const RationalInterval& a, const RationalInterval& b) {
  return cfcert::min(a, b);
}
inline RationalInterval max(const RationalInterval& a, const RationalInterval& b) {
  return cfcert::max(a, b);
}

// ---- squares and integer powers -------------------------------------------
inline double square(double x) { return x * x; }
inline Interval square(const Interval& x) { return CGAL::square(x); }
inline FastInterval square(const FastInterval& x) { return CGAL::square(x); }
inline RationalInterval square(const RationalInterval& x) { return cfcert::square(x); }

// x^n for n >= 0, tight for even n on enclosures that contain 0 (defined
// below, once every number type's square is declared).
template <class N> N pow_int(const N& x, unsigned n);

// ---- square root with its domain -----------------------------------------
// defined: is x >= 0? When it is certainly false, root is 0 and meaningless.
// When unknown (an enclosure straddling 0), root encloses sqrt over the
// non-negative part of x: a sound value for every state where the model is
// defined.
template <class N> struct CheckedRoot {
  N root;
  Tri defined;
};

inline CheckedRoot<double> sqrt_checked(double x) {
  if (std::isnan(x) || x < 0) return {0.0, Tri(false)};
  return {std::sqrt(x), Tri(true)};
}
template <bool P> CheckedRoot<CGAL::Interval_nt<P>> sqrt_checked(const CGAL::Interval_nt<P>& x) {
  using I = CGAL::Interval_nt<P>;
  if (x.sup() < 0) return {I(0), Tri(false)};
  if (x.inf() < 0) return {CGAL::sqrt(I(0, x.sup())), tri_unknown()};
  return {CGAL::sqrt(x), Tri(true)};
}
inline CheckedRoot<RationalInterval> sqrt_checked(const RationalInterval& x) {
  const Rational zero(0);
  if (x.upper() < zero) return {RationalInterval(0), Tri(false)};
  if (x.lower() < zero)
    return {cfcert::sqrt(RationalInterval(zero, x.upper())), tri_unknown()};
  return {cfcert::sqrt(x), Tri(true)};
}

// ---- floor ------------------------------------------------------------------
// Non-decreasing and exact on every type: floor of a double is a double, so
// an interval's image is [floor(lo), floor(hi)] with no rounding.
inline double floor(double x) { return std::floor(x); }
template <bool P> CGAL::Interval_nt<P> floor(const CGAL::Interval_nt<P>& x) {
  return CGAL::Interval_nt<P>(std::floor(x.inf()), std::floor(x.sup()));
}
inline RationalInterval floor(const RationalInterval& x) {
  return RationalInterval(floor_of(x.lower()), floor_of(x.upper()));
}

// ---- reading values back as doubles ---------------------------------------
inline double lower(double x) { return x; }
inline double upper(double x) { return x; }
inline double lower(const Interval& x) { return x.inf(); }
inline double upper(const Interval& x) { return x.sup(); }
inline double lower(const FastInterval& x) { return x.inf(); }
inline double upper(const FastInterval& x) { return x.sup(); }
inline double lower(const RationalInterval& x) { return enclosing_doubles(x.lower()).first; }
inline double upper(const RationalInterval& x) { return enclosing_doubles(x.upper()).second; }
// A representative double (the nearest double for exact points).
inline double approx(double x) { return x; }
inline double approx(const Interval& x) { return 0.5 * x.inf() + 0.5 * x.sup(); }
inline double approx(const FastInterval& x) { return 0.5 * x.inf() + 0.5 * x.sup(); }
inline double approx(const RationalInterval& x) {
  return to_nearest_double((x.lower() + x.upper()) / Rational(2));
}

// Does the enclosure hold the double d? (For double: equality.)
inline bool contains(double x, double d) { return x == d; }
inline bool contains(const Interval& x, double d) { return x.inf() <= d && d <= x.sup(); }
inline bool contains(const RationalInterval& x, double d) {
  const Rational q = rational_from_double(d);
  return !(q < x.lower()) && !(x.upper() < q);
}

template <class N> inline constexpr bool is_enclosure = !std::is_same_v<N, double>;

}  // namespace cfcert::num

// The symbolic and derivative types: their overloads of the operations above
// must be declared before any model template that calls them.
#include "cfcert/number/expr.hpp"
#include "cfcert/number/gradient.hpp"

namespace cfcert::num {
template <class N> N pow_int(const N& x, unsigned n) {
  if (n == 0) return N(1);
  if (n % 2 == 0) return num::square(pow_int(x, n / 2));
  return x * pow_int(x, n - 1);
}
}  // namespace cfcert::num
