// SUMO interop: sumo-idm's step against SUMO 1.15's recorded first steps and
// a hand-run of MSCFModel_IDM::_v; the audit's margins against hand-derived
// exact values, its exact path where doubles cannot tell, its pairing by
// lane and position.
#include <doctest/doctest.h>

#include <cmath>

#include "cfcert/engine/audit.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/model/models.hpp"
#include "cfcert/model/sumo_models.hpp"

using namespace cfcert;

namespace {

// MSCFModel_IDM::_v, written out as SUMO's C++ is, for one follow step
// (respectMinGap), with finalizeSpeed's bounds: the reference the formula
// must reproduce.
double sumo_idm_step(double v, double spacing, double v_leader, double e) {
  const double accel = 2.6, decel = 4.5, emergency = 9, tau = 1, min_gap = 2.5, length = 5, mu = 30, max_speed = 55.55;
  const int n = std::max(1, int(e / 0.25 + 0.5));
  const double two_sqrt = 2 * std::sqrt(accel * decel);
  const auto run = [&](double gap, double lead, double extra) {
    double speed = v;
    for (int i = 0; i < n; ++i) {
      const double s = std::max(0., speed * tau + speed * (speed - lead) / two_sqrt) + extra;
      gap = std::max(0.001, gap);
      const double a = accel * (1. - std::pow(speed / std::max(0.001, mu), 4) - (s * s) / (gap * gap));
      speed = std::max(0.0, speed + a * e / n);
      gap -= std::max(0., (speed - lead) * e / n);
    }
    return std::max(0., speed);
  };
  const double follow = run(spacing - length, v_leader, min_gap);
  const double free = run(1e6, mu, 0);
  // planMoveInternal: the free speed at least NUMERICAL_EPS, the plan at most the lane's speed.
  const double v_pos = std::min({follow, std::max(0.001, free), mu});
  const double v_min = std::min(std::max(v - e * std::max(decel, std::min(emergency, 1.5)), 0.),
                                std::max(v_pos, std::max(v - e * emergency, 0.)));
  const double v_max = std::min({v_pos, v + e * accel, max_speed});
  const double next = std::max(v_min, v_max);
  return std::fabs(next) < 0.1 * 0.001 * e ? 0. : next;
}

double planned(const Spec& spec, double v, double z, double v_leader, double e) {
  const Params<double> p = lift_params<double>(spec.parameters);
  return evaluate(spec.model, p, State<double>{v, z, v_leader}, e, 0.0).v_next;
}

Spec sumo_idm() {
  Spec spec = default_spec("sumo-idm");
  apply_assignment(spec, "mu=30");
  return spec;
}

}  // namespace

TEST_CASE("sumo-idm: SUMO's defaults, and its first step from rest as SUMO 1.15 printed it") {
  const Spec spec = sumo_idm();
  CHECK(spec.parameters[ParameterId::zeta] == Rational(15, 2));
  CHECK(spec.parameters[ParameterId::alpha] == Rational(13, 5));
  CHECK(spec.parameters[ParameterId::beta] == Rational(9, 2));
  CHECK(spec.parameters[ParameterId::tau] == Rational(1));
  // SUMO 1.15, step 1 s, from rest 2495 m behind a stopped car: 2.599980
  // after the first step, 5.199296 after the second (its --precision 6 FCD).
  Spec at_one = spec;
  apply_assignment(at_one, "dt=1");
  const double v1 = planned(at_one, 0, 2500, 0, 1);
  CHECK(std::fabs(v1 - 2.599980) < 5e-7);
  CHECK(std::fabs(planned(at_one, v1, 2500 - v1, 0, 1) - 5.199296) < 1e-6);
}

TEST_CASE("sumo-idm: the formula is MSCFModel_IDM::_v with finalizeSpeed's bounds, at 1, 2 and 4 sub-steps") {
  int checked = 0;
  for (double e : {0.1, 0.5, 1.0})
    for (double v : {0.0, 0.00005, 3.0, 14.0, 29.5})
      for (double z : {5.5, 7.5, 9.0, 13.0, 40.0, 400.0})
        for (double vl : {0.0, 10.0}) {
          Spec spec = sumo_idm();
          apply_assignment(spec, e == 0.1 ? "dt=0.1" : e == 0.5 ? "dt=0.5" : "dt=1");
          const double want = sumo_idm_step(v, z, vl, e), got = planned(spec, v, z, vl, e);
          INFO("e = " << e << ", v = " << v << ", z = " << z << ", v_L = " << vl);
          CHECK(std::fabs(got - want) <= 1e-12 * std::max(1.0, std::fabs(want)));
          ++checked;
        }
  CHECK(checked == 180);

}

