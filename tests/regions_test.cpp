// Parameters that range (docs/regions.md): a one-step or for-all-time
// verdict covers every value in the range. Checked against hand-derived
// thresholds (one step; BDA-Newell's beta for all time, Section 3.3),
// Lemma 3.1 (e <= tau), single-valued runs at sampled parameter points,
// double runs at random values of a box (grids over a parameter box), and
// the checker on every certified region.
#include <doctest/doctest.h>


#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/region.hpp"
#include "cfcert/io/certificate.hpp"
#include "cfcert/io/certify_report.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {

Spec spec_of(const std::string& text) { return parse_spec(parse_exact_json(text, "test.json")); }

CertifyResult certify_first(const Spec& spec) {
  CertifyBudget budget;
  budget.time_limit = 20;
  return certify(certify_problems(spec).front(), budget);
}

// min(v + e alpha, 30) with v <= 20, e = 0.1: v(t+e) <= mu for every state
// exactly when mu >= 20 + 0.1 * 0.73 = 20.073.
std::string capped(const std::string& mu_min) {
  return R"j({"model": {"name": "capped", "update": "min(v + e * alpha, 30)"},
    "parameters": {"mu": {"min": )j" + mu_min + R"j(, "max": 40}}, "dt": 0.1, "leader": {"type": "stationary"},
    "domain": {"v": {"min": 0, "max": 20}, "z": {"min": 0, "max": 100}}, "principles": {"speed-limit": {}}})j";
}

std::string lemma_3_1(const std::string& tau_min) {
  return R"j({"model": "newell", "parameters": {"tau": {"min": )j" + tau_min + R"j(, "max": 3}, "mu": {"min": 10, "max": 50}},
    "dt": {"min": 0, "max": 0.5}, "leader": {"type": "bounded", "max_speed": 50},
    "domain": {"v": {"min": 0, "max": 50}, "z": {"min": 0, "max": 300}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing", "forward-travel"]},
                   "forward-travel": {"premises": ["comfort-jam-spacing", "forward-travel"]}}})j";
}

}  // namespace

TEST_CASE("a ranging parameter is a variable of the problem, named as itself") {
  const Spec spec = spec_of(capped("20"));
  const auto problems = certify_problems(spec);
  REQUIRE(problems.front().ranged == std::vector<ParameterId>{ParameterId::mu});
  const int var = first_parameter_var;
  CHECK(problems.front().domain[var].lo == Rational(20));
  CHECK(problems.front().domain[var].hi == Rational(40));
  CHECK(free_variables(problems.front())[var]);
  CHECK(variable_name(problems.front(), var) == "mu");
  CHECK(variable_unit(problems.front(), var) == "m/s");
}

TEST_CASE("the threshold mu = 20.073 splits certified from violated, exactly") {
  CHECK(certify_first(spec_of(capped("20.073"))).verdict == Verdict::certified);
  const Spec below = spec_of(capped("20.072"));
  const CertifyResult r = certify_first(below);
  REQUIRE(r.verdict == Verdict::violated);
  REQUIRE(r.counterexample);
  const Rational mu = r.counterexample->point[first_parameter_var];
  CHECK(Rational(20072, 1000) <= mu);
  CHECK(mu < Rational(20073, 1000));
  // The violation is a fact at that parameter value, re-checked on its own.
  const PointCheck c = check_point(certify_problems(below).front(), r.counterexample->obligation, r.counterexample->point);
  CHECK(c.violated());
  // And at one value: the same model with mu fixed there is violated too.
  Spec fixed = below;
  fixed.parameter_ranges.clear();
  fixed.parameters.set(ParameterId::mu, mu);
  CHECK(certify_first(fixed).verdict == Verdict::violated);
}

