// Trace enclosures by Lohner's QR method (engine/enclosure): every box must
// hold the exact trajectory, which exact rational runs pin down to far
// below a box's width; and they must stay narrow where plain boxes grow.
#include <doctest/doctest.h>

#include <chrono>
#include <vector>

#include "cfcert/engine/enclosure.hpp"
#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {
Rational q(const char* s) { return *parse_rational(s); }

// The exact run's states (rational intervals narrower than 1e-30 here).
std::vector<TraceRow> exact_rows(const SimulationSetup& s) {
  std::vector<TraceRow> rows;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& r) { rows.push_back(r); };
  simulate(s, Arithmetic::exact, cb);
  return rows;
}

bool overlap(const Interval& box, const Bounds& b) { return !(b.hi < box.inf()) && !(box.sup() < b.lo); }

// Every QR box meets the exact run's enclosure of the same state, and is
// narrower than `width`.
void check_against_exact(const SimulationSetup& s, double width) {
  const auto steps = static_cast<std::uint64_t>(floor_to_long(s.duration / s.dt));
  const EnclosedTrace t = enclose_trajectory(s.model, s.parameters, s.v0, s.z0, s.leader.speed, s.dt, s.leader, steps,
                                             std::chrono::steady_clock::time_point::max(), s.dawdle);
  const std::vector<TraceRow> exact = exact_rows(s);
  REQUIRE(t.end == EnclosureEnd::horizon);
  REQUIRE(t.states.size() == steps + 1);
  REQUIRE(exact.size() == steps + 1);
  std::size_t misses = 0, wide = 0;
  for (std::size_t k = 0; k <= steps; ++k) {
    const auto& box = t.states[k];
    if (!overlap(box[0], exact[k].v) || !overlap(box[1], exact[k].z) || !overlap(box[2], exact[k].v_leader)) ++misses;
    if (box[0].sup() - box[0].inf() > width || box[1].sup() - box[1].inf() > width) ++wide;
  }
  CHECK(misses == 0);
  CHECK(wide == 0);
}

SimulationSetup setup(ModelId model, const char* v0, const char* z0, const char* T) {
  SimulationSetup s;
  s.model = model;
  s.parameters = default_spec(model_info(model).name).parameters;
  s.v0 = q(v0), s.z0 = q(z0), s.dt = q("0.001"), s.duration = q(T);
  return s;
}
}  // namespace

TEST_CASE("QR boxes hold the exact IDM trajectory braking from 100/3 m/s at equilibrium") {
  SimulationSetup s = setup(ModelId::idm, "100/3", "181/3", "4");
  s.parameters.set(ParameterId::mu, q("100/3"));
  check_against_exact(s, 1e-10);
}

TEST_CASE("QR boxes hold the exact trajectory through square roots, minima and a braking leader") {
  SUBCASE("Gipps (a square root and a min)") {
    SimulationSetup s = setup(ModelId::gipps, "100/3", "181/3", "3");
    s.parameters.set(ParameterId::mu, q("100/3"));
    check_against_exact(s, 1e-10);
  }
  SUBCASE("Krauss with dawdling 1/2") {
    SimulationSetup s = setup(ModelId::krauss, "20", "40", "3");
    s.dawdle = q("1/2");
    check_against_exact(s, 1e-10);
  }
  SUBCASE("BA-Newell behind a leader braking from 20 m/s at 2 m/s^2") {
    SimulationSetup s = setup(ModelId::ba_newell, "25", "60", "3");
    s.leader.kind = LeaderKind::braking;
    s.leader.speed = q("20");
    s.leader.decel = q("2");
    check_against_exact(s, 1e-10);
  }
}

TEST_CASE("Where plain boxes are lost round the IDM's spiral, QR boxes reach the horizon narrow") {
  // The IDM settling behind a stopped car: boxes grow by wrapping until
  // the model is possibly undefined; the QR frame turns with the spiral.
  SimulationSetup s = setup(ModelId::idm, "100/3", "181/3", "60");
  s.parameters.set(ParameterId::mu, q("100/3"));
  const SimulationSummary plain = simulate(s, Arithmetic::interval);
  CHECK_FALSE(plain.completed);
  REQUIRE(plain.undefined_step);
  CHECK(*plain.undefined_step < 30000);
  const EnclosedTrace t =
      enclose_trajectory(s.model, s.parameters, s.v0, s.z0, Rational(0), s.dt, s.leader, 60000);
  REQUIRE(t.end == EnclosureEnd::horizon);
  CHECK(t.steps == 60000);
  double widest = 0;
  for (const auto& box : t.states) widest = std::max({widest, box[0].sup() - box[0].inf(), box[1].sup() - box[1].inf()});
  CHECK(widest < 1e-9);
  // It ends at the stop (0, zeta) = (0, 7 m).
  CHECK(std::abs(t.states.back()[0].inf()) < 1e-6);
  CHECK(std::abs(t.states.back()[1].inf() - 7) < 1e-6);
  // simulate --arithmetic qr gives the same run, completed.
  const SimulationSummary qr = simulate(s, Arithmetic::qr);
  CHECK(qr.completed);
  CHECK(qr.steps == 60000);
  CHECK(qr.min_spacing < 7);
  CHECK(qr.min_spacing > 6.8);
  CHECK(qr.min_speed < 0);  // the spiral's backward travel
}

