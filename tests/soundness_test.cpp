// Soundness: every input the spec lets range ranges in every method, an
// initial set is proved inside the invariant, and "certified for all time"
// means one thing. Each of the first cases is a finding that gave a wrong
// verdict (or a certificate the checker wrongly accepted); the last is a
// randomized adversary that simulates admissible input sequences exactly
// and contradicts any false verdict.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <string>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/grid.hpp"
#include "cfcert/engine/replay.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"
#include "certificates.hpp"

using namespace cfcert;
using namespace cfcert::certificates;

namespace {

Spec spec_of(const std::string& text) { return parse_spec(parse_exact_json(text, "test spec")); }

const CertifyProblem& problem_of(const Made& m, PrincipleId id) {
  for (const auto& p : m.problems)
    if (p.principle == id) return p;
  throw std::logic_error("principle not in spec");
}
const AllTimeResult& all_time_of(const Made& m, PrincipleId id) {
  for (std::size_t i = 0; i < m.problems.size(); ++i)
    if (m.problems[i].principle == id) return m.all_time.at(i).result;
  throw std::logic_error("principle not in spec");
}
check::PrincipleClaim claim_of(const Made& m, PrincipleId id) {
  for (const auto& c : m.certificate.claims)
    if (c.problem.principle == id) return c;
  throw std::logic_error("no claim");
}

const char* krauss_from_20_200 = R"({"model": "krauss", "dt": 0.1, "leader": {"type": "stationary"},
  "initial": {"type": "box", "v": 20, "z": 200}, "principles": {"bounded-deceleration": {}}})";

}  // namespace

TEST_CASE("Finding 1: Krauss braking with one step of dawdling breaks bounded deceleration; the trace names its sequence") {
  const Made m = make(spec_of(krauss_from_20_200), "krauss-dawdle");
  const AllTimeResult& r = all_time_of(m, PrincipleId::bounded_deceleration);
  REQUIRE(r.verdict == Verdict::violated);
  REQUIRE(r.violation);
  const TraceViolation& v = *r.violation;
  // No dawdling but at step 15, where eta = 1 (inside the spec's [0, 1]).
  CHECK(v.step == 15);
  CHECK(v.setup.dawdle == Rational(0));
  REQUIRE(v.setup.dawdle_changes.size() == 2);
  CHECK(v.setup.dawdle_changes[0].step == 15);
  CHECK(v.setup.dawdle_changes[0].dawdle == Rational(1));
  CHECK(dawdle_at(v.setup, 14) == Rational(0));
  CHECK(dawdle_at(v.setup, 15) == Rational(1));
  CHECK(dawdle_at(v.setup, 16) == Rational(0));
  // Replayed as the report gives it.
  TraceReplay replay{v.setup, PrincipleId::bounded_deceleration, {}, v.obligation, v.step};
  const TraceReplayOutcome out = replay_trace_violation(replay);
  CHECK_MESSAGE(out.confirmed, out.why);
  // Independently, in exact rationals: v(16) - (v(15) - e beta) < 0.
  SimulationSetup s = v.setup;
  s.duration = Rational(17, 10);
  std::vector<Bounds> speeds;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& row) { speeds.push_back(row.v); };
  simulate(s, Arithmetic::exact, cb);
  REQUIRE(speeds.size() >= 17);
  const double beta = 1.67, e = 0.1;
  CHECK(speeds[16].hi - (speeds[15].lo - e * beta) < -0.01);
}

TEST_CASE("Finding 1: a lead-in proved for one dawdling sequence is rejected for a dawdle range") {
  // With dawdling fixed at 0 the trace into a grid invariant is a proof...
  Spec fixed = spec_of(krauss_from_20_200);
  fixed.domain[Var::dawdle] = {Rational(0), Rational(0)};
  const Made m = make(fixed, "krauss-no-dawdle");
  const AllTimeResult& r = all_time_of(m, PrincipleId::bounded_deceleration);
  REQUIRE(r.verdict == Verdict::certified);
  REQUIRE(r.method == "trace into a grid invariant");
  check::PrincipleClaim claim = claim_of(m, PrincipleId::bounded_deceleration);
  REQUIRE(check::check_claim(claim).valid);
  // ... and no proof where the spec lets eta range over [0, 1], in any arithmetic.
  const Spec ranging = spec_of(krauss_from_20_200);
  claim.problem = certify_problems(ranging).at(0);
  claim.one_step.reset();
  for (TraceArithmetic a : {TraceArithmetic::interval, TraceArithmetic::qr, TraceArithmetic::exact}) {
    INFO(to_string(a));
    claim.all_time->grid->lead_in->arithmetic = a;
    CHECK_FALSE(check::check_claim(claim).valid);
  }
}

