// For-all-time verdicts: the paper's Section 3.3 and Figures 5-7 behind a
// stationary leader, checked against independent simulation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/replay.hpp"
#include "cfcert/statement/question.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {
std::string spec_path(const char* name) { return std::string(CFCERT_SPECS_DIR) + "/" + name; }
Rational q(const char* s) { return *parse_rational(s); }

struct Case {
  Spec spec;
  std::vector<CertifyProblem> problems;
};
Case load(const char* name) {
  Case c{read_spec_file(spec_path(name)), {}};
  c.problems = certify_problems(c.spec);
  return c;
}
const CertifyProblem& principle_problem(const Case& c, PrincipleId id) {
  for (const auto& p : c.problems)
    if (p.principle == id) return p;
  throw std::logic_error("principle not in spec");
}
AllTimeResult run(const Case& c, PrincipleId id) {
  AllTimeOptions o;
  if (c.spec.horizon) o.horizon = *c.spec.horizon;
  return certify_all_time(principle_problem(c, id), *c.spec.initial, c.spec.leader, o);
}
}  // namespace

TEST_CASE("BA-Newell and simplified Gipps keep comfort jam spacing and forward travel for all time") {
  for (const char* name : {"ba-newell-all-time.json", "gipps-simplified-all-time.json"}) {
    const Case c = load(name);
    for (PrincipleId id : {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel}) {
      INFO(name << " " << principle_info(id).name);
      const AllTimeResult r = run(c, id);
      REQUIRE(r.verdict == Verdict::certified);
      CHECK(r.method == "inductive invariant");
      CHECK(r.invariant_premises.size() == 2);
    }
    // Independently: double-precision runs from random states with z >= zeta stay there.
    std::mt19937_64 rng(7);
    const Box& d = principle_problem(c, PrincipleId::comfort_jam_spacing).domain;
    for (int k = 0; k < 20; ++k) {
      SimulationSetup s;
      s.model = c.spec.model;
      s.parameters = c.spec.parameters;
      s.dt = Rational(1, 1000);
      s.duration = Rational(60);
      s.v0 = d[static_cast<int>(Var::v)].hi * Rational(static_cast<int>(rng() % 1000), 1000);
      s.z0 = Rational(7) + (d[static_cast<int>(Var::z)].hi - Rational(7)) * Rational(static_cast<int>(rng() % 1000), 1000);
      const SimulationSummary sum = simulate(s, Arithmetic::double_precision);
      CHECK(sum.min_spacing >= 7 - 1e-9);
      CHECK(sum.min_speed >= -1e-12);
    }
  }
}

TEST_CASE("BDA-Newell from the equilibrium line: collision, and the paper's trace from (30, 55)") {
  const Case c = load("bda-newell-all-time.json");
  for (PrincipleId id : {PrincipleId::comfort_jam_spacing, PrincipleId::minimum_jam_spacing, PrincipleId::forward_travel}) {
    INFO(principle_info(id).name);
    const AllTimeResult r = run(c, id);
    REQUIRE(r.verdict == Verdict::violated);
    REQUIRE(r.violation);
    CHECK(r.violation->v0 == Rational(30));
    CHECK(r.violation->z0 == Rational(55));
  }
  const AllTimeResult css = run(c, PrincipleId::comfort_jam_spacing);
  // z(t+e) = z - e v(t+e) < 7 at the reported step; the enclosure shows it.
  CHECK(css.violation->lhs.hi < 7);
  // The reproduction, run on: the paper's collision 214.5 m deep.
  SimulationSetup s = css.violation->setup;
  s.duration = Rational(60);
  const SimulationSummary sum = simulate(s, Arithmetic::double_precision);
  CHECK(sum.min_spacing == doctest::Approx(-214.5).epsilon(0.002));
}

