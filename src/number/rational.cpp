#include "cfcert/number/rational.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>

#include <CGAL/Interval_nt.h>
#include <gmp.h>

namespace cfcert {

namespace {

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// Rational from an optional sign followed by digits.
// Removes a leading sign from s; true if it was '-'.
bool take_sign(std::string& s) {
  if (s.empty() || (s[0] != '+' && s[0] != '-')) return false;
  const bool negative = s[0] == '-';
  s.erase(0, 1);
  return negative;
}

std::optional<Rational> parse_integer(const std::string& text) {
  std::string s = text;
  const bool negative = take_sign(s);
  if (!all_digits(s)) return std::nullopt;
  Rational q(s);
  return negative ? -q : q;
}

std::optional<Rational> parse_decimal(const std::string& text) {
  std::string s = text;
  const bool negative = take_sign(s);
  long exponent = 0;
  const auto epos = s.find_first_of("eE");
  if (epos != std::string::npos) {
    std::string exp_text = s.substr(epos + 1);
    s.erase(epos);
    std::string digits = exp_text;
    if (!digits.empty() && (digits[0] == '+' || digits[0] == '-')) digits.erase(0, 1);
    // Exponents are bounded so that 10^|exp| stays a reasonable integer.
    if (!all_digits(digits) || digits.size() > 4) return std::nullopt;
    exponent = std::strtol(exp_text.c_str(), nullptr, 10);
  }
  std::string int_part = s, frac_part;
  const auto dot = s.find('.');
  if (dot != std::string::npos) {
    int_part = s.substr(0, dot);
    frac_part = s.substr(dot + 1);
  }
  if (int_part.empty() && frac_part.empty()) return std::nullopt;
  if (!int_part.empty() && !all_digits(int_part)) return std::nullopt;
  if (!frac_part.empty() && !all_digits(frac_part)) return std::nullopt;
  if (dot != std::string::npos && int_part.empty() && frac_part.empty()) return std::nullopt;

  mpz_t numerator, ten_power;
  mpz_init(numerator);
  mpz_init(ten_power);
  const std::string digits = (int_part.empty() ? std::string("0") : int_part) + frac_part;
  mpz_set_str(numerator, digits.c_str(), 10);
  const long scale = static_cast<long>(frac_part.size()) - exponent;
  mpq_t q;
  mpq_init(q);
  if (scale >= 0) {
    mpz_ui_pow_ui(ten_power, 10, static_cast<unsigned long>(scale));
    mpq_set_num(q, numerator);
    mpq_set_den(q, ten_power);
  } else {
    mpz_ui_pow_ui(ten_power, 10, static_cast<unsigned long>(-scale));
    mpz_mul(numerator, numerator, ten_power);
    mpq_set_z(q, numerator);
  }
  mpq_canonicalize(q);
  Rational result(q);
  mpq_clear(q);
  mpz_clear(numerator);
  mpz_clear(ten_power);
  return negative ? -result : result;
}

}  // namespace

std::optional<Rational> parse_rational(const std::string& text) {
  const auto slash = text.find('/');
  if (slash != std::string::npos) {
    auto num = parse_integer(text.substr(0, slash));
    const std::string den_text = text.substr(slash + 1);
    if (!num || !all_digits(den_text)) return std::nullopt;
    Rational den(den_text);
    if (den == Rational(0)) return std::nullopt;
    return *num / den;
  }
  return parse_decimal(text);
}

namespace {

std::string take_gmp_string(char* s) {
  std::string out = s;
  void (*freefunc)(void*, size_t);
  mp_get_memory_functions(nullptr, nullptr, &freefunc);
  freefunc(s, out.size() + 1);
  return out;
}

}  // namespace

std::string to_exact_string(const Rational& q) {
  // Strip the factors 2 and 5 from the denominator; anything left means the
  // decimal expansion does not terminate.
  mpz_t rest, factor;
  mpz_init_set(rest, mpq_denref(q.mpq()));
  mpz_init_set_ui(factor, 2);
  const unsigned long twos = mpz_remove(rest, rest, factor);
  mpz_set_ui(factor, 5);
  const unsigned long fives = mpz_remove(rest, rest, factor);
  const bool terminating = mpz_cmp_ui(rest, 1) == 0;
  std::string out;
  if (!terminating) {
    out = take_gmp_string(mpq_get_str(nullptr, 10, q.mpq()));
  } else {
    // q = n / (2^a 5^b) = (n * 10^k / den) / 10^k with k = max(a, b).
    const unsigned long k = twos > fives ? twos : fives;
    mpz_ui_pow_ui(factor, 10, k);
    mpz_mul(rest, mpq_numref(q.mpq()), factor);
    mpz_divexact(rest, rest, mpq_denref(q.mpq()));
    const bool negative = mpz_sgn(rest) < 0;
    mpz_abs(rest, rest);
    std::string digits = take_gmp_string(mpz_get_str(nullptr, 10, rest));
    if (k > 0) {
      if (digits.size() <= k) digits.insert(0, k - digits.size() + 1, '0');
      digits.insert(digits.size() - k, ".");
    }
    out = (negative ? "-" : "") + digits;
  }
  mpz_clear(rest);
  mpz_clear(factor);
  return out;
}

std::pair<double, double> enclosing_doubles(const Rational& q) {
  // Numerator and denominator exact doubles (the common case: a box side,
  // a spec's decimal): one division, and the sign of its exact remainder
  // (an fma, exact for any rounding mode) says on which side of the
  // quotient q lies. The reduced q is a double only if its denominator is
  // a power of 2.
  const mpz_srcptr num = mpq_numref(q.mpq()), den = mpq_denref(q.mpq());
  if (mpz_sizeinbase(num, 2) <= 53 && mpz_sizeinbase(den, 2) <= 53) {
    const double n = mpz_get_d(num), d = mpz_get_d(den);
    const double r = n / d;
    if (mpz_popcount(den) == 1) return {r, r};
    const double remainder = std::fma(-r, d, n);
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (remainder > 0) return {r, std::nextafter(r, inf)};
    return {std::nextafter(r, -inf), r};
  }
  const auto iv = CGAL::to_interval(q);
  return {iv.first, iv.second};
}

double to_nearest_double(const Rational& q) {
  const auto [lo, hi] = enclosing_doubles(q);
  if (lo == hi) return lo;
  // Beyond the largest double: the nearest is the largest finite one or
  // infinity (rounding to nearest overflows only past it, so infinity).
  if (!std::isfinite(lo)) return lo;
  if (!std::isfinite(hi)) return hi;
  // q lies strictly between two adjacent doubles: pick the nearer, ties to even.
  const Rational rlo = rational_from_double(lo), rhi = rational_from_double(hi);
  const Rational dlo = q - rlo, dhi = rhi - q;
  if (dlo < dhi) return lo;
  if (dhi < dlo) return hi;
  std::int64_t bits;
  std::memcpy(&bits, &lo, sizeof bits);
  return (bits & 1) ? hi : lo;
}

Rational rational_from_double(double d) { return Rational(d); }

Rational floor_of(const Rational& q) {
  mpz_t f;
  mpz_init(f);
  mpz_fdiv_q(f, mpq_numref(q.mpq()), mpq_denref(q.mpq()));
  Rational r;
  mpq_set_z(r.mpq(), f);
  mpz_clear(f);
  return r;
}

long floor_to_long(const Rational& q) {
  mpz_t f;
  mpz_init(f);
  mpz_fdiv_q(f, mpq_numref(q.mpq()), mpq_denref(q.mpq()));
  const long r = mpz_get_si(f);
  mpz_clear(f);
  return r;
}

}  // namespace cfcert
