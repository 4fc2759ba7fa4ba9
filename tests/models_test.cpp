// The same cases on every number type: points are evaluated from exact
// rationals, so each number type must agree with the hand-derived value.
#include <doctest/doctest.h>

#include <limits>
#include <random>

#include "cfcert/model/models.hpp"

using namespace cfcert;

namespace {
template <class N> State<N> state(const char* v, const char* z, const char* vl = "0") {
  return {num::lift<N>(*parse_rational(v)), num::lift<N>(*parse_rational(z)), num::lift<N>(*parse_rational(vl))};
}
template <class N> N value(const char* text) { return num::lift<N>(*parse_rational(text)); }
template <class N> Update<N> eval(ModelId m, const State<N>& s, const char* e = "0.001") {
  return evaluate(m, lift_params<N>(ParameterSet()), s, value<N>(e), N(0));
}
// |x - expected| <= tol for the representative value, and, for
// enclosures, the enclosure holds the exact expected rational.
template <class N> void check_value(const N& x, const Rational& expected, double tol = 1e-12) {
  CHECK(num::approx(x) == doctest::Approx(to_nearest_double(expected)).epsilon(tol));
  if constexpr (std::is_same_v<N, RationalInterval>) {
    CHECK(!(expected < x.lower()));
    CHECK(!(x.upper() < expected));
  } else if constexpr (std::is_same_v<N, Interval>) {
    CHECK(!(expected < Rational(x.inf())));
    CHECK(!(Rational(x.sup()) < expected));
  }
}
}  // namespace

TEST_CASE_TEMPLATE("Newell plans min(mu, (z - zeta)/tau)", N, double, Interval, RationalInterval) {
  // (z - 7) / 1.6 at z = 23: 10 m/s, below mu = 30.
  auto u = eval(ModelId::newell, state<N>("5", "23"));
  CHECK(certainly(u.defined));
  check_value(u.v_next, Rational(10));
  CHECK(u.phases.contains(Phase::equilibrium_acceleration));
  CHECK(u.phases.size() == 1);
  // Beyond the critical spacing zeta + tau mu = 55 m the speed limit binds.
  u = eval(ModelId::newell, state<N>("30", "100"));
  check_value(u.v_next, Rational(30));
  CHECK(u.phases.contains(Phase::equilibrium_cruising));
  // Below zeta it plans a negative speed (the grey region of Figure 3).
  u = eval(ModelId::newell, state<N>("0", "6.2"));
  check_value(u.v_next, Rational(-1, 2));
  CHECK(u.phases.contains(Phase::equilibrium_deceleration));
}

TEST_CASE_TEMPLATE("BA-Newell bounds the acceleration by TWOPAS", N, double, Interval, RationalInterval) {
  // v = 10, e = 0.5: v + e alpha (1 - v/mu) = 10 + 0.5 * 0.73 * (2/3) = 10.24333...
  auto u = eval(ModelId::ba_newell, state<N>("10", "100"), "0.5");
  check_value(u.v_next, Rational(10) + Rational(1, 2) * Rational(73, 100) * Rational(2, 3));
  CHECK(u.phases.contains(Phase::bounded_acceleration));
  CHECK(u.phases.size() == 1);
  // Close behind: the time-gap speed binds, with any deceleration.
  u = eval(ModelId::ba_newell, state<N>("30", "23"), "0.5");
  check_value(u.v_next, Rational(10));
  CHECK(u.phases.contains(Phase::equilibrium_deceleration));
}

TEST_CASE_TEMPLATE("BDA-Newell bounds the deceleration by beta", N, double, Interval, RationalInterval) {
  // v = 30 at z = 23: v* = 10, but at most e beta = 0.5 * 1.67 less than 30.
  auto u = eval(ModelId::bda_newell, state<N>("30", "23"), "0.5");
  check_value(u.v_next, Rational(30) - Rational(1, 2) * Rational(167, 100));
  CHECK(u.phases.contains(Phase::bounded_deceleration));
  CHECK(u.phases.size() == 1);
  // Within e beta of v*: the equilibrium deceleration phase.
  u = eval(ModelId::bda_newell, state<N>("10.5", "23"), "0.5");
  check_value(u.v_next, Rational(10));
  CHECK(u.phases.contains(Phase::equilibrium_deceleration));
  CHECK(u.phases.size() == 1);
}