TEST_CASE("BDA-Newell's deceleration bound: beta below the paper's 9.375 m/s^2 collides from (30, 55)") {
  Case c = load("bda-newell-all-time.json");
  for (const char* beta : {"9", "9.3"}) {
    apply_assignment(c.spec, std::string("beta=") + beta);
    c.problems = certify_problems(c.spec);
    const AllTimeResult r = run(c, PrincipleId::comfort_jam_spacing);
    INFO("beta " << beta);
    REQUIRE(r.verdict == Verdict::violated);
    CHECK(r.violation->v0 == Rational(30));
  }
}

TEST_CASE("BDA-Newell's deceleration bound from above: beta >= 9.385 keeps z >= zeta from every equilibrium state") {
  // At dt = 0.001 the braking envelope clearance >= v^2/(2 beta) is inductive
  // once 2 beta (tau - e) >= mu (9.3809 m/s^2), and holds the equilibrium
  // line once 2 beta tau >= mu (9.375): the threshold lies in (9.375, 9.385].
  Case c = load("bda-newell-all-time.json");
  apply_assignment(c.spec, "dt=0.001");
  for (const char* beta : {"9.385", "10", "12"}) {
    apply_assignment(c.spec, std::string("beta=") + beta);
    c.problems = certify_problems(c.spec);
    const AllTimeResult r = run(c, PrincipleId::comfort_jam_spacing);
    INFO("beta " << beta);
    REQUIRE(r.verdict == Verdict::certified);
    REQUIRE(r.templates.size() == 1);
    CHECK(r.templates[0].kind == Template::braking_envelope);
    // Independently: enclosed simulations from the line never come closer than zeta.
    for (int v0 : {0, 10, 20, 30}) {
      SimulationSetup s;
      s.model = ModelId::bda_newell;
      s.parameters = c.spec.parameters;
      s.dt = Rational(1, 1000);
      s.duration = Rational(40);
      s.v0 = Rational(v0);
      s.z0 = Rational(7) + *parse_rational("1.6") * Rational(v0);
      const SimulationSummary sum = simulate(s, Arithmetic::interval);
      CAPTURE(v0);
      CHECK(sum.min_spacing >= 7 - 1e-9);
    }
  }
  {
    // The invariant itself, checked directly (not through the branches):
    // exact steps from random states of I stay in I.
    apply_assignment(c.spec, "beta=9.385");
    const Params<RationalInterval> p = lift_params<RationalInterval>(c.spec.parameters);
    const Rational beta = c.spec.parameters[ParameterId::beta], zeta(7), e(1, 1000);
    std::mt19937_64 rng(7);
    int inside = 0;
    for (int k = 0; k < 3000; ++k) {
      const Rational v = Rational(static_cast<int>(rng() % 30001), 1000);
      const Rational z = zeta + v * v / (Rational(2) * beta) + Rational(static_cast<int>(rng() % 2000), 100) *
                                                                   Rational(static_cast<int>(rng() % 2), 1);
      const State<RationalInterval> s{RationalInterval(v), RationalInterval(z), RationalInterval(0)};
      const Update<RationalInterval> u = evaluate(ModelId::bda_newell, p, s, RationalInterval(e), RationalInterval(0));
      const RationalInterval v1 = u.v_next, z1 = RationalInterval(z) - RationalInterval(e) * v1;
      ++inside;
      CAPTURE(to_exact_string(v));
      CAPTURE(to_exact_string(z));
      REQUIRE(certainly(v1 >= RationalInterval(0)));
      REQUIRE(certainly(z1 - RationalInterval(zeta) >= v1 * v1 / RationalInterval(Rational(2) * beta)));
    }
    CHECK(inside == 3000);
  }
  apply_assignment(c.spec, "beta=9.375");  // the continuous-time threshold: in discrete time, a collision
  c.problems = certify_problems(c.spec);
  const AllTimeResult r = run(c, PrincipleId::comfort_jam_spacing);
  REQUIRE(r.verdict == Verdict::violated);
  CHECK(r.violation->v0 == Rational(30));
}

