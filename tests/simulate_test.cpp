#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "cfcert/engine/simulate.hpp"

using namespace cfcert;

namespace {
std::vector<TraceRow> trace(const SimulationSetup& s, Arithmetic a, SimulationSummary* out = nullptr) {
  std::vector<TraceRow> rows;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& r) { rows.push_back(r); };
  const SimulationSummary summary = simulate(s, a, cb);
  if (out) *out = summary;
  return rows;
}
// A stationary-leader setup from (v0, z0), step dt and duration T (exact text).
SimulationSetup scenario(ModelId model, const char* v0, const char* z0, const char* dt, const char* T) {
  SimulationSetup s;
  s.model = model;
  s.v0 = *parse_rational(v0);
  s.z0 = *parse_rational(z0);
  s.dt = *parse_rational(dt);
  s.duration = *parse_rational(T);
  return s;
}
}  // namespace

TEST_CASE("a hand-written BDA-Newell loop and simulate agree step by step") {
  SimulationSetup s = scenario(ModelId::bda_newell, "25", "120", "1/100", "40");
  const auto rows = trace(s, Arithmetic::double_precision);
  REQUIRE(rows.size() == 4001);
  // Independent re-computation of Eq. (BDA-Newell-v) with the symplectic scheme.
  double v = 25, z = 120;
  const double e = 0.01, alpha = 0.73, beta = 1.67, mu = 30, tau = 1.6, zeta = 7;
  for (const auto& r : rows) {
    CHECK(r.v.lo == doctest::Approx(v).epsilon(1e-12));
    CHECK(r.z.lo == doctest::Approx(z).epsilon(1e-12));
    const double next = std::max(v - e * beta, std::min({v + e * alpha * (1 - v / mu), mu, (z - zeta) / tau}));
    if (!r.final_row) CHECK(r.a.lo == doctest::Approx((next - v) / e).epsilon(1e-9));
    z -= e * next;
    v = next;
  }
}

TEST_CASE("interval and exact runs enclose the double run") {
  SimulationSetup s = scenario(ModelId::gipps_simplified, "20", "150", "1/10", "20");
  const auto d = trace(s, Arithmetic::double_precision);
  const auto i = trace(s, Arithmetic::interval);
  const auto x = trace(s, Arithmetic::exact);
  REQUIRE(d.size() == i.size());
  REQUIRE(d.size() == x.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    CHECK(i[k].v.lo <= d[k].v.lo);
    CHECK(d[k].v.lo <= i[k].v.hi);
    CHECK(i[k].z.lo <= d[k].z.lo);
    CHECK(d[k].z.lo <= i[k].z.hi);
    // The exact enclosure lies inside the interval one and is far tighter.
    CHECK(i[k].v.lo <= x[k].v.lo);
    CHECK(x[k].v.hi <= i[k].v.hi);
    CHECK(x[k].v.hi - x[k].v.lo <= 1e-12);
  }
  CHECK(i.back().v.hi - i.back().v.lo > 0);
}

TEST_CASE("exact stepping of Newell is exact rational arithmetic") {
  SimulationSetup s = scenario(ModelId::newell, "0", "23", "1/2", "2");
  SimulationSummary summary;
  const auto rows = trace(s, Arithmetic::exact, &summary);
  // v1 = (23 - 7)/1.6 = 10, z1 = 23 - 5 = 18; v2 = 11/1.6 = 6.875, z2 = 18 - 3.4375 = 14.5625; ...
  REQUIRE(rows.size() == 5);
  CHECK(rows[1].v.lo == 10);
  CHECK(rows[1].v.hi == 10);
  CHECK(rows[1].z.lo == 18);
  CHECK(rows[2].v.lo == 6.875);
  CHECK(rows[2].z.lo == 14.5625);
  CHECK(summary.max_width_speed == 0);
}