TEST_CASE_TEMPLATE("IDM at rest between zeta' and zeta plans a negative speed", N, double, Interval, RationalInterval) {
  // v = v_L = 0: a = alpha (1 - ((zeta - zeta')/(z - zeta'))^2); at z = 6: 0.73 (1 - 4) = -2.19.
  const auto u = eval(ModelId::idm, state<N>("0", "6"), "1");
  CHECK(certainly(u.defined));
  check_value(u.v_next, Rational(-219, 100));
  CHECK(u.phases.contains(Phase::decelerating));
}

TEST_CASE_TEMPLATE("IDM is undefined at z <= zeta'", N, double, Interval, RationalInterval) {
  for (const char* z : {"5", "4", "-3"}) {
    const auto u = eval(ModelId::idm, state<N>("1", z));
    CHECK(certainly_not(u.defined));
    CHECK(u.issue == DomainIssue::spacing_not_above_minimum);
  }
  const auto u = eval(ModelId::idm_2013, state<N>("0", "5"));
  CHECK(certainly_not(u.defined));
}

TEST_CASE_TEMPLATE("idm-2013 clamps the dynamic gap at zero", N, double, Interval, RationalInterval) {
  // Approaching a faster leader: v (v - v_L) / (2 sqrt(alpha beta)) very negative.
  const auto old_u = eval(ModelId::idm, state<N>("10", "30", "30"), "1");
  const auto new_u = eval(ModelId::idm_2013, state<N>("10", "30", "30"), "1");
  // 2013: s* = zeta - zeta' = 2 m; a = 0.73 (1 - (1/3)^4 - (2/25)^2).
  check_value(new_u.v_next, Rational(10) + Rational(73, 100) * (Rational(1) - Rational(1, 81) - Rational(4, 625)));
  CHECK(num::approx(old_u.v_next) != doctest::Approx(num::approx(new_u.v_next)));
}

TEST_CASE_TEMPLATE("simplified Gipps is ill-defined between zeta' and zeta behind a slow leader", N, double, Interval,
                   RationalInterval) {
  // beta^2 tau'^2 + 2 beta (z - zeta) + v_L^2 < 0 iff z < zeta - beta tau'^2 / 2 = 6.165 (v_L = 0).
  auto u = eval(ModelId::gipps_simplified, state<N>("0", "6"));
  CHECK(certainly_not(u.defined));
  CHECK(u.issue == DomainIssue::negative_root_argument);
  u = eval(ModelId::gipps_simplified, state<N>("0", "6", "3"));  // a moving leader restores it
  CHECK(certainly(u.defined));
  u = eval(ModelId::gipps_simplified, state<N>("0", "6.5"));
  CHECK(certainly(u.defined));
  CHECK(u.phases.contains(Phase::safe_stopping));
  // At z = zeta + tau' v + v^2/(2 beta) the safe speed is exactly v (a rational square).
  const Rational z = Rational(7) + Rational(10) + Rational(100) / (Rational(2) * Rational(167, 100));
  u = eval(ModelId::gipps_simplified, State<N>{num::lift<N>(Rational(30)), num::lift<N>(z), N(0)}, "1");
  check_value(u.v_next, Rational(10));
  if constexpr (std::is_same_v<N, RationalInterval>) CHECK(u.v_next.is_point());
}

TEST_CASE_TEMPLATE("Gipps 1981 uses 2.5 alpha' sqrt(0.025 + v/mu)", N, double, Interval, RationalInterval) {
  // v = 0 far from the leader: v(t+e) = 2.5 alpha' e sqrt(0.025) = 2.5 * 0.73 * 1 * sqrt(1/40).
  const auto u = eval(ModelId::gipps, state<N>("0", "2500"), "1");
  CHECK(certainly(u.defined));
  CHECK(num::approx(u.v_next) == doctest::Approx(2.5 * 0.73 * std::sqrt(0.025)));
  CHECK(u.phases.contains(Phase::bounded_acceleration));
  // Backwards faster than 0.025 mu: the acceleration's root is undefined.
  CHECK(certainly_not(eval(ModelId::gipps, state<N>("-1", "2500")).defined));
}