TEST_CASE("Lemma 3.1 for every tau in [0.5, 3] and mu in [10, 50], and its failure where e > tau may hold") {
  const Spec spec = spec_of(lemma_3_1("0.5"));
  for (const auto& p : certify_problems(spec)) {
    CAPTURE(principle_info(p.principle).name);
    CHECK(certify(p).verdict == Verdict::certified);
  }
  // Sampled parameter points, each certified on its own.
  std::mt19937 rng(3);
  for (int i = 0; i < 6; ++i) {
    Spec one = spec;
    one.parameter_ranges.clear();
    one.parameters.set(ParameterId::tau, Rational(static_cast<int>(50 + rng() % 251), 100));
    one.parameters.set(ParameterId::mu, Rational(static_cast<int>(10 + rng() % 41)));
    for (const auto& p : certify_problems(one)) CHECK(certify(p).verdict == Verdict::certified);
  }
  // tau down to 0.3 < e = 0.5: the jam spacing can be lost, at a tau < e.
  const Spec short_gap = spec_of(lemma_3_1("0.3"));
  const CertifyResult r = certify_first(short_gap);
  REQUIRE(r.verdict == Verdict::violated);
  const auto& pt = r.counterexample->point;
  const auto problem = certify_problems(short_gap).front();
  const int tau_var = first_parameter_var + 0;  // tau comes before mu in the table
  REQUIRE(variable_name(problem, tau_var) == "tau");
  CHECK(pt[tau_var] < pt[static_cast<int>(Var::e)]);
}

TEST_CASE("a range where one value is needed, or that the defaults cannot follow, is refused") {
  auto refused = [](const std::string& text, const std::string& where) {
    try {
      spec_of(text);
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find(where) != std::string::npos);
      return true;
    }
    return false;
  };
  CHECK(refused(R"j({"model": "idm", "parameters": {"delta": {"min": 2, "max": 4}}})j", "/parameters/delta"));
  CHECK(refused(R"j({"model": "newell", "parameters": {"tau": {"min": 0.5, "max": 3}}})j", "/domain/v"));
  CHECK(refused(R"j({"model": "newell", "parameters": {"tau": {"min": 3, "max": 0.5}}})j", "/parameters/tau"));
  CHECK(refused(R"j({"model": "newell", "parameters": {"tau": {"min": -1, "max": 3}}})j", "/parameters/tau/min"));
  CHECK(refused(R"j({"model": "idm", "parameters": {"zeta_min": {"min": 5, "max": 8}},
                    "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 0, "max": 100}}})j", "/parameters/zeta_min"));
  const Spec spec = spec_of(capped("20"));
  CHECK_THROWS_AS(require_parameter_values(spec, "simulate"), InputError);
}

TEST_CASE("a paving of mu brackets the threshold 20.073 within the resolution, the same on one thread as on two") {
  const Spec spec = spec_of(capped("20"));
  const CertifyProblem problem = certify_problems(spec).front();
  RegionOptions o;
  o.resolution = {Rational(1, 100)};
  RegionResult runs[2];
  for (unsigned threads : {1u, 2u}) {
    o.threads = threads;
    runs[threads - 1] = pave(problem, o);
  }
  const RegionResult& r = runs[0];
  CHECK_FALSE(r.budget_spent);
  REQUIRE(r.transitions.size() == 1);
  const VerdictChange& t = r.transitions.front();
  CHECK(t.from == Verdict::violated);
  CHECK(t.to == Verdict::certified);
  const Rational threshold(20073, 1000);
  CHECK(t.within.lo <= threshold);
  CHECK(threshold <= t.within.hi);
  CHECK(t.within.hi - t.within.lo <= Rational(1, 100));
  // Every region: certified ones lie above the threshold, violated ones
  // hold their witness, which violates at its own value.
  for (const Region& region : r.regions) {
    if (region.verdict == Verdict::certified) CHECK(threshold <= region.box[0].lo);
    if (region.verdict == Verdict::violated) {
      REQUIRE(region.witness);
      const Rational w = region.witness->point[first_parameter_var];
      CHECK(region.box[0].lo <= w);
      CHECK(w <= region.box[0].hi);
      CHECK(w < threshold);
      CHECK(check_point(with_parameter_box(problem, region.box), region.witness->obligation, region.witness->point).violated());
    }
  }
  // The regions cover the range without overlap.
  Rational at(20);
  for (const Region& region : r.regions) {
    CHECK(region.box[0].lo == at);
    at = region.box[0].hi;
  }
  CHECK(at == Rational(40));
  // Thread count changes nothing.
  REQUIRE(runs[1].regions.size() == r.regions.size());
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    CHECK(runs[1].regions[i].verdict == r.regions[i].verdict);
    CHECK(runs[1].regions[i].box[0].lo == r.regions[i].box[0].lo);
  }
}