TEST_CASE("QR enclosure edge cases: undefined at the start, at rest, the deadline") {
  const ParameterSet ps = default_spec("idm").parameters;
  LeaderScript stationary;
  SUBCASE("the IDM at z = zeta' is certainly undefined: no step") {
    const EnclosedTrace t = enclose_trajectory(ModelId::idm, ps, Rational(0), q("5"), Rational(0), q("0.001"), stationary, 100);
    CHECK(t.end == EnclosureEnd::undefined);
    CHECK(t.steps == 0);
    CHECK(t.states.size() == 1);
  }
  SUBCASE("Newell at rest at z = zeta maps its box into itself") {
    const EnclosedTrace t = enclose_trajectory(ModelId::newell, default_spec("newell").parameters, Rational(0), q("7"),
                                               Rational(0), q("0.001"), stationary, 100);
    CHECK(t.end == EnclosureEnd::at_rest);
    CHECK(t.steps == 1);
    REQUIRE(t.states.size() == 2);
    CHECK(t.states[1][0].inf() == 0);
    CHECK(t.states[1][0].sup() == 0);
  }
  SUBCASE("a deadline already past ends the trace as lost") {
    const EnclosedTrace t = enclose_trajectory(ModelId::idm, ps, q("10"), q("50"), Rational(0), q("0.001"), stationary,
                                               100, std::chrono::steady_clock::now() - std::chrono::seconds(1));
    CHECK(t.end == EnclosureEnd::lost);
    CHECK(t.states.size() == 1);
  }
}

TEST_CASE("QrStepper steps a whole box: double runs from it stay in every enclosure, narrower than plain boxes") {
  // The IDM near its stop (e = 0.001 s), from a small box of states,
  // stepped as a grid cell is (docs/grid.md, "Mean-value images"): each
  // step's plain box met with the QR enclosure, the frame restarting from
  // the box where the QR step cannot be taken. Beside it, plain boxes alone.
  Spec spec = default_spec("idm");
  spec.parameters.set(ParameterId::mu, Rational(100, 3));
  const QrStepper stepper(ModelId::idm, spec.parameters, Rational(1, 1000), Rational(0));
  const Params<double> p = lift_params<double>(spec.parameters);
  const double v0 = -0.01, v1 = 0.01, z0 = 6.99, z1 = 7.01;
  std::vector<State<double>> runs;
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) runs.push_back({v0 + (v1 - v0) * i / 4, z0 + (z1 - z0) * j / 4, 0.0});
  // FastInterval arithmetic (its square root too) assumes upward rounding,
  // and leaves it on: everything of it inside the guard.
  const UpwardRounding upward;
  const Params<FastInterval> pi = lift_params<FastInterval>(spec.parameters);
  const FastInterval e = num::lift<FastInterval>(Rational(1, 1000));
  auto plain_step = [&](const QrStepper::Vec& b) {
    const Update<FastInterval> u = evaluate(ModelId::idm, pi, State<FastInterval>{b[0], b[1], FastInterval(0)}, e,
                                            FastInterval(0));
    REQUIRE(certainly(u.defined));
    return QrStepper::Vec{u.v_next, b[1] - e * u.v_next};
  };
  auto width = [](const QrStepper::Vec& b) { return std::max(b[0].sup() - b[0].inf(), b[1].sup() - b[1].inf()); };
  QrStepper::Vec box{FastInterval(v0, v1), FastInterval(z0, z1)}, plain = box;
  QrStepper::Frame frame = QrStepper::frame_of(box[0], box[1]);
  int misses = 0, restarts = 0;
  const int steps = 2000;  // 2 s, a quarter turn of the spiral
  for (int k = 0; k < steps; ++k) {
    QrStepper::Vec next = plain_step(box), enclosure;
    if (stepper.step(frame, FastInterval(0), FastInterval(0), enclosure)) {
      for (int d = 0; d < 2; ++d)
        next[d] = FastInterval(std::max(next[d].inf(), enclosure[d].inf()), std::min(next[d].sup(), enclosure[d].sup()));
    } else {
      ++restarts;
      frame = QrStepper::frame_of(next[0], next[1]);
    }
    box = next;
    plain = plain_step(plain);
    for (State<double>& s : runs) {
      const Update<double> du = evaluate(ModelId::idm, p, s, 0.001, 0.0);
      s = Transition<double>{s, 0.001, du.v_next, 0.0}.next_state();
      const double margin = 1e-9;
      if (s.v < box[0].inf() - margin || box[0].sup() + margin < s.v || s.z < box[1].inf() - margin ||
          box[1].sup() + margin < s.z)
        ++misses;
    }
  }
  CHECK(misses == 0);
  CHECK(restarts == 0);
  // The runs contract; the met box stays about as wide as it started
  // (0.02), where plain boxes wrap to some thirty times that.
  CHECK(width(box) < 0.025);
  CHECK(width(box) * 10 < width(plain));
}

