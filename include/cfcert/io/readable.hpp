#pragma once
// Numbers for a person to read (tables, HTML, messages). Exact values stay in
// the JSON outputs; these texts say when they are approximate ("~").
#include <cstdint>
#include <string>

#include "cfcert/number/bounds.hpp"
#include "cfcert/number/rational.hpp"
#include "cfcert/number/rational_interval.hpp"

namespace cfcert {

// At most `digits` significant digits, trailing zeros cut, plain notation
// for 1e-4 <= |x| < 1e9 ("0.0001", "124.999", "-44.8"), else "1.5e-7".
std::string readable(double x, int digits = 7);

// The exact decimal when it has at most 10 significant digits ("0.73",
// "1.6", "30"), else "~" and 7 significant digits ("~33.33333").
std::string readable(const Rational& q);

// One value when both ends read the same ("~9.000671"), else "[lo, hi]".
std::string readable(const RationalInterval& x);
std::string readable(const Bounds& b);

// "1 box", "2 boxes".
std::string count_of(std::uint64_t n, const std::string& singular, const std::string& plural);

}  // namespace cfcert