TEST_CASE("The IDM travels backward near the end of Treiber's Figure 2 approach") {
  const Case c = load("idm-all-time.json");
  const AllTimeResult r = run(c, PrincipleId::forward_travel);
  REQUIRE(r.verdict == Verdict::violated);
  CHECK(q("100") < r.violation->time);
  CHECK(r.violation->lhs.hi < 0);
  // Braking starts more than 1000 m before the leader, long before B(v).
  const AllTimeResult ssd = run(c, PrincipleId::safe_stopping_distance);
  REQUIRE(ssd.verdict == Verdict::violated);
  CHECK(ssd.violation->obligation == "no-early-braking");
  CHECK(ssd.violation->z.lo > 1000);
}

TEST_CASE("An initial set outside the domain is rejected") {
  Case c = load("idm-all-time.json");
  InitialSet far = *c.spec.initial;
  far.z = {Rational(5000), Rational(5000)};
  CHECK_THROWS_AS(certify_all_time(c.problems.front(), far, c.spec.leader), std::invalid_argument);
}

TEST_CASE("An invariant must keep a moving leader's speed inside the domain") {
  Spec spec = default_spec("ba-newell");
  spec.leader.kind = LeaderKind::braking;
  spec.leader.decel = Rational(3);
  spec.domain[Var::v_leader] = RationalRange{Rational(5), Rational(30)};
  CertifyProblem p = certify_problems(spec).front();
  p.question = Question::invariance;
  p.premises = {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel};
  const auto names = obligation_names(p);
  CHECK(std::find(names.begin(), names.end(), "stays-v_leader-min") != names.end());
  CHECK(certify(p).verdict == Verdict::violated);
  // From v_L = 5 m/s the leader brakes below the domain's 5 m/s.
  Point pt;
  for (auto& x : pt) x = Rational(0);
  pt[static_cast<int>(Var::v)] = Rational(10);
  pt[static_cast<int>(Var::z)] = Rational(100);
  pt[static_cast<int>(Var::v_leader)] = Rational(5);
  pt[static_cast<int>(Var::e)] = Rational(1, 1000);
  CHECK(check_point(p, "stays-v_leader-min", pt).violated());
  pt[static_cast<int>(Var::v_leader)] = Rational(20);
  CHECK_FALSE(check_point(p, "stays-v_leader-min", pt).violated());
}

TEST_CASE("a shared trace cache gives the same verdicts and the same violation as traces made per call") {
  // The IDM from rest 300 m behind a stopped car: backward travel at step
  // 38 384, past the short traces, so it is found on the cached full trace.
  Spec spec = default_spec("idm");
  spec.parameters.set(ParameterId::mu, Rational(100, 3));
  spec.domain[Var::z] = {Rational(0), Rational(400)};
  spec.dt = RationalRange{Rational(1, 1000), Rational(1, 1000)};
  InitialSet initial;
  initial.kind = InitialKind::box;
  initial.v = {Rational(0), Rational(0)};
  initial.z = {Rational(300), Rational(300)};
  AllTimeOptions fresh;
  fresh.horizon = Rational(60);
  fresh.tail_grid = false;
  AllTimeOptions shared = fresh;
  TraceCache cache;
  shared.cache = &cache;
  for (PrincipleId id : {PrincipleId::minimum_jam_spacing, PrincipleId::forward_travel}) {
    CertifyProblem p;
    for (const auto& x : certify_problems(spec))
      if (x.principle == id) p = x;
    INFO(principle_info(id).name);
    const AllTimeResult a = certify_all_time(p, initial, spec.leader, fresh);
    const AllTimeResult b = certify_all_time(p, initial, spec.leader, shared);
    CHECK(a.verdict == b.verdict);
    REQUIRE(a.violation.has_value() == b.violation.has_value());
    if (a.violation) {
      CHECK(a.violation->step == b.violation->step);
      CHECK(a.violation->step == 38384);
      CHECK(a.violation->obligation == b.violation->obligation);
    }
  }
  CHECK(cache.misses == 1);  // the one start, computed once
  CHECK(cache.hits == 1);    // and reused by the second principle
}