TEST_CASE("sumo-idm: the free speed is at least NUMERICAL_EPS, as planMoveInternal keeps it") {
  // accel 8, decel 2, tau 0.5, minGap 0.1, maxSpeed 2 at step 0.5 s: the
  // first sub-step overshoots mu, the second brakes the free speed to 0;
  // SUMO 1.15 printed 0.001000 after this step (behind a stopped car).
  Spec spec = sumo_idm();
  for (const char* a : {"alpha=8", "beta=2", "tau=0.5", "zeta=5.1", "mu=2", "max_speed=2", "dt=0.5"}) apply_assignment(spec, a);
  CHECK(std::fabs(planned(spec, 1.371932, 5.100355, 0, 0.5) - 0.001) < 1e-12);
}

TEST_CASE("sumo-idm: sub-steps counted in doubles as SUMO does; undefined above the lane's speed and past 4 of them") {
  CHECK(sumo_idm_substeps(Rational(1), Rational(1, 4)) == 4);
  CHECK(sumo_idm_substeps(Rational(1, 10), Rational(1, 4)) == 1);
  // 0.3 / 0.2 + 0.5 is 1.9999999999999998 in doubles: one sub-step, where
  // exact arithmetic would give two.
  CHECK(sumo_idm_substeps(Rational(3, 10), Rational(1, 5)) == 1);
  CHECK(sumo_idm_substeps(Rational(7, 10), Rational(1, 5)) == 3);
  CHECK(sumo_idm_substeps(Rational(9, 8), Rational(1, 4)) == 5);
  Spec spec = sumo_idm();
  const Params<double> p = lift_params<double>(spec.parameters);
  CHECK(certainly(evaluate(spec.model, p, State<double>{30, 100, 0}, 1.0, 0.0).defined));
  CHECK(certainly_not(evaluate(spec.model, p, State<double>{30.5, 100, 0}, 1.0, 0.0).defined));
  apply_assignment(spec, "dt=1.12");
  CHECK(certainly(evaluate(spec.model, lift_params<double>(spec.parameters), State<double>{10, 100, 0}, 1.12, 0.0).defined));
  apply_assignment(spec, "dt=1.125");
  CHECK(certainly_not(evaluate(spec.model, lift_params<double>(spec.parameters), State<double>{10, 100, 0}, 1.125, 0.0).defined));
  CHECK_THROWS_AS(apply_assignment(spec, "substeps=2"), InputError);
}

namespace {

// SUMO 1.15's Krauss step as its C++ reads (MSCFModel::maximumSafeFollowSpeed,
// calculateEmergencyDeceleration returning emergencyDecel at a gap <= 0,
// brakeGap, maximumSafeStopSpeedEuler, calculateEmergencyDeceleration,
// finalizeSpeed, MSCFModel_Krauss::dawdle2), behind a leader of the same
// decel, random draw r: the reference the formula must reproduce.
double sumo_krauss_step(double v, double spacing, double v_leader, double e, double r) {
  const double accel = 2.6, decel = 4.5, emergency = 9, tau = 1, min_gap = 2.5, length = 5, mu = 30, max_speed = 55.55;
  const double sigma = 0.5;
  const double gap = spacing - length - min_gap;
  const auto brake_gap = [&](double speed) {
    const double reduction = e * decel;
    const int steps = int(speed / reduction);
    return e * (steps * speed - reduction * steps * (steps + 1) / 2);
  };
  const auto stop_speed = [&](double g) {
    g -= 0.001;
    if (g <= 0) return 0.0;
    const double b = e * decel, t = tau, s = e;
    const double n = std::floor(.5 - ((t + (std::sqrt(((s * s) + (4.0 * ((s * (2.0 * g / b - t)) + (t * t))))) * -0.5)) / s));
    const double h = 0.5 * n * (n - 1) * b * s + n * b * t;
    return n * b + (g - h) / (n * s + t);
  };
  double x = gap >= 0 ? stop_speed(gap + brake_gap(v_leader)) : std::max(v - e * emergency, 0.);
  const double orig = (v - x) / e;
  if (orig > decel + 0.001) {
    double safe = emergency;
    if (gap > 0) {
      const double b1 = 0.5 * v * v / (gap + 0.5 * v_leader * v_leader / decel);
      safe = b1 <= decel ? b1 : 0.5 * (v * v - v_leader * v_leader) / gap;
    }
    safe = std::min(std::max(1.2 * safe, decel), orig);
    x = std::max(v - e * safe, 0.);
  }
  const double v_pos = std::min({x, v + e * accel, max_speed, mu});
  const double v_min = std::min(std::max(v - e * decel, 0.), std::max(v_pos, std::max(v - e * emergency, 0.)));
  const double v_max = std::max(v_min, std::min({v_pos, v + e * accel, max_speed}));
  const double dawdled = std::max(0., v_max < accel ? v_max - e * sigma * v_max * r : v_max - e * sigma * accel * r);
  const double next = std::max(v_min, dawdled);
  return std::fabs(next) < 0.1 * 0.001 * e ? 0. : next;
}

double planned_with(const Spec& spec, double v, double z, double v_leader, double e, double dawdle) {
  const Params<double> p = lift_params<double>(spec.parameters);
  return evaluate(spec.model, p, State<double>{v, z, v_leader}, e, dawdle).v_next;
}

}  // namespace

