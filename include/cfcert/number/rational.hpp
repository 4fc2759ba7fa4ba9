#pragma once
// Exact rationals (CGAL's GMP-backed Gmpq) and exact decimal text.
//
// A decimal such as "0.73" is read as 73/100 exactly: the text is parsed
// into an integer numerator and a power-of-ten denominator, never through
// a binary double.
#include <optional>
#include <string>
#include <utility>

#include <CGAL/Gmpq.h>

namespace cfcert {

using Rational = CGAL::Gmpq;

// Parses a number written as a decimal ("0.73", "-12", "1e-4", "2.5E+3",
// ".5") or as a fraction of integers ("100/3", "-7/2"). Returns nullopt on
// anything else (empty text, spaces, "nan", "inf", "1/0", "0x10").
std::optional<Rational> parse_rational(const std::string& text);

// Exact text: a terminating decimal when the denominator has only the
// factors 2 and 5 ("0.73", "-1.5", "30"), otherwise "p/q" ("100/3").
std::string to_exact_string(const Rational& q);

// The double nearest to q, ties to even (GMP's mpq_get_d truncates, so this
// is done by rounding the enclosing interval's ends); +-infinity beyond the
// largest finite double.
double to_nearest_double(const Rational& q);

// The tightest pair of doubles [lo, hi] with lo <= q <= hi.
std::pair<double, double> enclosing_doubles(const Rational& q);

// The rational value of a finite double (exact: every double is a dyadic
// rational).
Rational rational_from_double(double d);

// floor(q), exactly (the greatest integer <= q).
Rational floor_of(const Rational& q);
// ceil(q), exactly (the least integer >= q).
inline Rational ceil_of(const Rational& q) { return Rational(0) - floor_of(Rational(0) - q); }

// floor(q) as a long; q must fit.
long floor_to_long(const Rational& q);

}  // namespace cfcert