TEST_CASE("The Newell family is defined at every state: well-definedness for all time, through BDA-Newell's collision") {
  Case c = load("bda-newell-all-time.json");
  CertifyProblem p = principle_problem(c, PrincipleId::comfort_jam_spacing);
  p.principle = PrincipleId::well_defined;
  const AllTimeResult r = certify_all_time(p, *c.spec.initial, c.spec.leader);
  CHECK(r.verdict == Verdict::certified);
  CHECK(r.method == "defined everywhere");
  // Independently: the exact update is defined along the collision trace
  // from (30, 55), deep into z < 0, and at states far outside any domain.
  SimulationSetup s;
  s.model = ModelId::bda_newell;
  s.parameters = c.spec.parameters;
  s.dt = q("0.01"), s.v0 = q("30"), s.z0 = q("55"), s.duration = q("60");
  const SimulationSummary run = simulate(s, Arithmetic::exact);
  CHECK(run.completed);
  CHECK(run.min_spacing < -200);
  const Params<RationalInterval> ps = lift_params<RationalInterval>(c.spec.parameters);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(-100000, 100000);
  for (int i = 0; i < 200; ++i) {
    const State<RationalInterval> st{RationalInterval(Rational(pick(rng), 100)), RationalInterval(Rational(pick(rng), 10)),
                                     RationalInterval(Rational(pick(rng), 100))};
    CHECK(certainly(evaluate(ModelId::bda_newell, ps, st, RationalInterval(q("0.5")), RationalInterval(0)).defined));
  }
  for (ModelId m : {ModelId::newell, ModelId::ba_newell, ModelId::bda_newell})
    CHECK(problem::defined_everywhere(m, c.spec.parameters));
  // Square roots, divisions by the state, domain conditions: not everywhere.
  for (ModelId m : {ModelId::idm, ModelId::idm_2013, ModelId::gipps_simplified, ModelId::gipps, ModelId::krauss})
    CHECK_FALSE(problem::defined_everywhere(m, default_spec(model_info(m).name).parameters));
}

TEST_CASE("Newell behind a stopped car never speeds up from its time-gap line or inside it (the closing invariant)") {
  const Case c = load("newell-all-time.json");
  for (PrincipleId id : {PrincipleId::bounded_acceleration, PrincipleId::maximum_speed}) {
    const AllTimeResult r = run(c, id);
    CHECK(r.verdict == Verdict::certified);
    CHECK(r.method == "inductive invariant");
    REQUIRE(r.templates.size() == 1);
    CHECK(r.templates[0].kind == Template::closing);
  }
  // Brute force, exactly: from states at or inside the line (z - zeta <=
  // tau v), the speed never rises and the state stays inside.
  const ParameterSet ps = c.spec.parameters;
  const Rational zeta = ps[ParameterId::zeta], tau = ps[ParameterId::tau], e(1, 10);
  const Params<RationalInterval> p = lift_params<RationalInterval>(ps);
  std::mt19937_64 rng(3);
  for (int s = 0; s < 200; ++s) {
    Rational v(static_cast<int>(rng() % 3001), 100);                      // [0, 30] m/s
    Rational z = zeta + tau * v * Rational(static_cast<int>(rng() % 1001), 1000);  // zeta .. the line
    for (int k = 0; k < 200; ++k) {
      const Update<RationalInterval> u =
          evaluate(ModelId::newell, p, State<RationalInterval>{RationalInterval(v), RationalInterval(z), RationalInterval(0)},
                   RationalInterval(e), RationalInterval(0));
      REQUIRE(certainly(u.defined));
      const Rational next = u.v_next.lower();
      REQUIRE(u.v_next.upper() == next);  // exact
      REQUIRE(!(v < next));
      v = next;
      z = z - e * v;
      REQUIRE(!(tau * v < z - zeta));
    }
  }
}