TEST_CASE("sumo-krauss: the formula is SUMO's Krauss step, emergency braking and dawdling included") {
  int checked = 0, emergencies = 0;
  for (double e : {0.01, 0.1, 1.0})
    for (double v : {0.0, 0.02, 2.0, 14.0, 29.5})
      for (double z : {3.0, 7.5, 7.6, 9.0, 13.0, 40.0, 400.0})
        for (double vl : {0.0, 10.0, 14.0})
          for (double r : {0.0, 0.37, 1.0}) {
            Spec spec = default_spec("sumo-krauss");
            apply_assignment(spec, "mu=30");
            apply_assignment(spec, e == 0.01 ? "dt=0.01" : e == 0.1 ? "dt=0.1" : "dt=1");
            const double want = sumo_krauss_step(v, z, vl, e, r), got = planned_with(spec, v, z, vl, e, r);
            INFO("e = " << e << ", v = " << v << ", z = " << z << ", v_L = " << vl << ", r = " << r);
            CHECK(std::fabs(got - want) <= 1e-9 * std::max(1.0, std::fabs(want)));
            emergencies += want < v - e * 4.5 - 1e-9;
            ++checked;
          }
  CHECK(checked == 945);
  CHECK(emergencies > 20);  // the emergency branch is exercised
}

TEST_CASE("sumo-krauss: hand-derived steps, exact") {
  Spec spec = default_spec("sumo-krauss");
  apply_assignment(spec, "mu=30");
  apply_assignment(spec, "dt=1");
  const Params<RationalInterval> p = lift_params<RationalInterval>(spec.parameters);
  const auto step = [&](int v, const char* z, int dawdle) {
    return evaluate(spec.model, p, State<RationalInterval>{RationalInterval(v), RationalInterval(*parse_rational(z)), RationalInterval(0)},
                    RationalInterval(1), RationalInterval(dawdle)).v_next;
  };
  // 10 m/s, 20 m of gap to a stopped car: n = 2 whole braking steps (h =
  // 13.5 m), the rest 6.499 m spread over n + tau = 3 s: 9 + 6.499 / 3.
  CHECK(step(10, "27.5", 0).lower() == Rational(33499, 3000));
  CHECK(step(10, "27.5", 0).upper() == Rational(33499, 3000));
  // Free road: 10 + 2.6, then dawdling takes e sigma accel = 1.3 at eta = 1.
  CHECK(step(10, "1000", 1).lower() == Rational(113, 10));
  // 15 m/s, 5.5 m from the stopped car: the safe speed asks for 10 m/s^2,
  // emergencyDecel 9 allows 9: 6 m/s, and 7 m of spacing after the step.
  CHECK(step(15, "13", 0).lower() == Rational(6));
  CHECK(step(15, "13", 1).lower() == Rational(6));
}

namespace {
ObservedVehicle at(const char* id, const char* x, const char* v, const char* leader = "") {
  return ObservedVehicle{id, "l0", x, v, leader};
}
}  // namespace

