#include <doctest/doctest.h>

#include <random>

#include <CGAL/Interval_nt.h>

#include "cfcert/number/rational.hpp"

using cfcert::parse_rational;
using cfcert::Rational;

TEST_CASE("decimal text is read as the exact rational written") {
  CHECK(*parse_rational("0.73") == Rational(73, 100));
  CHECK(*parse_rational("1.67") == Rational(167, 100));
  CHECK(*parse_rational("-12") == Rational(-12));
  CHECK(*parse_rational("+3.5") == Rational(7, 2));
  CHECK(*parse_rational(".5") == Rational(1, 2));
  CHECK(*parse_rational("5.") == Rational(5));
  CHECK(*parse_rational("1e-4") == Rational(1, 10000));
  CHECK(*parse_rational("2.5E+3") == Rational(2500));
  CHECK(*parse_rational("0.1") != Rational(0.1));  // not the double nearest 0.1
  CHECK(*parse_rational("100/3") == Rational(100, 3));
  CHECK(*parse_rational("-7/2") == Rational(-7, 2));
  CHECK(*parse_rational("6/4") == Rational(3, 2));
}

TEST_CASE("malformed numbers are rejected") {
  for (const char* bad : {"", " 1", "1 ", "abc", "1.2.3", "nan", "inf", "1e", "e5", "0x10", "--1", "1/0", "1/-2",
                          "1/2/3", ".", "-", "1e99999", "1,5"})
    CHECK_MESSAGE(!parse_rational(bad), bad);
}

TEST_CASE("exact text round-trips") {
  CHECK(cfcert::to_exact_string(Rational(73, 100)) == "0.73");
  CHECK(cfcert::to_exact_string(Rational(100, 3)) == "100/3");
  CHECK(cfcert::to_exact_string(Rational(30)) == "30");
  CHECK(cfcert::to_exact_string(Rational(-1, 8)) == "-0.125");
  CHECK(cfcert::to_exact_string(Rational(1, 10000)) == "0.0001");
  for (const char* text : {"0.73", "100/3", "-0.125", "1.6", "0.0001", "12345.678"})
    CHECK(*parse_rational(cfcert::to_exact_string(*parse_rational(text))) == *parse_rational(text));
}

TEST_CASE("enclosing doubles bracket the rational and the nearest double is one of them") {
  for (const char* text : {"0.73", "1.67", "100/3", "1.6", "-0.1", "7"}) {
    const Rational q = *parse_rational(text);
    const auto [lo, hi] = cfcert::enclosing_doubles(q);
    CHECK(!(q < Rational(lo)));
    CHECK(!(Rational(hi) < q));
    const double nearest = cfcert::to_nearest_double(q);
    CHECK((nearest == lo || nearest == hi));
  }
  CHECK(cfcert::to_nearest_double(Rational(73, 100)) == 0.73);
  CHECK(cfcert::to_nearest_double(Rational(1, 10)) == 0.1);
  const auto [lo, hi] = cfcert::enclosing_doubles(Rational(73, 100));
  CHECK(lo < hi);  // 0.73 is not a double
  CHECK(cfcert::floor_to_long(Rational(-7, 2)) == -4);
  CHECK(cfcert::floor_to_long(Rational(125000)) == 125000);
}

TEST_CASE("enclosing doubles are CGAL's tightest enclosure, on short and long rationals") {
  // The fast path (numerator and denominator exact doubles) against CGAL's
  // own conversion, which goes through MPFR.
  std::mt19937_64 rng(20261224);
  for (int i = 0; i < 20000; ++i) {
    const int bits = 1 + static_cast<int>(rng() % 60);
    const long num = static_cast<long>(rng() >> (64 - bits)) * ((rng() & 1) ? 1 : -1);
    const long den = 1 + static_cast<long>(rng() >> (64 - 1 - static_cast<int>(rng() % 58)));
    const Rational q = Rational(CGAL::Gmpz(num)) / Rational(CGAL::Gmpz(den));
    const auto [lo, hi] = cfcert::enclosing_doubles(q);
    const auto reference = CGAL::to_interval(q);
    INFO(num << "/" << den);
    CHECK(lo == reference.first);
    CHECK(hi == reference.second);
  }
  for (const Rational& q : {Rational(1, 3), Rational(-1, 3), Rational(1, 1 << 30), Rational(0), Rational(-5, 8)}) {
    const auto [lo, hi] = cfcert::enclosing_doubles(q);
    const auto reference = CGAL::to_interval(q);
    CHECK(lo == reference.first);
    CHECK(hi == reference.second);
  }
}