TEST_CASE("Simplified Gipps's safe stopping from the whole equilibrium line: violated where the line meets the premise") {
  // On the line z = zeta + tau v the premise clearance >= v tau' + v^2/(2 beta)
  // holds only for v <= 2 beta (tau - tau') = 2.004 m/s; the coarse starts
  // (0, 8.3, ..., 33.3 m/s) miss it, the premise's own starts find it.
  InitialSet line;
  line.kind = InitialKind::equilibrium;
  line.v = {Rational(0), Rational(100, 3)};
  Spec spec = default_spec("gipps-simplified");  // as cfcert_bench_all_time poses it
  spec.parameters.set(ParameterId::mu, Rational(100, 3));
  CertifyProblem pr;
  for (const auto& p : certify_problems(spec))
    if (p.principle == PrincipleId::safe_stopping_distance) pr = p;
  REQUIRE(pr.principle == PrincipleId::safe_stopping_distance);
  AllTimeOptions o;
  o.horizon = Rational(60);
  const AllTimeResult r = certify_all_time(pr, line, LeaderScript{}, o);
  REQUIRE(r.verdict == Verdict::violated);
  REQUIRE(r.violation);
  const TraceViolation& tv = *r.violation;
  CHECK(tv.v0 > Rational(0));
  CHECK(tv.v0 <= Rational(2));
  // By hand, in doubles: the premise holds at the start with room, and the
  // first step brakes to the safe speed, whose clearance is B(v') exactly,
  // less the e v' the step then closes.
  const double beta = 1.67, tr = 1, e = 0.001, alpha = 0.73, mu = 100.0 / 3;
  const double v = to_nearest_double(tv.v0), c = to_nearest_double(tv.z0 - Rational(7));
  CHECK(c - (v * tr + v * v / (2 * beta)) > 1e-3);
  if (tv.step == 0) {
    const double vn = std::min(v + e * alpha * (1 - v / mu), std::sqrt(beta * beta * tr * tr + 2 * beta * c) - beta * tr);
    CHECK((c - e * vn) - (vn * tr + vn * vn / (2 * beta)) < -1e-4);
  }
  const TraceReplayOutcome replayed = replay_trace_violation({tv.setup, pr.principle, pr.options, tv.obligation, tv.step});
  CHECK(replayed.confirmed);
}

TEST_CASE("Gipps from its equilibrium line: the first step enters its safe-speed level set, which it keeps") {
  const Case c = load("gipps-all-time.json");
  for (PrincipleId id : {PrincipleId::comfort_jam_spacing, PrincipleId::minimum_jam_spacing, PrincipleId::forward_travel,
                         PrincipleId::speed_limit, PrincipleId::well_defined}) {
    INFO(principle_info(id).name);
    const AllTimeResult r = run(c, id);
    REQUIRE(r.verdict == Verdict::certified);
    CHECK(r.method == "inductive invariant");
    CHECK(r.reached_after == 1);
    REQUIRE(r.templates.size() == 1);
    CHECK(r.templates[0].kind == Template::stopping_distance);
    CHECK(r.templates[0].reaction_of == ParameterId::tau_1);
    // The line itself is not in the set (at v = 9 m/s, tau v = 14.4 m of
    // clearance against (tau_1 - e) v + v^2/(2 beta) = 30.2 m): entered, not held.
    const auto held = invariant_questions(principle_problem(c, id), *c.spec.initial, r.invariant_premises, r.templates);
    CHECK(certify(held.front().problem).verdict == Verdict::violated);
  }
  // Independently, in doubles, Gipps's step as the paper writes it: from 60
  // states of the line for 60 s, every state after the first lies in the set,
  // above zeta, at v in [0, mu], with the root's argument positive.
  const double beta = 1.67, t1 = 2.0 / 3, tr = 1, ap = 0.73, mu = 100.0 / 3, e = 0.001, zeta = 7;
  double worst_template = 1e9, worst_gap = 1e9, worst_arg = 1e9, least_v = 1e9, most_v = -1e9;
  for (int k = 0; k <= 60; ++k) {
    double v = mu * k / 60, z = zeta + 1.6 * v;
    for (int step = 0; step < 60000; ++step) {
      const double arg = beta * beta * t1 * t1 + 2 * beta * (z - zeta) + 2 * beta * (t1 - tr) * v;
      worst_arg = std::min(worst_arg, arg);
      const double accel = v + 2.5 * ap * e * (1 - v / mu) * std::sqrt(0.025 + v / mu);
      v = std::min(accel, std::sqrt(arg) - beta * t1);
      z -= e * v;
      const double c0 = z - zeta;
      worst_template = std::min(worst_template, c0 - (t1 - e) * v - v * v / (2 * beta));
      worst_gap = std::min(worst_gap, c0);
      least_v = std::min(least_v, v), most_v = std::max(most_v, v);
    }
  }
  CHECK(worst_template > -1e-9);
  CHECK(worst_gap > -1e-9);
  CHECK(worst_arg > 0);
  CHECK(least_v > -1e-12);
  CHECK(most_v <= mu);
}