TEST_CASE("audit: hand-derived margins, exact") {
  ParameterSet ps;  // the paper's defaults: zeta 7, zeta' 5, tau 1.6, beta 1.67
  Auditor a(ps, {PrincipleId::comfort_jam_spacing, PrincipleId::minimum_time_gap, PrincipleId::forward_travel});
  // b 15 m behind a stationary a at 10 m/s, then 6.9 m behind it.
  a.step("0", {at("a", "100", "0"), at("b", "85", "10", "a")});
  a.step("0.5", {at("a", "100", "0"), at("b", "93.1", "10", "a")});
  const AuditResult r = a.finish();
  CHECK(r.steps == 2);
  CHECK(r.vehicle_steps == 4);
  const PairAudit& gap = r.pairs.at(PrincipleId::minimum_time_gap).at({"b", "a"});
  // (15 - 7) / 1.6 - 10 = -5.
  REQUIRE(gap.violations == 1);
  CHECK(gap.first->margin == Rational(-5));
  CHECK(gap.first->time == "0");
  const PairAudit& jam = r.pairs.at(PrincipleId::comfort_jam_spacing).at({"b", "a"});
  CHECK(jam.checked == 2);
  REQUIRE(jam.violations == 1);
  CHECK(jam.worst->margin == Rational(-1, 10));  // 6.9 - 7
  CHECK(jam.worst->time == "0.5");
  CHECK(r.pairs.at(PrincipleId::forward_travel).at({"b", "a"}).violations == 0);
}

TEST_CASE("audit: where doubles cannot tell, the decimals decide") {
  ParameterSet ps;
  ps.set(ParameterId::zeta, Rational(1, 5));
  ps.set(ParameterId::zeta_min, Rational(1, 10));
  // 0.3 - 0.1 is 0.19999999999999998 in doubles, 0.2 exactly: the spacing
  // is exactly zeta, which keeps comfort jam spacing.
  Auditor a(ps, {PrincipleId::comfort_jam_spacing});
  a.step("0", {at("a", "0.3", "0"), at("b", "0.1", "0", "a")});
  a.step("1", {at("a", "0.3", "0"), at("b", "0.1000001", "0", "a")});
  const AuditResult r = a.finish();
  CHECK(0.3 - 0.1 < 0.2);
  const PairAudit& jam = r.pairs.at(PrincipleId::comfort_jam_spacing).at({"b", "a"});
  CHECK(jam.checked == 2);
  REQUIRE(jam.violations == 1);
  CHECK(jam.first->time == "1");
  CHECK(jam.first->margin == Rational(-1, 10000000));
  CHECK(r.exact_evaluations >= 1);
}

TEST_CASE("audit: leaders by lane and position; a new leader starts a new pair") {
  std::vector<ObservedVehicle> v = {
      {"c", "l1", "50", "1", ""}, {"a", "l0", "10", "1", ""}, {"b", "l0", "30", "1", ""}, {"d", "l0", "20", "1", ""}};
  assign_leaders(v);
  CHECK(v[0].leader.empty());  // alone on l1
  CHECK(v[1].leader == "d");   // a at 10 behind d at 20
  CHECK(v[3].leader == "b");
  CHECK(v[2].leader.empty());
  ParameterSet ps;
  Auditor a(ps, {PrincipleId::minimum_time_gap});
  a.step("0", {at("a", "100", "0"), at("b", "50", "1", "a")});
  a.step("1", {at("a", "100", "0"), at("c", "60", "0"), at("b", "51", "1", "c")});
  a.step("2", {at("a", "100", "0"), at("c", "60", "0"), at("b", "52", "1", "c")});
  const AuditResult r = a.finish();
  // b -> a over 0..1 is no window (the leader changed); b -> c over 1..2 is.
  CHECK(r.pairs.at(PrincipleId::minimum_time_gap).count({"b", "a"}) == 0);
  CHECK(r.pairs.at(PrincipleId::minimum_time_gap).at({"b", "c"}).checked == 1);
  Auditor bad(ps, {});
  bad.step("1", {});
  CHECK_THROWS_AS(bad.step("1", {}), std::invalid_argument);
  CHECK_THROWS_AS(bad.step("2", {at("a", "x", "0")}), std::invalid_argument);
}