TEST_CASE_TEMPLATE("Krauss takes the least of acceleration, limit and safe speed, minus dawdling", N, double,
                   Interval, RationalInterval) {
  const Params<N> p = lift_params<N>(ParameterSet());
  // Free road: v + alpha e, minus eta sigma alpha e at eta = 1: 10 + 0.73 - 0.365.
  auto u = evaluate(ModelId::krauss, p, state<N>("10", "2500"), value<N>("1"), N(1));
  check_value(u.v_next, Rational(10) + Rational(73, 100) - Rational(73, 200));
  CHECK(u.phases.contains(Phase::bounded_acceleration));
  // Never negative.
  u = evaluate(ModelId::krauss, p, state<N>("0", "7.1"), value<N>("1"), N(1));
  check_value(u.v_next, Rational(0));
  CHECK(u.phases.contains(Phase::safe_speed));
  CHECK(certainly_not(evaluate(ModelId::krauss, p, state<N>("0", "0"), value<N>("1"), N(0)).defined));
}

TEST_CASE("intervals enclose the double and the exact evaluation at random states") {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> speed(0, 35), spacing(5.5, 400), step(0.0001, 1.6);
  const ParameterSet set;
  const auto pd = lift_params<double>(set);
  const auto pi = lift_params<Interval>(set);
  const auto pr = lift_params<RationalInterval>(set);
  for (const auto& m : model_table()) {
    int checked = 0;
    for (int k = 0; k < 300; ++k) {
      const double v = speed(rng), z = spacing(rng), vl = speed(rng), e = step(rng), eta = k % 2 ? 1.0 : 0.0;
      const auto ud = evaluate(m.id, pd, State<double>{v, z, vl}, e, eta);
      const auto ui = evaluate(m.id, pi, State<Interval>{v, z, vl}, Interval(e), Interval(eta));
      const auto ur = evaluate(m.id, pr,
                               State<RationalInterval>{rational_from_double(v), rational_from_double(z),
                                                       rational_from_double(vl)},
                               RationalInterval(rational_from_double(e)), RationalInterval(rational_from_double(eta)));
      REQUIRE(ud.defined.is_certain());
      CHECK(ud.defined.inf() == ur.defined.inf());
      if (certainly_not(ud.defined)) continue;
      REQUIRE(certainly(ui.defined));
      CHECK_MESSAGE(num::contains(ui.v_next, ud.v_next), m.name);
      CHECK(!(ur.v_next.lower() < Rational(ui.v_next.inf())));
      CHECK(!(Rational(ui.v_next.sup()) < ur.v_next.upper()));
      CHECK(ud.phases.size() == 1);
      CHECK(ur.phases.size() == 1);
      CHECK((ui.phases.bits() & ud.phases.bits()) == ud.phases.bits());
      ++checked;
    }
    CHECK_MESSAGE(checked > 100, m.name);
  }
}

TEST_CASE("an interval box yields every phase its points can take") {
  const auto p = lift_params<Interval>(ParameterSet());
  // v in [9, 11] at z = 23 (v* = 10): accelerating and decelerating points.
  const auto u = evaluate(ModelId::newell, p, State<Interval>{Interval(9, 11), Interval(23), Interval(0)},
                          Interval(0.001), Interval(0));
  CHECK(u.phases.contains(Phase::equilibrium_acceleration));
  CHECK(u.phases.contains(Phase::equilibrium_deceleration));
  // IDM over a box touching zeta' is possibly undefined, with an unbounded value.
  const auto idm = evaluate(ModelId::idm, p, State<Interval>{Interval(0), Interval(4, 6), Interval(0)},
                            Interval(0.001), Interval(0));
  CHECK(!idm.defined.is_certain());
  CHECK(idm.v_next.inf() == -std::numeric_limits<double>::infinity());
}