TEST_CASE("BDA-Newell through its collision keeps the speed limit and bounded control: an invariant unbounded in v and z") {
  const Case c = load("bda-newell-all-time.json");
  for (PrincipleId id : {PrincipleId::speed_limit, PrincipleId::bounded_acceleration, PrincipleId::bounded_deceleration}) {
    INFO(principle_info(id).name);
    const AllTimeResult r = run(c, id);
    REQUIRE(r.verdict == Verdict::certified);
    CHECK(r.method == "inductive invariant");
    CHECK(r.relaxed.below[static_cast<int>(Var::z)]);
    CHECK(r.relaxed.below[static_cast<int>(Var::v)]);
    CHECK(r.invariant_premises == std::vector<PrincipleId>{PrincipleId::speed_limit});
    // Within the domain no set holds the trajectories: the same set bounded
    // by the domain is not inductive (the collision takes z below 0).
    const auto bounded = invariant_questions(principle_problem(c, id), *c.spec.initial, r.invariant_premises, {});
    CHECK(certify(bounded[1].problem).verdict == Verdict::violated);
  }
  // Independently, in doubles: the paper's run from (30, 55) at its step
  // goes 214.5 m past the leader and backs off again; at every step
  // v <= mu, and where v >= 0 (the premise) the acceleration lies in
  // [-beta, alpha (1 - v/mu)].
  const double e = 0.0001, alpha = 0.73, beta = 1.67, mu = 30, zeta = 7, tau = 1.6;
  double v = 30, z = 55, least_z = 1e9, least_v = 1e9, worst = 1e9, fastest = -1e9;
  for (int step = 0; step < 1200000; ++step) {
    const double next = std::max(v - e * beta, std::min({v + e * alpha * (1 - v / mu), mu, (z - zeta) / tau}));
    fastest = std::max(fastest, next);
    if (v >= 0) worst = std::min({worst, v + e * alpha * (1 - v / mu) - next + 1e-12, next - (v - e * beta) + 1e-12});
    v = next;
    z -= e * v;
    least_z = std::min(least_z, z), least_v = std::min(least_v, v);
  }
  CHECK(fastest <= mu);
  CHECK(least_z < -200);  // far outside any domain of spacings >= 0
  CHECK(least_v < 0);
  CHECK(worst >= 0);
}