TEST_CASE("Finding 2: an initial set of premises must be proved inside the invariant") {
  const std::string proof = std::string(CFCERT_SPECS_DIR) + "/../proofs/bda-newell-beta-threshold/spec.json";
  const Made m = make(read_spec_file(proof), "beta-threshold");
  check::PrincipleClaim claim = claim_of(m, PrincipleId::comfort_jam_spacing);
  REQUIRE(check::check_claim(claim).valid);
  REQUIRE(claim.all_time->templates.size() == 1);
  // The same invariant claimed from every premise state, its "initial" question dropped.
  claim.all_time->initial = InitialSet{};
  claim.all_time->initial.kind = InitialKind::premises;
  auto& qs = claim.all_time->questions;
  qs.erase(std::remove_if(qs.begin(), qs.end(), [](const check::QuestionProof& q) { return q.role == "initial"; }), qs.end());
  CHECK_FALSE(check::check_claim(claim).valid);
  // The questions to prove still hold "initial", with the premises assumed.
  const auto questions = invariant_questions(claim.problem, claim.all_time->initial, claim.all_time->premises,
                                             claim.all_time->templates);
  REQUIRE(questions.size() == 3);
  CHECK(std::string(questions[0].role) == "initial");
  CHECK(questions[0].problem.initial_premises == claim.problem.premises);
  // And the claim is false: from the premise states there is a collision.
  Spec premises = read_spec_file(proof);
  premises.initial = InitialSet{};
  const Made p = make(premises, "beta-threshold-premises");
  CHECK(all_time_of(p, PrincipleId::comfort_jam_spacing).verdict == Verdict::violated);
}

TEST_CASE("Finding 3: a trace never dawdles outside the spec's dawdle range") {
  const Made m = make(spec_of(R"({"model": "krauss", "parameters": {"sigma": 1}, "dt": 0.1,
    "leader": {"type": "stationary"}, "domain": {"dawdle": 1}, "initial": {"type": "box", "v": 5, "z": 200},
    "principles": {"bounded-acceleration": {}}})"),
                      "krauss-dawdle-1");
  const AllTimeResult& r = all_time_of(m, PrincipleId::bounded_acceleration);
  CHECK(r.verdict != Verdict::violated);
  // With eta = 1 the follower never speeds up: v(t+e) <= v(t) at every step.
  SimulationSetup s;
  s.model = ModelId::krauss;
  s.parameters = m.spec.parameters;
  s.dt = Rational(1, 10);
  s.duration = Rational(60);
  s.v0 = Rational(5);
  s.z0 = Rational(200);
  s.dawdle = Rational(1);
  double previous = 1e9;
  bool increased = false;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& row) {
    increased = increased || row.v.lo > previous;
    previous = row.v.hi;
  };
  simulate(s, Arithmetic::exact, cb);
  CHECK_FALSE(increased);
}

TEST_CASE("Finding 4: a grid region short of the domain certifies no initial set of premises") {
  const Made m = make(read_spec_file(spec_path("idm-stop-grid.json")), "idm-stop-grid");
  const CertifyProblem& p = problem_of(m, PrincipleId::minimum_jam_spacing);
  GridTarget premises;
  premises.kind = GridTarget::premises;
  GridOptions o;
  o.cells = 8;
  o.max_depth = 3;
  const GridResult narrow = grid_invariant(p, {Rational(-1), Rational(1)}, {Rational(6), Rational(9)}, premises, o);
  CHECK(narrow.verdict != Verdict::certified);
  CHECK(narrow.note.find("does not lie in the grid's region") != std::string::npos);
}