TEST_CASE("a constant-speed leader: BA-Newell settles at its speed and the time gap tau") {
  SimulationSetup s = scenario(ModelId::ba_newell, "0", "30", "1/100", "600");
  s.leader.kind = LeaderKind::constant;
  s.leader.speed = Rational(20);
  SimulationSummary summary;
  const auto rows = trace(s, Arithmetic::double_precision, &summary);
  CHECK(rows.back().v.lo == doctest::Approx(20).epsilon(1e-6));
  CHECK(rows.back().z.lo == doctest::Approx(7 + 1.6 * 20).epsilon(1e-3));
  CHECK(rows.back().v_leader.lo == 20);
  CHECK(summary.min_spacing >= 7);
}

TEST_CASE("a braking leader slows at its rate and stops") {
  SimulationSetup s = scenario(ModelId::bda_newell, "20", "39", "1/100", "30");
  s.leader.kind = LeaderKind::braking;
  s.leader.speed = Rational(20);
  s.leader.decel = Rational(4);
  const auto rows = trace(s, Arithmetic::double_precision);
  CHECK(rows[100].v_leader.lo == doctest::Approx(16));
  CHECK(rows[500].v_leader.lo == 0);
  CHECK(rows.back().v_leader.lo == 0);
}

TEST_CASE("a run stops where the model becomes undefined") {
  SimulationSetup s;
  s.model = ModelId::idm;
  s.z0 = Rational(5);
  SimulationSummary summary;
  auto rows = trace(s, Arithmetic::double_precision, &summary);
  CHECK(!summary.completed);
  CHECK(*summary.undefined_step == 0);
  CHECK(summary.undefined_certain);
  CHECK(summary.undefined_issue == DomainIssue::spacing_not_above_minimum);
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].undefined);

  s.model = ModelId::gipps_simplified;
  s.z0 = Rational(6);
  rows = trace(s, Arithmetic::exact, &summary);
  CHECK(!summary.completed);
  CHECK(summary.undefined_issue == DomainIssue::negative_root_argument);
}

TEST_CASE("summary figures: braking onset, stop, stopping distance") {
  SimulationSetup s = scenario(ModelId::bda_newell, "10", "100", "1/1000", "200");
  s.parameters.set(ParameterId::beta, Rational(5));
  const SimulationSummary sum = simulate(s, Arithmetic::double_precision);
  REQUIRE(sum.braking_onset_spacing);
  // It accelerates towards mu, then brakes and creeps to a stop (v <= 0.01 m/s).
  CHECK(*sum.braking_onset_spacing > 7);
  CHECK(sum.peak_speed > 10);
  REQUIRE(sum.stop_time);
  CHECK(*sum.stopping_distance == doctest::Approx(*sum.braking_onset_spacing - *sum.stop_spacing));
  CHECK(*sum.time_to_stop == doctest::Approx(*sum.stop_time - *sum.braking_onset_time));
  CHECK(sum.max_decel <= 5 + 1e-9);
  CHECK_THROWS_AS(simulate([&] { auto b = s; b.dt = Rational(0); return b; }(), Arithmetic::double_precision),
                  std::invalid_argument);
}

TEST_CASE("max_jerk is the largest |a(t) - a(t-e)| / e of the trace's rows") {
  for (ModelId m : {ModelId::ba_newell, ModelId::idm, ModelId::gipps}) {
    SimulationSetup s = scenario(m, "20", "80", "1/100", "30");
    SimulationSummary sum;
    const auto rows = trace(s, Arithmetic::double_precision, &sum);
    double worst = 0, when = 0;
    for (std::size_t k = 1; k + 1 < rows.size(); ++k) {
      const double j = std::abs(rows[k].a.lo - rows[k - 1].a.lo) / 0.01;
      if (j > worst) worst = j, when = rows[k].t;
    }
    INFO(model_info(m).name);
    CHECK(worst > 0);
    CHECK(sum.max_jerk == doctest::Approx(worst).epsilon(1e-9));
    CHECK(sum.max_jerk_time == doctest::Approx(when));
  }
  // BA-Newell behind a stopped car brakes at once without bound: from
  // a = 0 to the jump of its first braking step, in one step.
  SimulationSetup s = scenario(ModelId::ba_newell, "30", "55", "1/1000", "5");
  SimulationSummary sum;
  trace(s, Arithmetic::double_precision, &sum);
  CHECK(sum.max_jerk == doctest::Approx(sum.max_decel / 0.001).epsilon(1e-6));
}
