#include <doctest/doctest.h>

#include "cfcert/number/ops.hpp"

using namespace cfcert;

TEST_CASE("lifting a decimal encloses it in every number type") {
  const Rational q(73, 100);
  const Interval i = num::lift<Interval>(q);
  CHECK(!(q < Rational(i.inf())));
  CHECK(!(Rational(i.sup()) < q));
  CHECK(num::contains(i, num::lift<double>(q)));
  CHECK(num::lift<RationalInterval>(q).lower() == q);
}

TEST_CASE_TEMPLATE("sqrt_checked reports its domain", N, double, Interval, RationalInterval) {
  CHECK(certainly(num::sqrt_checked(N(4)).defined));
  CHECK(num::approx(num::sqrt_checked(N(4)).root) == 2.0);
  CHECK(certainly_not(num::sqrt_checked(N(-1)).defined));
}

TEST_CASE("sqrt_checked of a straddling enclosure is possibly defined") {
  const auto i = num::sqrt_checked(Interval(-1, 4));
  CHECK(!i.defined.is_certain());
  CHECK(i.root.inf() == 0);
  CHECK(i.root.sup() == 2);
  const auto r = num::sqrt_checked(RationalInterval(Rational(-1), Rational(4)));
  CHECK(!r.defined.is_certain());
  CHECK(r.root.upper() == 2);
}

TEST_CASE("even powers of an enclosure containing zero are non-negative") {
  const Interval x(-2, 1);
  const Interval p = num::pow_int(x, 4);
  CHECK(p.inf() == 0);
  CHECK(p.sup() == 16);
  const Interval odd = num::pow_int(x, 3);
  CHECK(odd.inf() <= -8);  // encloses [-8, 1]
  CHECK(odd.sup() >= 1);
  CHECK(num::pow_int(3.0, 4) == 81.0);
  CHECK(num::pow_int(RationalInterval(Rational(1, 2)), 5).lower() == Rational(1, 32));
}
