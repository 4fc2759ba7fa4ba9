#pragma once
// The exact number type: a closed interval [lo, hi] with rational ends.
//
// Arithmetic on points is exact rational arithmetic, so a point stays a
// point through +, -, *, /, min and max. Only sqrt can widen it: the square
// root of a rational that is not a rational square is enclosed by two
// dyadic rationals sqrt_bits() bits apart (relative), so exact evaluation of
// a model with a square root gives a rigorous rational enclosure, tightened
// on demand by raising the precision (ScopedSqrtBits).
//
// Edge cases:
//  - division by an interval that contains 0 throws std::domain_error
//    (models check their divisors first; see num::sqrt_checked);
//  - sqrt of an interval with a negative lower end throws std::domain_error;
//  - comparisons return Tri, indeterminate when the intervals overlap (two
//    equal points compare certainly equal).
#include <stdexcept>

#include "cfcert/number/rational.hpp"
#include "cfcert/number/tri.hpp"

namespace cfcert {

class RationalInterval {
 public:
  RationalInterval() : lo_(0), hi_(0) {}
  RationalInterval(int n) : lo_(n), hi_(n) {}  // NOLINT: numeric literal
  RationalInterval(const Rational& q) : lo_(q), hi_(q) {}  // NOLINT: a point
  // Throws std::invalid_argument if lo > hi.
  RationalInterval(const Rational& lo, const Rational& hi);

  const Rational& lower() const { return lo_; }
  const Rational& upper() const { return hi_; }
  bool is_point() const { return lo_ == hi_; }
  Rational width() const { return hi_ - lo_; }

  RationalInterval operator-() const { return RationalInterval(-hi_, -lo_, unchecked{}); }
  RationalInterval& operator+=(const RationalInterval& b);
  RationalInterval& operator-=(const RationalInterval& b);
  RationalInterval& operator*=(const RationalInterval& b);
  RationalInterval& operator/=(const RationalInterval& b);

  friend RationalInterval operator+(RationalInterval a, const RationalInterval& b) { return a += b; }
  friend RationalInterval operator-(RationalInterval a, const RationalInterval& b) { return a -= b; }
  friend RationalInterval operator*(RationalInterval a, const RationalInterval& b) { return a *= b; }
  friend RationalInterval operator/(RationalInterval a, const RationalInterval& b) { return a /= b; }

  friend Tri operator<(const RationalInterval& a, const RationalInterval& b);
  friend Tri operator<=(const RationalInterval& a, const RationalInterval& b);
  friend Tri operator>(const RationalInterval& a, const RationalInterval& b) { return b < a; }
  friend Tri operator>=(const RationalInterval& a, const RationalInterval& b) { return b <= a; }
  friend Tri operator==(const RationalInterval& a, const RationalInterval& b);

  // Bits of the ends' numerators and denominators together.
  std::size_t bit_size() const;
  // Keeps the ends exact while bit_size() <= max_bits; beyond, rounds each
  // end outward to a dyadic rational with keep_bits significant bits, so
  // long exact runs stay a rigorous enclosure of bounded size.
  RationalInterval bounded(std::size_t max_bits, unsigned keep_bits) const;

  // Precision of square-root enclosures, in bits (default 64; per thread).
  static unsigned sqrt_bits();
  static void set_sqrt_bits(unsigned bits);

 private:
  struct unchecked {};
  RationalInterval(const Rational& lo, const Rational& hi, unchecked) : lo_(lo), hi_(hi) {}
  friend RationalInterval sqrt(const RationalInterval& x);
  friend RationalInterval min(const RationalInterval& a, const RationalInterval& b);
  friend RationalInterval max(const RationalInterval& a, const RationalInterval& b);
  friend RationalInterval square(const RationalInterval& x);

  Rational lo_, hi_;
};

// Square root enclosure; throws std::domain_error if x.lower() < 0.
RationalInterval sqrt(const RationalInterval& x);
RationalInterval min(const RationalInterval& a, const RationalInterval& b);
RationalInterval max(const RationalInterval& a, const RationalInterval& b);
// Tight square: [0, max(lo^2, hi^2)] when 0 lies inside.
RationalInterval square(const RationalInterval& x);

// Raises the sqrt precision for a scope, restoring it on exit.
class ScopedSqrtBits {
 public:
  explicit ScopedSqrtBits(unsigned bits) : saved_(RationalInterval::sqrt_bits()) {
    RationalInterval::set_sqrt_bits(bits);
  }
  ~ScopedSqrtBits() { RationalInterval::set_sqrt_bits(saved_); }
  ScopedSqrtBits(const ScopedSqrtBits&) = delete;
  ScopedSqrtBits& operator=(const ScopedSqrtBits&) = delete;

 private:
  unsigned saved_;
};

}  // namespace cfcert