TEST_CASE("Finding 5: an invariant is inductive only where the update is defined on all of it") {
  // The IDM divides by z - zeta': on {z >= zeta'} it is undefined at z = zeta'.
  Spec spec = read_spec_file(spec_path("idm-stop-grid.json"));
  CertifyProblem base;
  for (const auto& p : certify_problems(spec))
    if (p.principle == PrincipleId::minimum_jam_spacing) base = p;
  REQUIRE(base.principle == PrincipleId::minimum_jam_spacing);
  InitialSet initial = *spec.initial;
  const auto questions = invariant_questions(base, initial, {PrincipleId::minimum_jam_spacing}, {});
  const CertifyProblem& inductive = questions.at(1).problem;
  REQUIRE(std::string(questions.at(1).role) == "inductive");
  const auto names = obligation_names(inductive);
  REQUIRE_FALSE(names.empty());
  CHECK(names[0] == "defined");
  // At (v, z) = (0, zeta') the obligation fails, confirmed exactly.
  Point at;
  for (int i = 0; i < var_count; ++i) at[i] = inductive.domain[i].lo;
  at[static_cast<int>(Var::v)] = Rational(0);
  at[static_cast<int>(Var::z)] = Rational(5);
  const PointCheck c = check_point(inductive, "defined", at);
  CHECK(c.violated());
  CHECK(certainly_not(c.defined));
  // So the engine proves no invariant there.
  CertifyBudget budget;
  budget.threads = 1;
  CHECK(certify(inductive, budget).verdict == Verdict::violated);
}

TEST_CASE("Adversary: no certified verdict of a disturbed or bounded-leader spec is contradicted, every violation replays") {
  std::mt19937_64 rng(20261215);
  auto pick = [&](std::initializer_list<const char*> xs) { return *(xs.begin() + rng() % xs.size()); };
  auto unit = [&](int n) { return Rational(static_cast<int>(rng() % (n + 1)), n); };
  int certified = 0, violated = 0, specs = 0;
  for (int trial = 0; trial < 14; ++trial) {
    const bool krauss = trial % 2 == 0;
    const std::string leader = krauss ? pick({R"({"type": "stationary"})", R"({"type": "constant", "speed": 10})",
                                              R"({"type": "braking", "speed": 12, "decel": 2})"})
                                      : R"({"type": "bounded", "max_speed": 12, "max_decel": 3})";
    const std::string model = krauss ? "krauss" : pick({"ba-newell", "gipps-simplified", "idm"});
    const Rational d_lo = unit(4), d_hi = d_lo + (Rational(1) - d_lo) * unit(2);
    const std::string dawdle = krauss ? R"(, "domain": {"dawdle": {"min": ")" + to_exact_string(d_lo) + R"(", "max": ")" +
                                            to_exact_string(d_hi) + "\"}}"
                                      : "";
    const std::string v = pick({"0", "3", "8"}), z = pick({"40", "80", "150"});
    const std::string text = R"({"model": ")" + model + R"(", "dt": )" + pick({"0.1", "0.2"}) + R"(, "leader": )" + leader +
                             dawdle + R"(, "initial": {"type": "box", "v": )" + v + R"(, "z": )" + z +
                             (leader.find("stationary") != std::string::npos ? ""
                              : leader.find("braking") != std::string::npos ? R"(, "v_leader": 12)"
                                                                             : R"(, "v_leader": 10)") +
                             R"(}, "horizon": 30, "principles": {"comfort-jam-spacing": {}, "forward-travel": {},
                             "bounded-deceleration": {}, "bounded-acceleration": {}}})";
    INFO(text);
    Spec spec = spec_of(text);
    ++specs;
    const auto problems = certify_problems(spec);
    AllTimeOptions options = all_time_options(spec);
    options.invariant_seconds = 2;
    options.exact_seconds = 2;
    CertifyBudget budget;
    budget.max_boxes = 4000;
    budget.threads = 1;
    TraceCache cache;
    options.cache = &cache;
    for (const auto& p : problems) {
      INFO(principle_info(p.principle).name);
      const AllTimeResult r = certify_all_time(p, *spec.initial, spec.leader, options, budget);
      if (r.verdict == Verdict::violated) {
        ++violated;
        REQUIRE(r.violation);
        const TraceViolation& tv = *r.violation;
        // Its inputs lie in the spec's ranges.
        const Range& dr = p.domain[static_cast<int>(Var::dawdle)];
        for (std::uint64_t k = 0; k <= tv.step && krauss; ++k) {
          const Rational d = dawdle_at(tv.setup, k);
          CHECK_FALSE((d < dr.lo || dr.hi < d));
        }
        TraceReplay replay{tv.setup, p.principle, p.options, tv.obligation, tv.step};
        const TraceReplayOutcome out = replay_trace_violation(replay);
        CHECK_MESSAGE(out.confirmed, out.why);
      }
      if (r.verdict != Verdict::certified) continue;
      ++certified;
      // Random admissible inputs: dawdling drawn per step in its range
      // (changing every few steps), a leader of the class, simulated in
      // exact rationals; no transition may certainly break the principle.
      for (int run = 0; run < 4; ++run) {
        SimulationSetup s;
        s.model = spec.model;
        s.parameters = spec.parameters;
        s.dt = spec.dt->lo;
        s.duration = Rational(20);
        s.v0 = spec.initial->v.lo;
        s.z0 = spec.initial->z.lo;
        s.leader = spec.leader;
        if (spec.initial->v_leader) s.leader.speed = spec.initial->v_leader->lo;
        if (spec.leader.kind == LeaderKind::bounded) {
          s.leader.kind = LeaderKind::braking;
          s.leader.decel = Rational(3) * unit(3) + Rational(1, 10);
        }
        if (krauss) {
          const Range& dr = p.domain[static_cast<int>(Var::dawdle)];
          s.dawdle = dr.lo + (dr.hi - dr.lo) * unit(4);
          for (std::uint64_t k = 1; k < 200; k += 1 + rng() % 7)
            s.dawdle_changes.push_back({k, dr.lo + (dr.hi - dr.lo) * unit(4)});
        }
        std::vector<TraceRow> rows;
        SimulationCallbacks cb;
        cb.row = [&](const TraceRow& row) { rows.push_back(row); };
        simulate(s, Arithmetic::exact, cb);
        const Params<Interval> params = lift_params<Interval>(s.parameters);
        const Interval e = num::lift<Interval>(s.dt);
        for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
          if (rows[k].final_row) break;
          const State<Interval> now{Interval(rows[k].v.lo, rows[k].v.hi), Interval(rows[k].z.lo, rows[k].z.hi),
                                    Interval(rows[k].v_leader.lo, rows[k].v_leader.hi)};
          const Update<Interval> u = evaluate(s.model, params, now, e, num::lift<Interval>(dawdle_at(s, k)));
          CHECK_FALSE(certainly_not(u.defined));
          const Transition<Interval> t{now, e, u.v_next,
                                       Interval(rows[k + 1].v_leader.lo, rows[k + 1].v_leader.hi)};
          for (const auto& o : obligations(p.principle, params, t, p.options)) {
            if (o.definedness) continue;
            Tri premises(true);
            for (const auto& c : o.premises) premises = premises & c.holds();
            CHECK_FALSE((certainly(premises) && certainly_not(o.conclusion.holds())));
          }
        }
      }
    }
  }
  MESSAGE(specs << " specs: " << certified << " certified, " << violated << " violated verdicts");
  CHECK(certified > 0);
  CHECK(violated > 0);
}