TEST_CASE("fvdm from every state of its premises: traces start at their bounds too, where it collides and then backs off") {
  // The coarse grid over the domain (z from 0) starts no trace at the jam
  // spacing z = zeta: cut down to the premises, it does, at full speed.
  const Case c = load("fvdm-all-time.json");
  for (PrincipleId id : {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel}) {
    INFO(principle_info(id).name);
    const AllTimeResult r = run(c, id);
    REQUIRE(r.verdict == Verdict::violated);
    REQUIRE(r.violation);
    CHECK(r.violation->v0 == Rational(30));
    CHECK(r.violation->z0 == Rational(7));
    const CertifyProblem& pr = principle_problem(c, id);
    CHECK(replay_trace_violation({r.violation->setup, pr.principle, pr.options, r.violation->obligation, r.violation->step}).confirmed);
  }
  // Independently, in doubles: 0.1 s steps of v + e (kappa (V(z) - v) - lambda v).
  const double e = 0.1, kappa = 0.41, lambda = 0.5;
  double v = 30, z = 7, least_z = 1e9, least_v = 1e9;
  for (int k = 0; k < 100; ++k) {
    v += e * (kappa * (6.75 + 7.91 * std::tanh(0.13 * (z - 5) - 1.57) - v) - lambda * v);
    z -= e * v;
    least_z = std::min(least_z, z), least_v = std::min(least_v, v);
  }
  CHECK(least_z < 7);
  CHECK(least_v < 0);
}

TEST_CASE("acc-ctg never travels backward from every state of its premises: the whole plane is its invariant") {
  const Case c = load("acc-ctg-all-time.json");
  REQUIRE(c.spec.initial->kind == InitialKind::premises);
  const AllTimeResult r = run(c, PrincipleId::forward_travel);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "inductive invariant");
  CHECK(r.invariant_premises.empty());
  for (Var x : {Var::v, Var::z}) {
    CHECK(r.relaxed.below[static_cast<int>(x)]);
    CHECK(r.relaxed.above[static_cast<int>(x)]);
  }
  // The premises' own set is not inductive: it cannot stand for them.
  const auto own = invariant_questions(principle_problem(c, PrincipleId::forward_travel), *c.spec.initial,
                                       principle_problem(c, PrincipleId::forward_travel).premises, {});
  CHECK(certify(own.back().problem).verdict == Verdict::certified);  // forward travel on it, one step
  CHECK(certify(own[own.size() - 2].problem).verdict == Verdict::violated);  // but it is left (z < zeta)
  // The questions the checker rebuilds from the same claim are proved again.
  const auto questions = invariant_questions(principle_problem(c, PrincipleId::forward_travel), *c.spec.initial,
                                             r.invariant_premises, {}, 0, r.relaxed);
  REQUIRE(questions.size() == r.proofs.size());
  for (const auto& q : questions) CHECK(certify(q.problem).verdict == Verdict::certified);
}

TEST_CASE("For all time over a domain with an open end: the invariant reaches out with it") {
  // BA-Newell behind a stopped car from every state with z >= zeta and
  // v in [0, mu], z up to +infinity: the premises' set is inductive there too.
  Spec spec = read_spec_file(spec_path("ba-newell-all-time.json"));
  spec.domain[Var::z] = {Rational(7), Rational(7)};
  spec.domain_unbounded.above[static_cast<int>(Var::z)] = true;
  const auto problems = certify_problems(spec);
  for (const auto& p : problems) {
    if (p.principle != PrincipleId::comfort_jam_spacing) continue;
    REQUIRE(p.unbounded.above[static_cast<int>(Var::z)]);
    const AllTimeResult r = certify_all_time(p, *spec.initial, spec.leader);
    REQUIRE(r.verdict == Verdict::certified);
    // The inductive question asks nothing of z's staying below a bound.
    const auto questions = invariant_questions(p, *spec.initial, r.invariant_premises, r.templates, r.reached_after, r.relaxed);
    bool stays_z_max = false;
    for (const auto& q : questions)
      for (const auto& name : obligation_names(q.problem)) stays_z_max = stays_z_max || name == "stays-z-max";
    CHECK_FALSE(stays_z_max);
    for (const auto& q : questions) CHECK(q.problem.unbounded.above[static_cast<int>(Var::z)]);
  }
}
