#include "cfcert/number/rational_interval.hpp"

#include <gmp.h>

namespace cfcert {

namespace {
thread_local unsigned sqrt_precision_bits = 64;

// Lower (round_up = false) or upper rational bound of sqrt(q), q >= 0,
// of the form r / 2^k. Exact when q is the square of a rational.
Rational sqrt_bound(const Rational& q, bool round_up) {
  if (q == Rational(0)) return q;
  const mpz_srcptr num = mpq_numref(q.mpq());
  const mpz_srcptr den = mpq_denref(q.mpq());
  if (mpz_perfect_square_p(num) && mpz_perfect_square_p(den)) {
    mpz_t rn, rd;
    mpz_init(rn);
    mpz_init(rd);
    mpz_sqrt(rn, num);
    mpz_sqrt(rd, den);
    mpq_t r;
    mpq_init(r);
    mpq_set_num(r, rn);
    mpq_set_den(r, rd);
    mpq_canonicalize(r);
    Rational out(r);
    mpq_clear(r);
    mpz_clear(rn);
    mpz_clear(rd);
    return out;
  }
  // k fractional bits: enough for sqrt_bits of relative precision.
  long k = static_cast<long>(sqrt_precision_bits);
  const long magnitude = static_cast<long>(mpz_sizeinbase(num, 2)) -
                         static_cast<long>(mpz_sizeinbase(den, 2));
  if (magnitude < 0) k += (-magnitude) / 2 + 1;
  // s = floor(q * 4^k) = floor(num * 2^(2k) / den); r = isqrt(s).
  mpz_t s, r;
  mpz_init(s);
  mpz_init(r);
  mpz_mul_2exp(s, num, static_cast<mp_bitcnt_t>(2 * k));
  mpz_fdiv_q(s, s, den);
  mpz_sqrt(r, s);
  // r^2 <= s <= q 4^k, and (r+1)^2 > s means (r+1)^2 >= s+1 > q 4^k.
  if (round_up) mpz_add_ui(r, r, 1);
  mpq_t out;
  mpq_init(out);
  mpq_set_z(out, r);
  mpq_div_2exp(out, out, static_cast<mp_bitcnt_t>(k));
  Rational result(out);
  mpq_clear(out);
  mpz_clear(s);
  mpz_clear(r);
  return result;
}

const Rational& min_of(const Rational& a, const Rational& b) { return b < a ? b : a; }
const Rational& max_of(const Rational& a, const Rational& b) { return a < b ? b : a; }
}  // namespace

RationalInterval::RationalInterval(const Rational& lo, const Rational& hi) : lo_(lo), hi_(hi) {
  if (hi < lo) throw std::invalid_argument("RationalInterval: lower end above upper end");
}

unsigned RationalInterval::sqrt_bits() { return sqrt_precision_bits; }
void RationalInterval::set_sqrt_bits(unsigned bits) { sqrt_precision_bits = bits < 8 ? 8 : bits; }

RationalInterval& RationalInterval::operator+=(const RationalInterval& b) {
  lo_ += b.lo_;
  hi_ += b.hi_;
  return *this;
}

RationalInterval& RationalInterval::operator-=(const RationalInterval& b) {
  const Rational lo = lo_ - b.hi_;
  hi_ -= b.lo_;
  lo_ = lo;
  return *this;
}

RationalInterval& RationalInterval::operator*=(const RationalInterval& b) {
  if (is_point() && b.is_point()) {
    lo_ *= b.lo_;
    hi_ = lo_;
    return *this;
  }
  const Rational p1 = lo_ * b.lo_, p2 = lo_ * b.hi_, p3 = hi_ * b.lo_, p4 = hi_ * b.hi_;
  lo_ = min_of(min_of(p1, p2), min_of(p3, p4));
  hi_ = max_of(max_of(p1, p2), max_of(p3, p4));
  return *this;
}

RationalInterval& RationalInterval::operator/=(const RationalInterval& b) {
  if (!(Rational(0) < b.lo_) && !(b.hi_ < Rational(0)))
    throw std::domain_error("RationalInterval: division by an interval containing 0");
  const RationalInterval reciprocal(Rational(1) / b.hi_, Rational(1) / b.lo_, unchecked{});
  return *this *= reciprocal;
}

Tri operator<(const RationalInterval& a, const RationalInterval& b) {
  if (a.hi_ < b.lo_) return Tri(true);
  if (!(a.lo_ < b.hi_)) return Tri(false);
  return tri_unknown();
}

Tri operator<=(const RationalInterval& a, const RationalInterval& b) {
  if (!(b.lo_ < a.hi_)) return Tri(true);
  if (b.hi_ < a.lo_) return Tri(false);
  return tri_unknown();
}

Tri operator==(const RationalInterval& a, const RationalInterval& b) {
  if (a.is_point() && b.is_point() && a.lo_ == b.lo_) return Tri(true);
  if (a.hi_ < b.lo_ || b.hi_ < a.lo_) return Tri(false);
  return tri_unknown();
}

namespace {
std::size_t bits_of(const Rational& q) {
  return mpz_sizeinbase(mpq_numref(q.mpq()), 2) + mpz_sizeinbase(mpq_denref(q.mpq()), 2);
}

// floor (up = false) or ceil (up = true) of q at k = keep - log2|q| fractional bits.
Rational round_dyadic(const Rational& q, unsigned keep, bool up) {
  const long magnitude = static_cast<long>(mpz_sizeinbase(mpq_numref(q.mpq()), 2)) -
                         static_cast<long>(mpz_sizeinbase(mpq_denref(q.mpq()), 2));
  long k = static_cast<long>(keep) - magnitude;
  if (k < 0) k = 0;
  mpz_t scaled;
  mpz_init(scaled);
  mpz_mul_2exp(scaled, mpq_numref(q.mpq()), static_cast<mp_bitcnt_t>(k));
  if (up) mpz_cdiv_q(scaled, scaled, mpq_denref(q.mpq()));
  else mpz_fdiv_q(scaled, scaled, mpq_denref(q.mpq()));
  mpq_t out;
  mpq_init(out);
  mpq_set_z(out, scaled);
  mpq_div_2exp(out, out, static_cast<mp_bitcnt_t>(k));
  Rational result(out);
  mpq_clear(out);
  mpz_clear(scaled);
  return result;
}
}  // namespace

std::size_t RationalInterval::bit_size() const { return bits_of(lo_) + bits_of(hi_); }

RationalInterval RationalInterval::bounded(std::size_t max_bits, unsigned keep_bits) const {
  if (bit_size() <= max_bits) return *this;
  return RationalInterval(round_dyadic(lo_, keep_bits, false), round_dyadic(hi_, keep_bits, true), unchecked{});
}

RationalInterval sqrt(const RationalInterval& x) {
  if (x.lo_ < Rational(0))
    throw std::domain_error("RationalInterval: sqrt of an interval with a negative end");
  if (x.is_point()) {
    const Rational lo = sqrt_bound(x.lo_, false);
    // An exact root comes back as lo with lo^2 == x; then the enclosure is a point.
    if (lo * lo == x.lo_) return RationalInterval(lo, lo, RationalInterval::unchecked{});
    return RationalInterval(lo, sqrt_bound(x.lo_, true), RationalInterval::unchecked{});
  }
  return RationalInterval(sqrt_bound(x.lo_, false), sqrt_bound(x.hi_, true),
                          RationalInterval::unchecked{});
}

RationalInterval min(const RationalInterval& a, const RationalInterval& b) {
  return RationalInterval(min_of(a.lo_, b.lo_), min_of(a.hi_, b.hi_), RationalInterval::unchecked{});
}

RationalInterval max(const RationalInterval& a, const RationalInterval& b) {
  return RationalInterval(max_of(a.lo_, b.lo_), max_of(a.hi_, b.hi_), RationalInterval::unchecked{});
}

RationalInterval square(const RationalInterval& x) {
  const Rational a = x.lo_ * x.lo_, b = x.hi_ * x.hi_;
  if (x.lo_ < Rational(0) && Rational(0) < x.hi_)
    return RationalInterval(Rational(0), max_of(a, b), RationalInterval::unchecked{});
  return RationalInterval(min_of(a, b), max_of(a, b), RationalInterval::unchecked{});
}

}  // namespace cfcert
