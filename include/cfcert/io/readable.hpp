#pragma once
// Numbers for a person to read (tables, HTML, messages). Exact values stay in
// the JSON outputs; these texts say when they are approximate ("~").
#include <cstdint>
#include <string>
#include <utility>

#include "cfcert/number/bounds.hpp"
#include "cfcert/number/rational.hpp"
#include "cfcert/number/rational_interval.hpp"

namespace cfcert {

// At most `digits` significant digits, trailing zeros cut, plain notation
// for 1e-4 <= |x| < 1e9 ("0.0001", "124.999", "-44.8"), else "1.5e-7".
std::string readable(double x, int digits = 7);

// The exact decimal when it has at most 10 significant digits ("0.73",
// "1.6", "30"), else "~" and `digits` significant digits ("~33.33333"), at
// any magnitude ("~-3e-329", not "~0").
std::string readable(const Rational& q, int digits = 7);

// One value when both ends read the same ("~9.000671"), else "[lo, hi]".
std::string readable(const RationalInterval& x, int digits = 7);
std::string readable(const Bounds& b, int digits = 7);

// Two values with as many digits (7 to 17) as it takes to tell them apart:
// the sides of a failed inequality never read as equal.
std::pair<std::string, std::string> readable_apart(const RationalInterval& a, const RationalInterval& b);
std::pair<std::string, std::string> readable_apart(const Bounds& a, const Bounds& b);

// The JSON "decimal" of an exact value: the shortest text of its nearest
// double, or 17 significant digits in exponent form where no double is
// near (below 1e-300 or above 1e300 in magnitude).
std::string decimal_text(const Rational& q);

// " m/s" for a unit, "" for a pure number ("1").
std::string unit_suffix(const std::string& unit);

// "1 box", "2 boxes".
std::string count_of(std::uint64_t n, const std::string& singular, const std::string& plural);

// [lo, hi], or a half-line where an end is open: "(-inf, 30]", "[7, +inf)";
// numbers readable, or exact with `exact`.
std::string range_reaching(const Rational& lo, const Rational& hi, bool below, bool above, bool exact = false);

}  // namespace cfcert