TEST_CASE("a sub-box of a ranging zeta moves the gap's range with it") {
  const Spec spec = spec_of(R"j({"model": "newell", "parameters": {"zeta": {"min": 2, "max": 10}},
    "leader": {"type": "stationary"}, "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 0, "max": 100}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing"]}}})j");
  const CertifyProblem p = certify_problems(spec).front();
  REQUIRE(p.gap_from == ParameterId::zeta);
  const Range& gap = p.domain[static_cast<int>(Var::z)];
  CHECK(gap.lo == Rational(0));
  CHECK(gap.hi == Rational(98));  // 100 - 2
  const CertifyProblem q = with_parameter_box(p, {Range{Rational(4), Rational(6)}});
  CHECK(q.domain[static_cast<int>(Var::z)].hi == Rational(96));
  CHECK(certify(q).verdict == Verdict::certified);
}

namespace {
// A for-all-time certified result as the checker's claim, through the
// certificate's JSON (what `cfcert check` reads).
check::CheckOutcome check_all_time(const CertifyProblem& problem, const InitialSet& initial, const AllTimeResult& r) {
  std::vector<CertifyResult> one_step(1);
  one_step[0].verdict = Verdict::inconclusive;
  std::vector<AllTimeReport> all_time(1);
  all_time[0].result = r;
  const nlohmann::json j = certificate_to_json("test", {problem}, one_step, initial, all_time);
  const CertificateFile c = parse_certificate(parse_exact_json(j.dump(), "certificate.json"));
  REQUIRE(c.claims.size() == 1);
  REQUIRE(c.claims[0].all_time);
  return check::check_claim(c.claims[0]);
}
}  // namespace

TEST_CASE("BDA-Newell's beta threshold for all time at dt = 0.001: within 0.01, every region proved or witnessed") {
  // Section 3.3: in continuous time a stop from every equilibrium state with
  // v <= 30 m/s needs beta >= 30 / (2 tau) = 9.375; at dt = 0.001 the trace
  // from (30 m/s, 55 m) still collides at 9.375, and the braking envelope
  // is inductive from beta >= mu / (2 (tau - e)) = 9.3809 on.
  const Spec spec = read_spec_file(std::string(CFCERT_SPECS_DIR) + "/bda-newell-beta-region.json");
  const CertifyProblem problem = certify_problems(spec).front();
  RegionOptions o;
  o.resolution = {spec.resolution.at(ParameterId::beta)};
  AllTimeRegions at{*spec.initial, spec.leader, all_time_options(spec)};
  const RegionResult r = pave(problem, o, &at);
  CHECK_FALSE(r.budget_spent);
  REQUIRE(r.transitions.size() == 1);
  const VerdictChange& t = r.transitions.front();
  CHECK(t.from == Verdict::violated);
  CHECK(t.to == Verdict::certified);
  CHECK(Rational(9375, 1000) <= t.within.lo);
  CHECK(t.within.hi <= Rational(9385, 1000));
  CHECK(t.within.hi - t.within.lo <= Rational(1, 100));
  Rational covered(1);
  std::size_t certified = 0;
  for (const Region& region : r.regions) {
    CHECK(region.box[0].lo == covered);
    covered = region.box[0].hi;
    CHECK(region.verdict != Verdict::inconclusive);
    if (region.verdict == Verdict::violated) {
      // A collision trace at a value of the region, which a run at that one
      // value finds again.
      REQUIRE(region.trace);
      REQUIRE(region.witness_point.size() == 1);
      const Rational& beta = region.witness_point[0];
      CHECK(region.box[0].lo <= beta);
      CHECK(beta <= region.box[0].hi);
      CHECK(region.trace->setup.parameters[ParameterId::beta] == beta);
      CHECK(beta <= Rational(9385, 1000));
      CHECK(region.trace->obligation == "spacing");
    }
    if (region.verdict == Verdict::certified) {
      ++certified;
      CHECK(Rational(9375, 1000) <= region.box[0].lo);
      // Proved again with its covers, and the proof checked.
      CertifyBudget budget;
      budget.record_cover = true;
      budget.time_limit = 0;
      const CertifyProblem sub = with_parameter_box(problem, region.box);
      const AllTimeResult again = certify_all_time(sub, *spec.initial, spec.leader, all_time_options(spec), budget);
      REQUIRE(again.verdict == Verdict::certified);
      CHECK(again.method == "inductive invariant");
      const check::CheckOutcome out = check_all_time(sub, *spec.initial, again);
      INFO(out.failure);
      CHECK(out.valid);
    }
  }
  CHECK(covered == Rational(12));
  CHECK(certified >= 1);
  // The violated values the trace search picked replay at a single value.
  const Region& below = r.regions.front();
  const CertifyProblem one = at_parameter_point(problem, below.witness_point);
  const AllTimeResult single = certify_all_time(one, *spec.initial, spec.leader, all_time_options(spec));
  CHECK(single.verdict == Verdict::violated);
}

