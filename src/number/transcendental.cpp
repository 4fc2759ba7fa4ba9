#include "cfcert/number/transcendental.hpp"

#include <mpfr.h>

namespace cfcert::num {

namespace {

// One MPFR number for the length of a call.
class Mpfr {
 public:
  explicit Mpfr(mpfr_prec_t bits) { mpfr_init2(x_, bits); }
  ~Mpfr() { mpfr_clear(x_); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
  mpfr_ptr get() { return x_; }

 private:
  mpfr_t x_;
};

void apply(Increasing f, mpfr_ptr out, mpfr_srcptr in, mpfr_rnd_t rounding) {
  switch (f) {
    case Increasing::exp: mpfr_exp(out, in, rounding); break;
    case Increasing::log: mpfr_log(out, in, rounding); break;
    case Increasing::tanh: mpfr_tanh(out, in, rounding); break;
  }
}

// f(x) rounded in one direction; x a double, so it is exact at 53 bits.
double one_end(Increasing f, double x, mpfr_rnd_t rounding) {
  Mpfr in(53), out(53);
  mpfr_set_d(in.get(), x, MPFR_RNDN);
  apply(f, out.get(), in.get(), rounding);
  return mpfr_get_d(out.get(), rounding);
}

// f(q) rounded in one direction: q rounded the same way first (f is
// increasing), at 128 bits, then read back exactly as a rational.
Rational one_end(Increasing f, const Rational& q, mpfr_rnd_t rounding) {
  constexpr mpfr_prec_t bits = 128;
  Mpfr in(bits), out(bits);
  mpfr_set_q(in.get(), q.mpq(), rounding);
  apply(f, out.get(), in.get(), rounding);
  if (!mpfr_number_p(out.get())) throw std::domain_error("exp, log or tanh outside the range of exact enclosures");
  // Exact rationals of huge or tiny magnitude cost time and memory without
  // end (exp(-1e60) is 2^-(about 1e60)): past 2^max_exponent the value is
  // refused, below 2^-max_exponent it is widened to 0 or to +-2^-max_exponent,
  // whichever bounds it in the rounding direction.
  constexpr long max_exponent = 4096;
  if (!mpfr_zero_p(out.get())) {
    const long exponent = mpfr_get_exp(out.get());
    if (exponent > max_exponent) throw std::domain_error("exp, log or tanh beyond 2^4096 in exact arithmetic");
    if (exponent < -max_exponent) {
      const bool positive = mpfr_sgn(out.get()) > 0;
      const bool up = rounding == MPFR_RNDU;
      if (positive != up) return Rational(0);  // a lower bound of a tiny positive, an upper of a tiny negative
      Rational r;
      mpq_set_ui(r.mpq(), 1, 1);
      mpq_div_2exp(r.mpq(), r.mpq(), static_cast<mp_bitcnt_t>(max_exponent));
      return positive ? r : Rational(0) - r;
    }
  }
  Rational r;
  mpfr_get_q(r.mpq(), out.get());
  return r;
}

}  // namespace

std::pair<double, double> enclose_increasing(Increasing f, double lo, double hi) {
  return {one_end(f, lo, MPFR_RNDD), one_end(f, hi, MPFR_RNDU)};
}

std::pair<Rational, Rational> enclose_increasing(Increasing f, const Rational& lo, const Rational& hi) {
  return {one_end(f, lo, MPFR_RNDD), one_end(f, hi, MPFR_RNDU)};
}

}  // namespace cfcert::num
