#include <doctest/doctest.h>

#include "cfcert/number/rational_interval.hpp"

using cfcert::certainly;
using cfcert::certainly_not;
using cfcert::Rational;
using cfcert::RationalInterval;

TEST_CASE("points stay exact through rational arithmetic") {
  const RationalInterval a(Rational(73, 100)), b(Rational(167, 100));
  const RationalInterval c = (a * b - a) / b + RationalInterval(1);
  CHECK(c.is_point());
  CHECK(c.lower() == (Rational(73, 100) * Rational(167, 100) - Rational(73, 100)) / Rational(167, 100) + 1);
}

TEST_CASE("sqrt is exact on rational squares and a tight enclosure otherwise") {
  const RationalInterval r = cfcert::sqrt(RationalInterval(Rational(4, 9)));
  CHECK(r.is_point());
  CHECK(r.lower() == Rational(2, 3));

  const RationalInterval two = cfcert::sqrt(RationalInterval(Rational(2)));
  CHECK(!two.is_point());
  CHECK(!(Rational(2) < two.lower() * two.lower()));
  CHECK(!(two.upper() * two.upper() < Rational(2)));
  CHECK(two.width() < *cfcert::parse_rational("1e-18"));

  Rational wide_width;
  {
    cfcert::ScopedSqrtBits precise(200);
    const RationalInterval tight = cfcert::sqrt(RationalInterval(Rational(2)));
    CHECK(!(Rational(2) < tight.lower() * tight.lower()));
    CHECK(!(tight.upper() * tight.upper() < Rational(2)));
    wide_width = tight.width();
  }
  CHECK(wide_width < two.width());
  CHECK(RationalInterval::sqrt_bits() == 64);

  // Small arguments keep their relative precision.
  const RationalInterval small = cfcert::sqrt(RationalInterval(Rational(1, 1000000000)));
  CHECK(small.width() < small.lower() * *cfcert::parse_rational("1e-12"));
}

TEST_CASE("edge cases: zero divisor, negative root, inverted ends") {
  CHECK_THROWS_AS(RationalInterval(1) / RationalInterval(Rational(-1), Rational(1)), std::domain_error);
  CHECK_THROWS_AS(RationalInterval(1) / RationalInterval(0), std::domain_error);
  CHECK_THROWS_AS(cfcert::sqrt(RationalInterval(Rational(-1), Rational(1))), std::domain_error);
  CHECK_THROWS_AS(RationalInterval(Rational(2), Rational(1)), std::invalid_argument);
  CHECK(cfcert::sqrt(RationalInterval(0)).is_point());
}

TEST_CASE("comparisons are three-valued") {
  const RationalInterval a(Rational(0), Rational(2)), b(Rational(1), Rational(3)), c(Rational(5));
  CHECK(!(a < b).is_certain());
  CHECK(certainly(a < c));
  CHECK(certainly_not(c <= a));
  CHECK(certainly(RationalInterval(3) == RationalInterval(3)));
  CHECK(!(a == b).is_certain());
  CHECK(certainly_not(a == c));
  CHECK_THROWS_AS(static_cast<void>(static_cast<bool>(a < b)), CGAL::Uncertain_conversion_exception);
}

TEST_CASE("square, min and max are tight") {
  const RationalInterval x(Rational(-1), Rational(2));
  const RationalInterval s = cfcert::square(x);
  CHECK(s.lower() == 0);
  CHECK(s.upper() == 4);
  const RationalInterval m = cfcert::min(x, RationalInterval(Rational(0), Rational(1)));
  CHECK(m.lower() == -1);
  CHECK(m.upper() == 1);
  const RationalInterval M = cfcert::max(x, RationalInterval(Rational(0), Rational(1)));
  CHECK(M.lower() == 0);
  CHECK(M.upper() == 2);
}