TEST_CASE("for all time over a range: one proof for every beta, refused by the checker when narrowed or widened") {
  const Spec spec = read_spec_file(std::string(CFCERT_SPECS_DIR) + "/bda-newell-beta-region.json");
  CertifyProblem problem = with_parameter_box(certify_problems(spec).front(), {{Rational(10), Rational(12)}});
  CertifyBudget budget;
  budget.record_cover = true;
  budget.time_limit = 0;
  const AllTimeResult r = certify_all_time(problem, *spec.initial, spec.leader, all_time_options(spec), budget);
  REQUIRE(r.verdict == Verdict::certified);
  REQUIRE(r.templates.size() == 1);
  CHECK(r.templates[0].b_is_beta);
  CHECK(check_all_time(problem, *spec.initial, r).valid);
  // The same covers do not prove a wider range: the checker rebuilds the
  // questions over [9, 12], where the envelope is not inductive.
  CertifyProblem wider = with_parameter_box(problem, {{Rational(9), Rational(12)}});
  CHECK_FALSE(check_all_time(wider, *spec.initial, r).valid);
  // Nor one whose envelope is a fixed b = 10 instead of following beta.
  AllTimeResult fixed = r;
  fixed.templates[0].b_is_beta = false;
  fixed.templates[0].b = Rational(10);
  CHECK_FALSE(check_all_time(problem, *spec.initial, fixed).valid);
  // Below the threshold a range is violated at a value of it, by a trace.
  const CertifyProblem low = with_parameter_box(problem, {{Rational(1), Rational(9)}});
  const AllTimeResult v = certify_all_time(low, *spec.initial, spec.leader, all_time_options(spec));
  REQUIRE(v.verdict == Verdict::violated);
  REQUIRE(v.violation);
  REQUIRE(v.violation->parameter_point.size() == 1);
  CHECK(v.violation->parameter_point[0].first == ParameterId::beta);
  CHECK(!(v.violation->parameter_point[0].second < Rational(1)));
  CHECK(!(Rational(9) < v.violation->parameter_point[0].second));
}