TEST_CASE("Review: initial states where the model is undefined are not inside an invariant they break") {
  // Every initial state has z <= 1 < zeta, where simplified Gipps takes the
  // square root of a negative number.
  const Made m = make(spec_of(R"({"model": "gipps-simplified", "dt": 0.1, "leader": {"type": "stationary"},
    "initial": {"type": "box", "v": {"min": 0, "max": 1}, "z": {"min": 0, "max": 1}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing", "forward-travel"]}}})"),
                      "gipps-undefined-start");
  const AllTimeResult& r = all_time_of(m, PrincipleId::comfort_jam_spacing);
  CHECK(r.verdict != Verdict::certified);
  // Nor does a cover that calls the initial box undefined prove it inside I.
  const CertifyProblem& p = problem_of(m, PrincipleId::comfort_jam_spacing);
  const auto questions = invariant_questions(p, *m.spec.initial, p.premises, {});
  REQUIRE(std::string(questions.at(0).role) == "initial");
  check::QuestionProof proof{"initial", {}};
  for (const auto& name : obligation_names(questions[0].problem))
    proof.obligations.push_back({name, Cover{CoverNode{CoverNode::undefined, -1, Rational(0)}}});
  CHECK_FALSE(check::check_question(questions[0].problem, proof).valid);
}

TEST_CASE("Review: a definedness obligation is not proved by calling its box undefined") {
  const Made m = make(spec_of(R"({"model": "idm", "dt": 0.1, "leader": {"type": "stationary"},
    "domain": {"v": {"min": 0, "max": 1}, "z": {"min": 1, "max": 4}}, "principles": {"well-defined": {}}})"),
                      "idm-undefined");
  const CertifyProblem& p = problem_of(m, PrincipleId::well_defined);
  CHECK(m.results.at(0).verdict == Verdict::violated);
  const check::QuestionProof proof{"one_step", {{"defined", Cover{CoverNode{CoverNode::undefined, -1, Rational(0)}}}}};
  const check::CheckOutcome out = check::check_question(p, proof);
  CHECK_FALSE(out.valid);
  CHECK(out.failure.find("the obligation is that the model is defined") != std::string::npos);
}
