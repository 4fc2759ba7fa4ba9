#pragma once
// Forward-mode derivatives over an enclosure type C (Interval or
// RationalInterval): a value and the enclosures of its partial derivatives
// over a box. Used for the monotonicity test: if every partial derivative
// in x_i on a box is >= 0, the minimum over the box lies on the face
// x_i = lower end.
//
// min and max are not differentiable where their arguments cross; there
// the derivative enclosure is the hull of both arguments' derivatives,
// which contains Clarke's generalized gradient, so the monotonicity test
// stays sound for these piecewise-smooth functions (Lebourg's mean value
// theorem).
//
// Edge cases: division by an enclosure containing 0, and sqrt of an
// enclosure whose lower end is <= 0 (unbounded derivative), throw
// std::domain_error; callers treat that as "no derivative information".
#include <algorithm>
#include <stdexcept>
#include <vector>

#include <boost/container/small_vector.hpp>

#include "cfcert/number/ops.hpp"
#include "cfcert/number/transcendental.hpp"

namespace cfcert {

template <class C> C enclosure_hull(const C& a, const C& b);
template <> inline Interval enclosure_hull<Interval>(const Interval& a, const Interval& b) {
  return Interval(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
template <> inline FastInterval enclosure_hull<FastInterval>(const FastInterval& a, const FastInterval& b) {
  return FastInterval(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
template <> inline RationalInterval enclosure_hull<RationalInterval>(const RationalInterval& a,
                                                           const RationalInterval& b) {
  return RationalInterval(a.lower() < b.lower() ? a.lower() : b.lower(),
                          a.upper() < b.upper() ? b.upper() : a.upper());
}

// Partials inline up to a box's usual count of open sides: every
// operation makes a new gradient, and a heap block per node cost more than
// the arithmetic.
template <class C> using Partials = boost::container::small_vector<C, 4>;

template <class C> struct Grad {
  C v{};          // value enclosure
  Partials<C> d;  // d[i] = enclosure of d value / d x_i; missing entries are 0

  Grad() = default;
  Grad(int n) : v(n) {}  // NOLINT: numeric literal, a constant
  Grad(C value, Partials<C> derivatives) : v(std::move(value)), d(std::move(derivatives)) {}
  Grad(C value, const std::vector<C>& derivatives) : v(std::move(value)), d(derivatives.begin(), derivatives.end()) {}
  static Grad constant(const C& c) { return Grad{c, Partials<C>{}}; }
  static Grad variable(const C& range, std::size_t slot, std::size_t count) {
    Grad g{range, Partials<C>(count, C(0))};
    g.d[slot] = C(1);
    return g;
  }
  C partial(std::size_t i) const { return i < d.size() ? d[i] : C(0); }
};

// Nested, Grad<Grad<C>> carries second derivatives: the outer d[i] is a
// Grad<C> whose own d[j] encloses d^2/dx_i dx_j over the box. Conditions
// compare values; a hull of derivatives (a kink: min, max or an undecided
// if()) holds first derivatives only, so a second derivative through one
// is refused.
template <class C> auto operator<(const Grad<C>& a, const Grad<C>& b) { return a.v < b.v; }
template <class C> auto operator>(const Grad<C>& a, const Grad<C>& b) { return a.v > b.v; }
template <class C> auto operator<=(const Grad<C>& a, const Grad<C>& b) { return a.v <= b.v; }
template <class C> auto operator>=(const Grad<C>& a, const Grad<C>& b) { return a.v >= b.v; }
template <class C> Grad<C> enclosure_hull(const Grad<C>&, const Grad<C>&) {
  throw std::domain_error("second derivatives: a kink (min, max) that is undecided on the box");
}

namespace grad_detail {
template <class C, class F> Partials<C> combine(const Grad<C>& a, const Grad<C>& b, F f) {
  const std::size_t n = std::max(a.d.size(), b.d.size());
  Partials<C> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(f(a.partial(i), b.partial(i)));
  return out;
}
}  // namespace grad_detail

template <class C> Grad<C> operator+(const Grad<C>& a, const Grad<C>& b) {
  return {a.v + b.v, grad_detail::combine(a, b, [](const C& x, const C& y) { return x + y; })};
}
template <class C> Grad<C> operator-(const Grad<C>& a, const Grad<C>& b) {
  return {a.v - b.v, grad_detail::combine(a, b, [](const C& x, const C& y) { return x - y; })};
}
template <class C> Grad<C> operator-(const Grad<C>& a) {
  Grad<C> r{-a.v, Partials<C>{}};
  for (const C& x : a.d) r.d.push_back(-x);
  return r;
}
template <class C> Grad<C> operator*(const Grad<C>& a, const Grad<C>& b) {
  return {a.v * b.v, grad_detail::combine(a, b, [&](const C& x, const C& y) { return x * b.v + a.v * y; })};
}
template <class C> Grad<C> operator/(const Grad<C>& a, const Grad<C>& b) {
  if (!certainly(b.v > C(0)) && !certainly(b.v < C(0)))
    throw std::domain_error("gradient: division by an enclosure that may be 0");
  const C q = a.v / b.v;
  return {q, grad_detail::combine(a, b, [&](const C& x, const C& y) { return (x - q * y) / b.v; })};
}

namespace num {
template <class C> Grad<C> min(const Grad<C>& a, const Grad<C>& b) {
  if (certainly(a.v <= b.v)) return a;
  if (certainly(b.v <= a.v)) return b;
  return {num::min(a.v, b.v), grad_detail::combine(a, b, [](const C& x, const C& y) { return enclosure_hull(x, y); })};
}
template <class C> Grad<C> max(const Grad<C>& a, const Grad<C>& b) {
  if (certainly(a.v >= b.v)) return a;
  if (certainly(b.v >= a.v)) return b;
  return {num::max(a.v, b.v), grad_detail::combine(a, b, [](const C& x, const C& y) { return enclosure_hull(x, y); })};
}
template <class C> Grad<C> square(const Grad<C>& a) {
  Grad<C> r{num::square(a.v), Partials<C>{}};
  for (const C& x : a.d) r.d.push_back(C(2) * a.v * x);
  return r;
}
template <class C> CheckedRoot<Grad<C>> sqrt_checked(const Grad<C>& a) {
  if (!certainly(a.v > C(0))) throw std::domain_error("gradient: sqrt of an enclosure that may be <= 0");
  const auto root = num::sqrt_checked(a.v);
  Grad<C> r{root.root, Partials<C>{}};
  for (const C& x : a.d) r.d.push_back(x / (C(2) * root.root));
  return {r, Tri(true)};
}
// exp, log, tanh with their derivatives exp(x), 1/x and 1 - tanh(x)^2,
// each enclosed over the box.
template <class C> Grad<C> increasing(Increasing f, const Grad<C>& a) {
  if (f == Increasing::log && !certainly(a.v > C(0)))
    throw std::domain_error("gradient: log of an enclosure that may be <= 0");
  const C fv = num::increasing(f, a.v);
  const C slope = f == Increasing::exp ? fv : f == Increasing::log ? C(1) / a.v : C(1) - num::square(fv);
  Grad<C> r{fv, Partials<C>{}};
  for (const C& x : a.d) r.d.push_back(slope * x);
  return r;
}
// floor: a step function, its slope 0 where it is constant on the box and
// unbounded where the box holds a step.
template <class C> Grad<C> floor(const Grad<C>& a) {
  const C f = num::floor(a.v);
  if (!certainly(f <= f)) throw std::domain_error("gradient: floor of an enclosure holding a step");  // not one point
  return {f, Partials<C>(a.d.size(), C(0))};
}
// An undecided if(): the branches may disagree at the boundary, so no
// derivative bound holds across it.
template <class C> Grad<C> hull(const Grad<C>&, const Grad<C>&) {
  throw std::domain_error("gradient: an if() whose condition is undecided on the box");
}
}  // namespace num

}  // namespace cfcert