TEST_CASE("simplified Gipps: the safe stopping distance fails one step ahead for every (tau', beta), as derived") {
  // The model's safe speed solves B(v(t+e)) = c(t) = z - zeta, B(v) = v tau' + v^2/(2 beta);
  // behind a stopped car c(t+e) = c(t) - e v(t+e) < B(v(t+e)) whenever v(t+e) > 0.
  const Spec spec = read_spec_file(std::string(CFCERT_SPECS_DIR) + "/gipps-simplified-ssd-region.json");
  const CertifyProblem problem = certify_problems(spec).front();
  REQUIRE(problem.ranged == std::vector<ParameterId>{ParameterId::tau_reaction, ParameterId::beta});
  RegionOptions o;
  o.resolution = {spec.resolution.at(ParameterId::tau_reaction), spec.resolution.at(ParameterId::beta)};
  const RegionResult r = pave(problem, o);
  CHECK(r.regions.size() >= 16);  // split down to the resolution: at least 4 x 4
  for (const Region& region : r.regions) {
    CHECK(region.verdict == Verdict::violated);
    REQUIRE(region.witness);
    CHECK(check_point(with_parameter_box(problem, region.box), region.witness->obligation, region.witness->point).violated());
    // Independently, in doubles: at the region's middle, from a state on
    // the boundary c = B(v) with v = 10 m/s, the step lands well inside it.
    const double tau = (to_nearest_double(region.box[0].lo) + to_nearest_double(region.box[0].hi)) / 2;
    const double beta = (to_nearest_double(region.box[1].lo) + to_nearest_double(region.box[1].hi)) / 2;
    const double e = 0.1, alpha = 0.73, mu = 100.0 / 3, v = 10;
    const auto stop = [&](double u) { return u * tau + u * u / (2 * beta); };
    const double c = stop(v);
    const double safe = -beta * tau + std::sqrt(beta * beta * tau * tau + 2 * beta * c);
    const double next = std::min(v + e * alpha * (1 - v / mu), safe);
    CHECK(c - e * next < stop(next) - 0.5 * e * next);
  }
}