TEST_CASE("QR boxes over a parameter box hold the run of every sampled value of it, and stay narrow to the stop") {
  // The IDM from rest 2500 m behind a stopped car (Treiber's Figure 2) for
  // every alpha in [0.73, 0.7305] and beta in [1.67, 1.6705]: one enclosure
  // whose boxes hold the trajectory of each (alpha, beta) of the box. The
  // parameters' effect is carried as its own columns of the frame, so the
  // boxes stay about as wide as the runs' own spread.
  Spec spec = default_spec("idm");
  spec.parameters.set(ParameterId::mu, Rational(100, 3));
  const Range alpha{q("0.73"), q("0.7305")}, beta{q("1.67"), q("1.6705")};
  LeaderScript stopped;
  stopped.kind = LeaderKind::stationary;
  const std::uint64_t steps = 125000;
  const EnclosedTrace t = enclose_trajectory(ModelId::idm, spec.parameters, q("0"), q("2500"), q("0"), q("0.001"), stopped,
                                             steps, std::chrono::steady_clock::time_point::max(), q("0"),
                                             {{ParameterId::alpha, alpha}, {ParameterId::beta, beta}});
  REQUIRE(t.end == EnclosureEnd::horizon);
  REQUIRE(t.states.size() == steps + 1);
  std::vector<std::vector<State<double>>> runs;
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; j <= 2; ++j) {
      ParameterSet ps = spec.parameters;
      ps.set(ParameterId::alpha, alpha.lo + (alpha.hi - alpha.lo) * Rational(i, 2));
      ps.set(ParameterId::beta, beta.lo + (beta.hi - beta.lo) * Rational(j, 2));
      const Params<double> p = lift_params<double>(ps);
      std::vector<State<double>> run{{0.0, 2500.0, 0.0}};
      for (std::uint64_t k = 0; k < steps; ++k) {
        const Update<double> u = evaluate(ModelId::idm, p, run.back(), 0.001, 0.0);
        run.push_back(Transition<double>{run.back(), 0.001, u.v_next, 0.0}.next_state());
      }
      runs.push_back(std::move(run));
    }
  std::size_t misses = 0;
  double widest_box = 0, widest_spread = 0;
  for (std::uint64_t k = 0; k <= steps; k += 50) {
    const auto& box = t.states[k];
    double lo_z = 1e300, hi_z = -1e300;
    for (const auto& run : runs) {
      const State<double>& s = run[k];
      const double margin = 1e-6 * (1 + std::abs(s.z));  // the double runs' own rounding
      if (s.v < box[0].inf() - margin || box[0].sup() + margin < s.v || s.z < box[1].inf() - margin ||
          box[1].sup() + margin < s.z)
        ++misses;
      lo_z = std::min(lo_z, s.z), hi_z = std::max(hi_z, s.z);
    }
    widest_box = std::max(widest_box, box[1].sup() - box[1].inf());
    widest_spread = std::max(widest_spread, hi_z - lo_z);
  }
  CHECK(misses == 0);
  // The runs spread by about half a metre in z on the way; the boxes hold
  // them within half as much again, and end at the stop (0, 7 m) tight.
  CHECK(widest_spread > 0.3);
  CHECK_MESSAGE(widest_box < 1.5 * widest_spread, "box " << widest_box << " m, runs " << widest_spread << " m");
  const auto& end = t.states.back();
  CHECK(end[0].sup() - end[0].inf() < 0.01);
  CHECK(end[1].sup() - end[1].inf() < 0.01);
  CHECK(std::abs(end[1].inf() - 7) < 0.01);
}
