#include "cfcert/io/readable.hpp"

#include <mpfr.h>

#include <cmath>
#include <cstdio>

#include "cfcert/io/simulation_report.hpp"

namespace cfcert {

namespace {

// "1.500000" -> "1.5", "20.000" -> "20"; leaves an exponent alone.
std::string cut_zeros(std::string s) {
  const auto e = s.find('e');
  std::string exponent = e == std::string::npos ? "" : s.substr(e);
  if (e != std::string::npos) s.resize(e);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  return s + exponent;
}

// Significant digits of a decimal text, 0 for zero.
std::size_t significant_digits(const std::string& exact) {
  std::string d;
  for (char c : exact)
    if (c >= '0' && c <= '9') d += c;
  const auto first = d.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  d = d.substr(first);
  if (exact.find('.') == std::string::npos) {
    while (!d.empty() && d.back() == '0') d.pop_back();  // 3000000 has 1
  }
  return d.size();
}

}  // namespace

std::string readable(double x, int digits) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0) return "0";
  char buf[64];
  const double a = std::fabs(x);
  if (a >= 1e-4 && a < 1e9) {
    // Plain notation with `digits` significant digits.
    const int magnitude = static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, digits - 1 - magnitude);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
    std::string s = cut_zeros(buf);
    return s == "-0" ? "0" : s;
  }
  std::snprintf(buf, sizeof buf, "%.*e", std::max(0, digits - 1), x);
  std::string s = buf;  // "1.500000e-07"
  const auto e = s.find('e');
  std::string mantissa = cut_zeros(s.substr(0, e));
  int exponent = std::stoi(s.substr(e + 1));
  return mantissa + "e" + std::to_string(exponent);
}

namespace {

// q to `digits` significant digits in exponent form, at any magnitude.
std::string scientific(const Rational& q, int digits) {
  mpfr_t x;
  mpfr_init2(x, 128);
  mpfr_set_q(x, q.mpq(), MPFR_RNDN);
  mpfr_exp_t exponent = 0;
  char* text = mpfr_get_str(nullptr, &exponent, 10, static_cast<std::size_t>(digits), x, MPFR_RNDN);
  std::string m = text;
  mpfr_free_str(text);
  mpfr_clear(x);
  std::string sign;
  if (!m.empty() && m[0] == '-') sign = "-", m.erase(0, 1);
  std::string mantissa = m.substr(0, 1) + (m.size() > 1 ? "." + m.substr(1) : "");
  return sign + cut_zeros(mantissa) + "e" + std::to_string(static_cast<long>(exponent) - 1);
}

bool double_is_near(const Rational& q, double d) {
  if (std::isinf(d)) return false;
  if (d == 0) return q == Rational(0);
  return std::fabs(d) >= 1e-300;
}

}  // namespace

std::string readable(const Rational& q, int digits) {
  const std::string exact = to_exact_string(q);
  if (exact.find('/') == std::string::npos && significant_digits(exact) <= 10 && exact.size() <= 14) return exact;
  const double d = to_nearest_double(q);
  return "~" + (double_is_near(q, d) ? readable(d, digits) : scientific(q, digits));
}

std::string decimal_text(const Rational& q) {
  const double d = to_nearest_double(q);
  return double_is_near(q, d) ? format_double(d) : scientific(q, 17);
}

std::string readable(const RationalInterval& x, int digits) {
  if (x.is_point()) return readable(x.lower(), digits);
  const std::string lo = readable(x.lower(), digits), hi = readable(x.upper(), digits);
  auto bare = [](const std::string& s) { return s.rfind('~', 0) == 0 ? s.substr(1) : s; };
  if (bare(lo) == bare(hi)) return "~" + bare(lo);
  return "[" + lo + ", " + hi + "]";
}

std::string readable(const Bounds& b, int digits) {
  if (b.lo == b.hi) return readable(b.lo, digits);
  const std::string lo = readable(b.lo, digits), hi = readable(b.hi, digits);
  if (lo == hi) return "~" + lo;
  return "[" + lo + ", " + hi + "]";
}

template <class X> std::pair<std::string, std::string> apart(const X& a, const X& b) {
  for (int digits = 7;; ++digits) {
    std::pair<std::string, std::string> out{readable(a, digits), readable(b, digits)};
    if (out.first != out.second || digits >= 17) return out;
  }
}
std::pair<std::string, std::string> readable_apart(const RationalInterval& a, const RationalInterval& b) { return apart(a, b); }
std::pair<std::string, std::string> readable_apart(const Bounds& a, const Bounds& b) { return apart(a, b); }

std::string unit_suffix(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }

std::string count_of(std::uint64_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

std::string range_reaching(const Rational& lo, const Rational& hi, bool below, bool above, bool exact) {
  auto text = [&](const Rational& q) { return exact ? to_exact_string(q) : readable(q); };
  return (below ? std::string("(-inf") : "[" + text(lo)) + ", " + (above ? std::string("+inf)") : text(hi) + "]");
}

}  // namespace cfcert