TEST_CASE("for all time with a ranging zeta: the spacing stays within z's own range, not the gap's") {
  // BDA-Newell with beta = 1 braking from 30 m/s needs about 450 m, so from
  // z near 20000 m it passes below z = 100 m, the domain's least z, and on
  // below zeta: I = {z >= zeta, v >= 0} within the domain is not inductive.
  // (Compared with the gap's least value 100 - 8 it looked inductive.)
  const Spec crash = spec_of(R"j({"model": "bda-newell",
    "parameters": {"zeta": {"min": 0.001, "max": 8}, "tau": 1.6, "mu": 30, "alpha": 0.73, "beta": 1}, "dt": 0.1,
    "leader": {"type": "stationary"}, "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 100, "max": 20000}},
    "initial": {"type": "box", "v": {"min": 29, "max": 30}, "z": {"min": 19000, "max": 20000}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing", "forward-travel"]}}})j");
  const CertifyProblem p = certify_problems(crash).front();
  REQUIRE(p.gap_from == ParameterId::zeta);
  CHECK(certify_all_time(p, *crash.initial, crash.leader, all_time_options(crash)).verdict != Verdict::certified);
  // Independently, in doubles: at zeta = 7.5 the follower from (30, 20000) ends below zeta.
  double v = 30, z = 20000, lowest = z;
  for (int k = 0; k < 20000 && v > 0; ++k) {
    v = std::max(v - 0.1, std::min({v + 0.1 * 0.73 * (1 - v / 30), 30.0, (z - 7.5) / 1.6}));
    z -= 0.1 * v;
    lowest = std::min(lowest, z);
  }
  CHECK(lowest < 7.5);
  // BA-Newell keeps it for every zeta in [2, 10] from a box: certified, and checked.
  const Spec kept = spec_of(R"j({"model": "ba-newell",
    "parameters": {"zeta": {"min": 2, "max": 10}, "tau": 1.6, "mu": 30, "alpha": 0.73}, "dt": 0.1,
    "leader": {"type": "stationary"}, "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 0, "max": 700}},
    "initial": {"type": "box", "v": {"min": 0, "max": 10}, "z": {"min": 50, "max": 600}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing", "forward-travel"]}}})j");
  const CertifyProblem q = certify_problems(kept).front();
  CertifyBudget budget;
  budget.record_cover = true;
  budget.time_limit = 0;
  const AllTimeResult r = certify_all_time(q, *kept.initial, kept.leader, all_time_options(kept), budget);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(check_all_time(q, *kept.initial, r).valid);
}

TEST_CASE("a grid over a parameter box: the IDM near its stop for every (alpha, beta) of a band, checked, refused wider") {
  const Spec spec = read_spec_file(std::string(CFCERT_SPECS_DIR) + "/idm-stop-grid-range.json");
  CertifyProblem problem;
  for (const CertifyProblem& p : certify_problems(spec))
    if (p.principle == PrincipleId::minimum_jam_spacing) problem = p;
  REQUIRE(problem.ranged == std::vector<ParameterId>{ParameterId::alpha, ParameterId::beta});
  const AllTimeResult r = certify_all_time(problem, *spec.initial, spec.leader, all_time_options(spec));
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "grid invariant");
  REQUIRE(r.grid);
  const check::CheckOutcome ok = check_all_time(problem, *spec.initial, r);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A sub-box is proved by the same cells; a wider one is not (its cells
  // are rebuilt over the wider box, where some image leaves W).
  CHECK(check_all_time(with_parameter_box(problem, {{Rational(73, 100), Rational(74, 100)}, {Rational(167, 100), Rational(168, 100)}}),
                       *spec.initial, r).valid);
  const check::CheckOutcome wide = check_all_time(
      with_parameter_box(problem, {{Rational(1, 2), Rational(1)}, {Rational(1), Rational(2)}}), *spec.initial, r);
  CHECK_FALSE(wide.valid);
  // Independently: double runs at random parameters of the box, from
  // random states of the initial box, keep z >= zeta' for 60 s.
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 40; ++k) {
    ParameterSet ps = problem.parameters;
    ps.set(ParameterId::alpha, rational_from_double(0.7 + 0.1 * unit(rng)));
    ps.set(ParameterId::beta, rational_from_double(1.6 + 0.1 * unit(rng)));
    const Params<double> p = lift_params<double>(ps);
    State<double> s{-1 + 2 * unit(rng), 6 + 3 * unit(rng), 0};
    for (int step = 0; step < 6000; ++step) {
      const Update<double> u = evaluate(ModelId::idm, p, s, 0.01, 0.0);
      REQUIRE(certainly(u.defined));
      s = Transition<double>{s, 0.01, u.v_next, 0.0}.next_state();
      REQUIRE(s.z >= 5);
    }
  }
}

TEST_CASE("Treiber's start over a small (alpha, beta) box: one trace over the whole box into a grid, checked, refused wider") {
  const Spec spec = spec_of(R"j({"model": "idm",
    "parameters": {"zeta": 7, "zeta_min": 5, "tau": 1.6, "mu": "100/3", "delta": 4,
                   "alpha": {"min": 0.73, "max": 0.7305}, "beta": {"min": 1.67, "max": 1.6705}},
    "dt": 0.001, "leader": {"type": "stationary"},
    "domain": {"v": {"min": -2, "max": "100/3"}, "z": {"min": 0, "max": 2600}},
    "initial": {"type": "box", "v": 0, "z": 2500}, "horizon": 125,
    "principles": {"minimum-jam-spacing": {}}})j");
  const CertifyProblem problem = certify_problems(spec).front();
  AllTimeOptions o = all_time_options(spec);
  o.invariant_seconds = 0;
  CertifyBudget budget;
  budget.max_boxes = 2000;  // the invariant candidates fail here anyway
  budget.time_limit = 0;     // the verdict from the budgets alone, however slow the build (sanitizers)
  const AllTimeResult r = certify_all_time(problem, *spec.initial, spec.leader, o, budget);
  const std::string last_note = r.notes.empty() ? std::string() : r.notes.back();
  INFO(last_note);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "trace into a grid invariant");
  REQUIRE(r.lead_in);
  CHECK(r.lead_in->arithmetic == TraceArithmetic::qr);
  CHECK(r.lead_in->steps == 125000);
  // Every trajectory of the box ends near the stop (0, 7 m).
  CHECK(r.lead_in->v_end.hi - r.lead_in->v_end.lo < 0.01);
  CHECK(std::abs(r.lead_in->z_end.mid() - 7) < 0.01);
  const check::CheckOutcome ok = check_all_time(problem, *spec.initial, r);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // Ten times wider in alpha, the checker's own trace over the box spreads
  // past the grid before the horizon.
  const check::CheckOutcome wide =
      check_all_time(with_parameter_box(problem, {{Rational(73, 100), Rational(735, 1000)}, {Rational(167, 100), Rational(16705, 10000)}}),
                     *spec.initial, r);
  CHECK_FALSE(wide.valid);
  CHECK(wide.failure.find("lead-in") != std::string::npos);
}

TEST_CASE("a grid over a ranging tau: the checker places the equilibrium line for every tau, not the range's low end") {
  // Found by review: the region check read tau's one stored value, so a
  // claim from v in [0, 1.8] passed though at tau = 1.7 the line reaches
  // z = 7 + 1.7 * 1.8 = 10.06 m, above the grid's region (z <= 10 m).
  const Spec spec = spec_of(R"j({"model": "idm",
    "parameters": {"zeta": 7, "zeta_min": 5, "tau": {"min": 1.6, "max": 1.7}, "mu": "100/3", "alpha": 0.73, "beta": 1.67, "delta": 4},
    "dt": 0.1, "leader": {"type": "stationary"},
    "domain": {"v": {"min": -2, "max": 2}, "z": {"min": 5, "max": 11}},
    "initial": {"type": "equilibrium", "v": {"min": 0, "max": 1.7}}, "horizon": 60,
    "grid": {"v": {"min": -2, "max": 2}, "z": {"min": 5, "max": 10}, "cells": 16, "depth": 6},
    "principles": {"minimum-jam-spacing": {"premises": ["minimum-jam-spacing"]}}})j");
  const CertifyProblem problem = certify_problems(spec).front();
  const AllTimeResult r = certify_all_time(problem, *spec.initial, spec.leader, all_time_options(spec));
  REQUIRE(r.verdict == Verdict::certified);
  REQUIRE(r.grid);
  CHECK(check_all_time(problem, *spec.initial, r).valid);
  InitialSet more = *spec.initial;
  more.v.hi = Rational(18, 10);  // 7 + 1.6 * 1.8 = 9.88 m would still fit
  const check::CheckOutcome out = check_all_time(problem, more, r);
  CHECK_FALSE(out.valid);
  CHECK(out.failure.find("do not lie in the region") != std::string::npos);
}

TEST_CASE("Treiber's start over an (alpha, beta) box: the IDM's desired gap outside an energy core holds the approach, checked") {
  const Spec spec = spec_of(R"j({"model": "idm",
    "parameters": {"zeta": 7, "zeta_min": 5, "tau": 1.6, "mu": "100/3", "delta": 4,
                   "alpha": {"min": 0.73, "max": 0.735}, "beta": {"min": 1.67, "max": 1.675}},
    "dt": 0.001, "leader": {"type": "stationary"},
    "domain": {"v": {"min": 0, "max": "100/3"}, "z": {"min": 0, "max": 2600}},
    "initial": {"type": "box", "v": 0, "z": 2500}, "horizon": 125,
    "principles": {"minimum-jam-spacing": {}}})j");
  const CertifyProblem problem = certify_problems(spec).front();
  AllTimeOptions o = all_time_options(spec);
  o.invariant_seconds = 0;
  CertifyBudget budget;
  budget.time_limit = 0;  // the verdict from the budgets alone
  budget.record_cover = true;
  const AllTimeResult r = certify_all_time(problem, *spec.initial, spec.leader, o, budget);
  const std::string last_note = r.notes.empty() ? std::string() : r.notes.back();
  INFO(last_note);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "inductive invariant");
  REQUIRE(r.core);
  REQUIRE(r.templates.size() == 1);
  REQUIRE(r.templates[0].kind == Template::desired_gap);
  // Hand-derived: on T's edge the IDM brakes at alpha (1/k^2 - 1) or more,
  // enough in continuous time where 1/k - k >= sqrt(beta / alpha), at every
  // (alpha, beta) of the box.
  const Rational k = r.templates[0].k;
  const Rational gap_rate = Rational(1) / k - k;
  CHECK(Rational(0) < gap_rate);
  CHECK(Rational(1675, 1000) / Rational(73, 100) <= gap_rate * gap_rate);
  const check::CheckOutcome ok = check_all_time(problem, *spec.initial, r);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // Tampered certificates: the core's entry rewritten.
  std::vector<CertifyResult> one_step(1);
  one_step[0].verdict = Verdict::inconclusive;
  std::vector<AllTimeReport> all_time(1);
  all_time[0].result = r;
  const nlohmann::json written = certificate_to_json("test", {problem}, one_step, *spec.initial, all_time);
  auto tampered = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json j = written;
    change(j["principles"][0]["all_time"]["invariant"]["core"]);
    const CertificateFile c = parse_certificate(parse_exact_json(j.dump(), "certificate.json"));
    REQUIRE(c.claims.size() == 1);
    return check::check_claim(c.claims[0]);
  };
  // A core box that cuts its level set short leaves states no question covers.
  const check::CheckOutcome cut = tampered([](nlohmann::json& core) { core["v"] = {{"min", "-1"}, {"max", "1"}}; });
  CHECK_FALSE(cut.valid);
  CHECK(cut.failure.find("v range") != std::string::npos);
  // A higher level is another set (its box widened to hold it): its
  // questions are not the ones proved.
  const check::CheckOutcome higher = tampered([](nlohmann::json& core) {
    core["level_set"]["level"] = "9";
    core["v"] = {{"min", "-4"}, {"max", "4"}};
    core["z"] = {{"min", "5.4"}, {"max", "16"}};
  });
  CHECK_FALSE(higher.valid);
  CHECK(higher.failure.find("core-") != std::string::npos);
  // Independently, in doubles: from the start, at the box's corners and
  // middle, every state for 150 s lies in T or in O, and z > zeta'.
  const double kd = to_nearest_double(k), level = to_nearest_double(r.core->level_set.level);
  const double tilt = to_nearest_double(r.core->level_set.tilt);
  bool turned = false;
  for (double alpha : {0.73, 0.7325, 0.735})
    for (double beta : {1.67, 1.6725, 1.675}) {
      ParameterSet ps = problem.parameters;
      ps.set(ParameterId::alpha, rational_from_double(alpha));
      ps.set(ParameterId::beta, rational_from_double(beta));
      const Params<double> p = lift_params<double>(ps);
      State<double> s{0.0, 2500.0, 0.0};
      for (int step = 0; step < 150000; ++step) {
        const double g = s.z - 5, s0 = 2;
        const double desired = s0 + 1.6 * s.v + s.v * s.v / (2 * std::sqrt(alpha * beta));
        const bool in_t = s.v >= 0 && g >= kd * desired * (1 - 1e-9);
        const double energy = s.v * s.v / (2 * alpha) + g + s0 * s0 / g - tilt * s.v * (g - s0) / (g + s0);
        const bool in_o = g > 0 && energy <= level * (1 + 1e-9) && to_nearest_double(r.core->v.lo) <= s.v &&
                          s.v <= to_nearest_double(r.core->v.hi);
        REQUIRE((in_t || in_o));
        turned = turned || s.v < 0;
        const Update<double> u = evaluate(ModelId::idm, p, s, 0.001, 0.0);
        REQUIRE(certainly(u.defined));
        s = Transition<double>{s, 0.001, u.v_next, 0.0}.next_state();
        REQUIRE(s.z > 5);
      }
    }
  CHECK(turned);  // the spiral through v < 0 is in O, not in T
}
