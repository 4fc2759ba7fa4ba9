// Grid invariants (engine/grid, check/grid_checker): what W claims is
// tested against brute-force simulation from its cells, the checker
// against tampered partitions, and the engine against a model that is
// known to violate the principle.
#include <doctest/doctest.h>

#include <random>
#include <sstream>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/grid.hpp"
#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {

constexpr int vi(Var x) { return static_cast<int>(x); }

CertifyProblem problem_of(const char* model, PrincipleId principle, const Rational& dt) {
  Spec spec = default_spec(model);
  if (std::string(model) == "idm" || std::string(model) == "idm-2013") spec.parameters.set(ParameterId::mu, Rational(100, 3));
  for (auto p : certify_problems(spec))
    if (p.principle == principle) {
      p.domain[vi(Var::e)] = {dt, dt};
      return p;
    }
  throw std::logic_error("no such principle");
}

GridTarget box_target(const Rational& v0, const Rational& v1, const Rational& z0, const Rational& z1) {
  GridTarget t;
  t.kind = GridTarget::box;
  t.v = {v0, v1};
  t.z = {z0, z1};
  return t;
}

// A bundled spec's problem for one principle.
CertifyProblem problem_in(const Spec& spec, PrincipleId id) {
  for (const auto& x : certify_problems(spec))
    if (x.principle == id) return x;
  FAIL("no problem for " << principle_info(id).name);
  return {};
}
Spec bundled(const char* name) { return read_spec_file(std::string(CFCERT_SPECS_DIR) + "/" + name); }

// A bundled spec's principle, certified for all time by a grid invariant
// over the spec's region.
AllTimeResult certified_by_grid(const Spec& spec, const CertifyProblem& p) {
  AllTimeResult r = certify_all_time(p, *spec.initial, spec.leader, all_time_options(spec));
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "grid invariant");
  REQUIRE(r.grid);
  return r;
}

check::GridProof proof_of(const GridResult& g) {
  check::GridProof p;
  p.v = g.v, p.z = g.z;
  p.origin_v = rational_from_double(g.origin_v), p.origin_z = rational_from_double(g.origin_z);
  p.width_v = rational_from_double(g.width_v), p.width_z = rational_from_double(g.width_z);
  p.cells_v = g.cells_v, p.cells_z = g.cells_z;
  p.tree = g.tree;
  if (g.leader_axis)
    p.leader_axis = check::GridProof::LeaderAxis{*g.leader, rational_from_double(g.origin_l), rational_from_double(g.width_l),
                                                 g.cells_l};
  else
    p.leader = g.leader;
  return p;
}

InitialSet initial_box(const GridTarget& t) {
  InitialSet i;
  i.kind = InitialKind::box;
  i.v = t.v, i.z = t.z;
  return i;
}

// The IDM near its stop (0, 7 m): z >= zeta' = 5 m has a 2 m margin there.
struct IdmStop {
  CertifyProblem problem = problem_of("idm", PrincipleId::minimum_jam_spacing, Rational(1, 100));
  Range v{Rational(-2), Rational(2)}, z{Rational(5), Rational(11)};  // the coarsest grid starts at v = -2
  GridTarget target = box_target(Rational(-1), Rational(1), Rational(6), Rational(9));
};

}  // namespace

TEST_CASE("the IDM keeps minimum jam spacing from a box around its stop: W, and simulation from inside W") {
  const IdmStop c;
  const GridResult g = grid_invariant(c.problem, c.v, c.z, c.target);
  REQUIRE(g.verdict == Verdict::certified);
  REQUIRE(g.invariant.size() == g.invariant_steps.size());
  CHECK(g.invariant.size() > 100);
  CHECK(g.leaves < g.uniform_leaves);  // refined where needed, not everywhere
  // Independently: double runs from random points of W keep z >= zeta',
  // and after each cell's K steps the state lies in W again (up to a
  // rounding margin: the runs are in doubles, W's claim is about reals).
  const Params<double> p = lift_params<double>(c.problem.parameters);
  auto in_w = [&](double v, double z) {
    for (const GridCell& w : g.invariant)
      if (w.v_lo - 1e-9 <= v && v <= w.v_hi + 1e-9 && w.z_lo - 1e-9 <= z && z <= w.z_hi + 1e-9) return true;
    return false;
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 200; ++k) {
    const std::size_t i = rng() % g.invariant.size();
    const GridCell& cell = g.invariant[i];
    State<double> s{cell.v_lo + unit(rng) * (cell.v_hi - cell.v_lo), cell.z_lo + unit(rng) * (cell.z_hi - cell.z_lo), 0};
    for (std::uint32_t step = 0; step < g.invariant_steps[i]; ++step) {
      const Update<double> u = evaluate(ModelId::idm, p, s, 0.01, 0.0);
      REQUIRE(certainly(u.defined));
      s = Transition<double>{s, 0.01, u.v_next, 0.0}.next_state();
      REQUIRE(s.z >= 5);
    }
    CHECK_MESSAGE(in_w(s.v, s.z), "left W: v = " << s.v << ", z = " << s.z);
    for (int step = 0; step < 3000; ++step) {
      const Update<double> u = evaluate(ModelId::idm, p, s, 0.01, 0.0);
      s = Transition<double>{s, 0.01, u.v_next, 0.0}.next_state();
      REQUIRE(s.z >= 5);
    }
  }
}

TEST_CASE("the grid checker accepts W and rejects tampered partitions") {
  const IdmStop c;
  const GridResult g = grid_invariant(c.problem, c.v, c.z, c.target);
  REQUIRE(g.verdict == Verdict::certified);
  const InitialSet initial = initial_box(c.target);
  const check::GridProof good = proof_of(g);
  const check::CheckOutcome ok = check::check_grid(c.problem, initial, good);
  REQUIRE_MESSAGE(ok.valid, ok.failure);
  CHECK(ok.leaves == g.invariant.size());

  std::vector<std::string> tokens;
  {
    std::istringstream in(good.tree);
    std::string t;
    while (in >> t) tokens.push_back(t);
  }
  auto with_tree = [&](const std::vector<std::string>& t) {
    check::GridProof p = good;
    p.tree.clear();
    for (const auto& x : t) p.tree += (p.tree.empty() ? "" : " ") + x;
    return check::check_grid(c.problem, initial, p);
  };
  SUBCASE("a cell outside W claimed to be in it") {
    // Each "o" leaf in turn until one is rejected: some may truly be
    // invariant yet left out, but not all of those next to the crash.
    int rejected = 0, tried = 0;
    for (std::size_t i = 0; i < tokens.size() && tried < 40; ++i)
      if (tokens[i] == "o") {
        auto t = tokens;
        t[i] = "50";
        ++tried;
        rejected += !with_tree(t).valid;
      }
    CHECK(rejected > 0);
  }
  SUBCASE("every step count cut to 1") {
    auto t = tokens;
    for (auto& x : t)
      if (x != "s" && x != "o") x = "1";
    const auto r = with_tree(t);
    CHECK_FALSE(r.valid);
    CHECK(r.failure.find("not in W") != std::string::npos);
  }
  SUBCASE("a cut tree, an extra entry, a bad token") {
    auto t = tokens;
    t.pop_back();
    CHECK(with_tree(t).failure == "the tree ends early");
    t = tokens;
    t.push_back("o");
    CHECK(with_tree(t).failure.find("past its end") != std::string::npos);
    t = tokens;
    t[0] = "x";
    CHECK(with_tree(t).failure.find("not s, o or a step count") != std::string::npos);
  }
  SUBCASE("the region, the grid and the initial set") {
    check::GridProof p = good;
    p.v.lo = Rational(-3);
    CHECK(check::check_grid(c.problem, initial, p).failure == "the coarsest grid does not cover the region in v");
    p = good;
    p.width_v = rational_from_double(0.1);  // a double, but its multiples are not
    p.cells_v = 64;
    CHECK(check::check_grid(c.problem, initial, p).failure.find("not exact doubles") != std::string::npos);
    p = good;
    p.origin_v = Rational(1, 3);
    CHECK(check::check_grid(c.problem, initial, p).failure == "the grid's origin and width in v must be doubles");
    InitialSet wider = initial;
    wider.z.lo = Rational(5);  // states at z = zeta' moving toward the leader
    CHECK_FALSE(check::check_grid(c.problem, wider, good).valid);
    CHECK(check::check_grid(c.problem, wider, good).failure.find("not in W") != std::string::npos);
  }
  SUBCASE("another principle, parameter or step") {
    CertifyProblem q = c.problem;
    q.parameters.set(ParameterId::zeta_min, Rational(69, 10));  // z >= 6.9 m: W reaches below it
    CHECK_FALSE(check::check_grid(q, initial, good).valid);
    q = c.problem;
    q.domain[vi(Var::e)] = {Rational(0), Rational(1, 100)};
    CHECK(check::check_grid(q, initial, good).failure == "the step e is not bounded away from 0");
  }
}

TEST_CASE("a grid never certifies BDA-Newell's comfort jam spacing from the equilibrium line") {
  // BDA-Newell collides from (30, 55) (the paper's Section 3.3); at dt = 0.1
  // s the grid runs quickly and must stay inconclusive.
  const CertifyProblem p = problem_of("bda-newell", PrincipleId::comfort_jam_spacing, Rational(1, 10));
  GridTarget t;
  t.kind = GridTarget::equilibrium;
  t.v = {Rational(0), Rational(30)};
  GridOptions o;
  o.max_leaves = 20000;
  const GridResult g = grid_invariant(p, t, o);
  CHECK(g.verdict == Verdict::inconclusive);
  CHECK_FALSE(g.uncovered.empty());
  CHECK(g.bad > 0);  // cells wholly below zeta break the principle at once
  for (const GridCell& w : g.invariant) CHECK_FALSE((w.v_lo <= 30 && 30 <= w.v_hi && w.z_lo <= 55 && 55 <= w.z_hi));
}

TEST_CASE("grid edge cases: e reaching 0, a target outside the region, questions it does not answer") {
  const IdmStop c;
  CertifyProblem p = c.problem;
  p.domain[vi(Var::e)] = {Rational(0), Rational(1, 100)};
  GridResult g = grid_invariant(p, c.v, c.z, c.target);
  CHECK(g.verdict == Verdict::inconclusive);
  CHECK(g.note == "the step e must be bounded away from 0 to grid");
  g = grid_invariant(c.problem, c.v, c.z, box_target(Rational(0), Rational(3), Rational(7), Rational(8)));
  CHECK(g.verdict == Verdict::inconclusive);
  CHECK(g.note == "the target does not lie in the grid's region");
  p = c.problem;
  p.question = Question::invariance;
  CHECK_THROWS_AS(grid_invariant(p, c.v, c.z, c.target), std::invalid_argument);
  CHECK_THROWS_AS(grid_invariant(c.problem, {Rational(1), Rational(1)}, c.z, c.target), std::invalid_argument);
}

TEST_CASE("the IDM from rest 2500 m behind a stopped car (Treiber's Figure 2): a proved trace into a grid invariant, checked") {
  const Spec spec = bundled("idm-all-time.json");
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  AllTimeOptions o = all_time_options(spec);
  o.invariant_seconds = 0;
  const AllTimeResult r = certify_all_time(p, *spec.initial, spec.leader, o);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "trace into a grid invariant");
  REQUIRE(r.lead_in);
  REQUIRE(r.grid);
  CHECK(r.lead_in->steps == 125000);  // the horizon, 125 s
  // Boxes wrap round the spiral into the stop: the trace is kept by QR.
  CHECK(r.lead_in->arithmetic == TraceArithmetic::qr);
  // The trace's end is near the stop (0, 7 m), inside the gridded region.
  CHECK(std::abs(r.lead_in->v_end.mid()) < 0.01);
  CHECK(std::abs(r.lead_in->z_end.mid() - 7) < 0.01);
  check::GridProof proof = proof_of(*r.grid);
  proof.lead_in = r.lead_in;
  const check::CheckOutcome ok = check::check_grid(p, *spec.initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A trace cut short ends outside W; one from elsewhere is not the claim's.
  proof.lead_in->steps = 100000;
  CHECK(check::check_grid(p, *spec.initial, proof).failure.find("not inside W") != std::string::npos);
  proof.lead_in = r.lead_in;
  proof.lead_in->z0 = Rational(2501);
  CHECK(check::check_grid(p, *spec.initial, proof).failure == "the lead-in trace must start at the initial set's one state");
  // The same trace claimed in plain boxes: they cannot prove it.
  proof.lead_in = r.lead_in;
  proof.lead_in->arithmetic = TraceArithmetic::interval;
  const check::CheckOutcome boxes = check::check_grid(p, *spec.initial, proof);
  CHECK_FALSE(boxes.valid);
  CHECK(boxes.failure.find("the lead-in trace, step ") != std::string::npos);
}

TEST_CASE("the IDM from a stretch of its equilibrium line behind a stopped car: tubes of trajectories into a grid, checked") {
  Spec spec = bundled("idm-line-all-time.json");
  spec.initial->v = {Rational(20), Rational(22)};  // a stretch of the line keeps the test short
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  AllTimeOptions o = all_time_options(spec);
  o.invariant_seconds = 0;
  o.tube_segments = 2;  // too wide: they are halved
  const AllTimeResult r = certify_all_time(p, *spec.initial, spec.leader, o);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "traces into a grid invariant");
  REQUIRE(r.grid);
  REQUIRE(r.tubes.size() > 2);
  // Consecutive segments that are the initial set, each ending near the stop.
  CHECK(r.tubes.front().v0 == Rational(20));
  CHECK(*r.tubes.back().v0_to == Rational(22));
  for (std::size_t k = 0; k < r.tubes.size(); ++k) {
    const LeadIn& l = r.tubes[k];
    REQUIRE(l.v0_to);
    if (k) CHECK(l.v0 == *r.tubes[k - 1].v0_to);
    CHECK(l.z0 == Rational(7) + Rational(8, 5) * l.v0);
    CHECK(l.arithmetic == TraceArithmetic::qr);
    CHECK(std::abs(l.v_end.mid()) <= 0.125);
    CHECK(std::abs(l.z_end.mid() - 7) <= 0.25);
  }
  check::GridProof proof = proof_of(*r.grid);
  proof.lead_ins = r.tubes;
  const check::CheckOutcome ok = check::check_grid(p, *spec.initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A gap between segments, a line not reached to its end, a tube cut
  // short, one off the line, and a single lead-in beside the tubes.
  check::GridProof gap = proof;
  gap.lead_ins.erase(gap.lead_ins.begin() + 1);
  CHECK(check::check_grid(p, *spec.initial, gap).failure.find("not where the tube before it ends") != std::string::npos);
  check::GridProof short_line = proof;
  short_line.lead_ins.pop_back();
  CHECK(check::check_grid(p, *spec.initial, short_line).failure == "the tubes do not reach the end of the initial set");
  check::GridProof cut = proof;
  cut.lead_ins[0].steps /= 2;
  CHECK(check::check_grid(p, *spec.initial, cut).failure.find("not inside W") != std::string::npos);
  check::GridProof off = proof;
  off.lead_ins[0].z0 += Rational(1);
  CHECK(check::check_grid(p, *spec.initial, off).failure == "tube 0 does not start on the equilibrium line");
  check::GridProof both = proof;
  both.lead_in = r.tubes[0];
  CHECK_FALSE(check::check_grid(p, *spec.initial, both).valid);
  // The same tubes for a box initial set are not the claim's.
  InitialSet box;
  box.kind = InitialKind::box;
  box.v = {Rational(20), Rational(22)};
  box.z = {Rational(39), Rational(42, 1) + Rational(1, 5)};
  CHECK(check::check_grid(p, box, proof).failure == "tubes from the line need an equilibrium initial set");
  // Over a range of steps e in (0, 1 ms] the tubes, traced at one e, prove nothing.
  CertifyProblem ranged = p;
  ranged.domain[vi(Var::e)] = {Rational(0), Rational(1, 1000)};
  CHECK(certify_all_time(ranged, *spec.initial, spec.leader, o).method != "traces into a grid invariant");
}

TEST_CASE("the IDM from its whole equilibrium line, simulated in doubles: it keeps zeta' and mu, and travels backward") {
  // Independent of every enclosure: 101 starts on z = 7 + 1.6 v, v in
  // [0, 100/3], 60 s at 0.001 s, the IDM's formula written out again.
  const double a = 0.73, b = 1.67, mu = 100.0 / 3, s0 = 2, T = 1.6, e = 0.001;
  double least_z = 1e9, fastest = -1e9, slowest = 1e9;
  for (int i = 0; i <= 100; ++i) {
    double v = mu * i / 100, z = 7 + T * v;
    for (int k = 0; k < 60000; ++k) {
      const double gap = z - 5, desired = s0 + v * T + v * v / (2 * std::sqrt(a * b));
      v += e * a * (1 - std::pow(v / mu, 4) - (desired / gap) * (desired / gap));
      z -= e * v;
      least_z = std::min(least_z, z), fastest = std::max(fastest, v), slowest = std::min(slowest, v);
    }
  }
  CHECK(least_z > 5);
  CHECK(fastest <= mu);
  CHECK(slowest < 0);  // forward travel fails, as certify finds
}

TEST_CASE("IDM-2013's stop: undamped on the backward half of its spiral, so no cell of a grid around it is invariant") {
  // The acceleration's slope in v just below v = 0 at the stop (0, 7 m):
  // the IDM's damping -2 alpha T / s0, none for IDM-2013 (s* clamped at s0).
  auto slope = [](const char* model) {
    Spec spec = default_spec(model);
    spec.parameters.set(ParameterId::mu, Rational(100, 3));
    const Params<double> p = lift_params<double>(spec.parameters);
    auto accel = [&](double v) {
      const Update<double> u = evaluate(spec.model, p, State<double>{v, 7, 0}, 0.001, 0.0);
      return (u.v_next - v) / 0.001;
    };
    return (accel(-2e-4) - accel(-1e-4)) / -1e-4;
  };
  CHECK(slope("idm") == doctest::Approx(-2 * 0.73 * 1.6 / 2).epsilon(1e-3));
  CHECK(std::abs(slope("idm-2013")) < 1e-6);
  // The same grid around the stop: 167 cells of W for the IDM, none for IDM-2013.
  GridOptions o{16, 6, 4096, max_cell_steps, 0, 0};
  const GridTarget t = box_target(Rational(-1, 8), Rational(1, 8), Rational(27, 4), Rational(29, 4));
  const GridResult idm = grid_invariant(problem_of("idm", PrincipleId::minimum_jam_spacing, Rational(1, 1000)), {Rational(-1, 2), Rational(1, 2)},
                                        {Rational(13, 2), Rational(15, 2)}, t, o);
  CHECK(idm.verdict == Verdict::certified);
  CHECK(idm.invariant.size() == 167);
  const CertifyProblem p2013 = problem_of("idm-2013", PrincipleId::minimum_jam_spacing, Rational(1, 1000));
  const GridResult g2013 = grid_invariant(p2013, {Rational(-1, 2), Rational(1, 2)}, {Rational(13, 2), Rational(15, 2)}, t, o);
  CHECK(g2013.verdict == Verdict::inconclusive);
  CHECK(g2013.invariant.empty());
}

TEST_CASE("the IDM from rest 50 m behind a stopped car: boxes are lost round its spiral, QR proves it into a grid") {
  Spec spec = bundled("idm-all-time.json");
  InitialSet near;
  near.kind = InitialKind::box;
  near.v = {Rational(0), Rational(0)};
  near.z = {Rational(50), Rational(50)};
  spec.initial = near;
  spec.horizon = Rational(60);
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  AllTimeOptions o = all_time_options(spec);
  o.invariant_seconds = 0;
  const AllTimeResult r = certify_all_time(p, near, spec.leader, o);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.method == "trace into a grid invariant");
  REQUIRE(r.lead_in);
  CHECK(r.lead_in->arithmetic == TraceArithmetic::qr);
  CHECK(r.lead_in->steps == 60000);
  check::GridProof proof = proof_of(*r.grid);
  proof.lead_in = r.lead_in;
  const check::CheckOutcome ok = check::check_grid(p, near, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A changed model parameter: the lead-in no longer proves what is claimed.
  CertifyProblem other = p;
  other.parameters.set(ParameterId::zeta_min, Rational(69, 10));
  CHECK_FALSE(check::check_grid(other, near, proof).valid);
}

TEST_CASE("a constant leader keeps its speed: the grid holds it there, and certifies what its whole range cannot") {
  const Spec spec = bundled("idm-follow-grid.json");
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  const AllTimeResult r = certified_by_grid(spec, p);
  REQUIRE(r.grid->leader);
  CHECK(r.grid->leader->lo == Rational(20));
  CHECK(r.grid->leader->hi == Rational(20));
  // Brute force, by a hand-written IDM loop in doubles: from the initial
  // box's corners and middle, z > zeta' for 60 s, settling at 20 m/s.
  int below = 0;
  for (double v0 : {19.0, 20.0, 21.0})
    for (double z0 : {40.0, 41.5, 43.0}) {
      double v = v0, z = z0;
      const double e = 0.01, a = 0.73, mu = 100.0 / 3, s0 = 2, T = 1.6, b = 1.67, l = 5;
      for (int k = 0; k < 6000; ++k) {
        const double s_star = s0 + v * T + v * (v - 20) / (2 * std::sqrt(a * b));
        const double acc = a * (1 - std::pow(v / mu, 4) - std::pow(s_star / (z - l), 2));
        const double vn = v + e * acc;
        z += e * (20 - vn), v = vn;
        if (!(z > l)) ++below;
      }
      CHECK(std::abs(v - 20) < 0.5);
    }
  CHECK(below == 0);
  check::GridProof proof = proof_of(*r.grid);
  const check::CheckOutcome ok = check::check_grid(p, *spec.initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  SUBCASE("initial leader speeds outside the grid's range") {
    InitialSet wider = *spec.initial;
    wider.v_leader = Range{Rational(19), Rational(21)};
    CHECK(check::check_grid(p, wider, proof).failure.find("does not hold the speeds") != std::string::npos);
  }
  SUBCASE("the class's whole range instead: the cells are not proved") {
    check::GridProof whole = proof;
    whole.leader.reset();
    CHECK_FALSE(check::check_grid(p, *spec.initial, whole).valid);
  }
  SUBCASE("a bounded leader cannot be held to one speed") {
    CertifyProblem bounded = p;
    bounded.leader.kind = LeaderClass::bounded;
    bounded.leader.max_speed = Rational(100, 3);
    CHECK(check::check_grid(bounded, *spec.initial, proof).failure.find("only for constant and braking") != std::string::npos);
  }
  SUBCASE("the engine itself, over the class's whole range: not certified") {
    GridTarget t;
    t.kind = GridTarget::box;
    t.v = spec.initial->v, t.z = spec.initial->z;
    GridOptions o;
    o.cells = 16, o.max_depth = 6, o.max_leaves = 40000;
    CHECK(grid_invariant(p, t, o).verdict == Verdict::inconclusive);
  }
}

TEST_CASE("a lead-in behind a constant leader, checked: QR boxes stepped with the leader's speed, ending in W") {
  // W from specs/idm-follow-grid.json (the leader held at 20 m/s); a trace
  // from (15 m/s, 35 m) behind the same leader settles into it.
  const Spec spec = bundled("idm-follow-grid.json");
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  const AllTimeResult r = certified_by_grid(spec, p);
  InitialSet start;
  start.kind = InitialKind::box;
  start.v = {Rational(15), Rational(15)};
  start.z = {Rational(35), Rational(35)};
  start.v_leader = Range{Rational(20), Rational(20)};
  LeadIn lead;
  lead.v0 = Rational(15), lead.z0 = Rational(35), lead.v_leader0 = Rational(20);
  lead.e = Rational(1, 100);
  lead.steps = 6000;  // 60 s
  lead.arithmetic = TraceArithmetic::qr;
  check::GridProof proof = proof_of(*r.grid);
  proof.lead_in = lead;
  const check::CheckOutcome ok = check::check_grid(p, start, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // Too short to settle: it ends outside W.
  proof.lead_in->steps = 300;
  CHECK(check::check_grid(p, start, proof).failure.find("not inside W") != std::string::npos);
  // Behind a leader at 25 m/s the grid's 20 m/s does not hold the leader.
  InitialSet faster = start;
  faster.v_leader = Range{Rational(25), Rational(25)};
  proof.lead_in = lead;
  proof.lead_in->v_leader0 = Rational(25);
  CHECK(check::check_grid(p, faster, proof).failure.find("does not hold the speeds") != std::string::npos);
}

namespace {

// BA-Newell (e = 0.1 s) behind a moving leader: the leader's speed is the
// grid's third dimension.
CertifyProblem ba_newell_behind(LeaderClass kind, PrincipleId principle) {
  CertifyProblem p = problem_of("ba-newell", principle, Rational(1, 10));
  p.leader.kind = kind;
  p.domain[vi(Var::v_leader)] = {Rational(14), Rational(16)};
  if (kind == LeaderClass::bounded) {
    p.leader.max_speed = Rational(4);
    p.leader.max_accel = Rational(1, 2);
    p.leader.max_decel = Rational(1, 2);
    p.domain[vi(Var::v_leader)] = {Rational(0), Rational(4)};
    p.domain[vi(Var::v_leader_next)] = {Rational(0), Rational(4)};
  }
  return p;
}

// Double runs from random points of W's cells under random leaders of the
// class keep z >= least_z and, after each cell's K steps, lie in W again
// (up to a rounding margin).
void simulate_from_w(const CertifyProblem& pr, const GridResult& g, double least_z, unsigned seed) {
  const Params<double> p = lift_params<double>(pr.parameters);
  const double e = to_nearest_double(pr.domain[vi(Var::e)].lo);
  auto in_w = [&](double v, double z, double l) {
    for (const GridCell& w : g.invariant)
      if (w.v_lo - 1e-9 <= v && v <= w.v_hi + 1e-9 && w.z_lo - 1e-9 <= z && z <= w.z_hi + 1e-9 && w.l_lo - 1e-9 <= l &&
          l <= w.l_hi + 1e-9)
        return true;
    return false;
  };
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 300; ++k) {
    const std::size_t i = rng() % g.invariant.size();
    const GridCell& cell = g.invariant[i];
    State<double> s{cell.v_lo + unit(rng) * (cell.v_hi - cell.v_lo), cell.z_lo + unit(rng) * (cell.z_hi - cell.z_lo),
                    cell.l_lo + unit(rng) * (cell.l_hi - cell.l_lo)};
    for (std::uint32_t step = 0; step < g.invariant_steps[i]; ++step) {
      const Update<double> u = evaluate(pr.model, p, s, e, 0.0);
      double l = s.v_leader;
      if (pr.leader.kind == LeaderClass::bounded)  // the extremes too
        l = std::clamp(l + e * (unit(rng) < 0.5 ? -0.5 : 0.5) * (rng() % 3 == 0 ? unit(rng) : 1.0), 0.0, 4.0);
      s = Transition<double>{s, e, u.v_next, l}.next_state();
      REQUIRE(s.z >= least_z - 1e-9);
    }
    CHECK_MESSAGE(in_w(s.v, s.z, s.v_leader), "left W: v = " << s.v << ", z = " << s.z << ", v_L = " << s.v_leader);
  }
}

// A grid with the leader's speed as a dimension, certified, over a region.
GridResult leader_grid(const CertifyProblem& p, const GridTarget& t, const Range& v, const Range& z) {
  GridOptions o;
  o.max_depth = 5;
  GridResult g = grid_invariant(p, v, z, t, o);
  REQUIRE_MESSAGE(g.verdict == Verdict::certified, g.note);
  CHECK(g.leader_axis);
  REQUIRE(g.leader);
  return g;
}

InitialSet initial_of(const GridTarget& t) {
  InitialSet i = initial_box(t);
  i.v_leader = t.leader;
  return i;
}

}  // namespace

TEST_CASE("the leader's speed as a grid dimension: a constant leader of any speed in a range") {
  const CertifyProblem p = ba_newell_behind(LeaderClass::constant, PrincipleId::comfort_jam_spacing);
  GridTarget t = box_target(Rational(14), Rational(16), Rational(35), Rational(40));
  t.leader = Range{Rational(14), Rational(16)};
  const GridResult g = leader_grid(p, t, {Rational(0), Rational(30)}, {Rational(7), Rational(100)});
  CHECK(g.leader->lo == Rational(14));
  CHECK(g.leader->hi == Rational(16));
  simulate_from_w(p, g, 7, 5);

  const InitialSet initial = initial_of(t);
  const check::GridProof proof = proof_of(g);
  REQUIRE(proof.leader_axis);
  const check::CheckOutcome ok = check::check_grid(p, initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  SUBCASE("initial leader speeds outside the region") {
    InitialSet wider = initial;
    wider.v_leader = Range{Rational(13), Rational(16)};
    CHECK(check::check_grid(p, wider, proof).failure.find("do not lie in the grid's leader region") != std::string::npos);
  }
  SUBCASE("a leader region that does not reach its coarse cells") {
    check::GridProof bad = proof;
    bad.leader_axis->origin = Rational(15);
    CHECK(check::check_grid(p, initial, bad).failure == "the coarsest grid does not cover the region in v_L");
  }
  SUBCASE("a braking leader leaves the speeds the cells were proved for") {
    CertifyProblem braking = p;
    braking.leader.kind = LeaderClass::braking;
    braking.leader.decel = Rational(1);
    CHECK(check::check_grid(braking, initial, proof).failure.find("may leave the region") != std::string::npos);
  }
  SUBCASE("a stationary leader has no speed dimension") {
    CertifyProblem stationary = p;
    stationary.leader.kind = LeaderClass::stationary;
    CHECK(check::check_grid(stationary, initial, proof).failure == "a stationary leader has no speed dimension");
  }
  SUBCASE("the tree tampered with") {
    std::istringstream in(proof.tree);
    std::vector<std::string> tokens;
    for (std::string tok; in >> tok;) tokens.push_back(tok);
    auto with = [&](const std::vector<std::string>& t) {
      check::GridProof bad = proof;
      bad.tree.clear();
      for (const std::string& tok : t) bad.tree += (bad.tree.empty() ? "" : " ") + tok;
      return check::check_grid(p, initial, bad);
    };
    // Every cell outside W claimed in it.
    std::vector<std::string> t = tokens;
    for (std::string& tok : t)
      if (tok == "o") tok = "1";
    CHECK_FALSE(with(t).valid);
    // A plane split read as a split in all three dimensions.
    t = tokens;
    const auto split = std::find(t.begin(), t.end(), "p");
    REQUIRE(split != t.end());
    *split = "s";
    CHECK_FALSE(with(t).valid);
    // Every cell of W claimed outside it: the initial set is not covered.
    t = tokens;
    for (std::string& tok : t)
      if (tok != "s" && tok != "p" && tok != "l") tok = "o";
    CHECK(with(t).failure.find("not in W") != std::string::npos);
  }
}

TEST_CASE("the leader's speed as a grid dimension: a bounded leader, stepped within its bounds") {
  // The minimum jam spacing: behind a stopped leader BA-Newell stops at
  // z = zeta, 2 m inside it.
  const CertifyProblem p = ba_newell_behind(LeaderClass::bounded, PrincipleId::minimum_jam_spacing);
  GridTarget t = box_target(Rational(0), Rational(2), Rational(10), Rational(12));
  t.leader = Range{Rational(0), Rational(2)};
  const GridResult g = leader_grid(p, t, {Rational(-2), Rational(8)}, {Rational(5), Rational(40)});
  CHECK(g.leader->lo == Rational(0));
  CHECK(g.leader->hi == Rational(4));  // all a bounded leader can reach
  simulate_from_w(p, g, 5, 9);
  const InitialSet initial = initial_of(t);
  const check::GridProof proof = proof_of(g);
  const check::CheckOutcome ok = check::check_grid(p, initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A leader that may accelerate harder than the cells were proved for.
  CertifyProblem harder = p;
  harder.leader.max_accel = Rational(3);
  CHECK_FALSE(check::check_grid(harder, initial, proof).valid);
}

TEST_CASE("the leader's speed as a grid dimension: the IDM behind any constant speed in [19.5, 20.5] m/s") {
  // specs/idm-follow-range-grid.json: each leader speed has its own
  // equilibrium. The slabs of leader speeds only touch on faces, which a
  // cell's image does not need (docs/grid.md, "successors"); a checker that
  // counted the cells across such a face would reject this grid.
  const Spec spec = bundled("idm-follow-range-grid.json");
  const CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  const AllTimeResult r = certified_by_grid(spec, p);
  const GridResult& g = *r.grid;
  CHECK(g.leader_axis);
  REQUIRE(g.leader);
  CHECK(g.leader->lo == Rational(39, 2));
  CHECK(g.leader->hi == Rational(41, 2));
  // W holds cells of narrower leader ranges than the coarse ones.
  double narrowest = g.width_l;
  for (const GridCell& c : g.invariant) narrowest = std::min(narrowest, c.l_hi - c.l_lo);
  CHECK(narrowest < g.width_l);
  simulate_from_w(p, g, 5, 11);
  const check::GridProof proof = proof_of(g);
  const check::CheckOutcome ok = check::check_grid(p, *spec.initial, proof);
  CHECK_MESSAGE(ok.valid, ok.failure);
  // A leader that brakes leaves the speeds of every slab.
  CertifyProblem braking = p;
  braking.leader.kind = LeaderClass::braking;
  braking.leader.decel = Rational(1, 2);
  CHECK(check::check_grid(braking, *spec.initial, proof).failure.find("may leave the region") != std::string::npos);
}

TEST_CASE("mean-value images: the IDM near its stop at e = 0.001 s needs far fewer cells than plain boxes") {
  // Plain boxes wrap round the IDM's spiral into its stop; each step's box
  // met with Lohner's mean-value form does not (docs/grid.md).
  const CertifyProblem p = problem_of("idm", PrincipleId::minimum_jam_spacing, Rational(1, 1000));
  const GridTarget t = box_target(Rational(-1, 100), Rational(1, 100), Rational(699, 100), Rational(701, 100));
  const Range v{Rational(-1), Rational(1)}, z{Rational(6), Rational(8)};
  GridOptions o;
  const GridResult tight = grid_invariant(p, v, z, t, o);
  REQUIRE_MESSAGE(tight.verdict == Verdict::certified, tight.note);
  o.mean_value = false;
  const GridResult plain = grid_invariant(p, v, z, t, o);
  REQUIRE_MESSAGE(plain.verdict == Verdict::certified, plain.note);
  CHECK(tight.leaves * 10 < plain.leaves);
  // What the tighter images claim holds for doubles run from W's cells.
  simulate_from_w(p, tight, 5, 13);
  const check::CheckOutcome ok = check::check_grid(p, initial_box(t), proof_of(tight));
  CHECK_MESSAGE(ok.valid, ok.failure);
  // Claimed for a range of steps, where no mean-value form applies (and the
  // steps differ), the cells are not proved.
  CertifyProblem range = p;
  range.domain[vi(Var::e)] = {Rational(1, 1000), Rational(11, 10000)};
  CHECK_FALSE(check::check_grid(range, initial_box(t), proof_of(tight)).valid);
}

TEST_CASE("the IDM behind any constant speed in [19.5, 20.5] m/s at e = 0.01 s: the leader's share of an enclosure splits v_L") {
  // Halving v and z halves K with them, so the leader's share of a cell's
  // enclosure does not shrink with depth; cells are halved in v_L too unless
  // that share is negligible (docs/grid.md). At e = 0.01 s the cells' K
  // steps number in the hundreds.
  Spec spec = bundled("idm-follow-range-grid.json");
  CertifyProblem p = problem_in(spec, PrincipleId::minimum_jam_spacing);
  p.domain[vi(Var::e)] = {Rational(1, 100), Rational(1, 100)};
  GridTarget t = box_target(spec.initial->v.lo, spec.initial->v.hi, spec.initial->z.lo, spec.initial->z.hi);
  t.leader = spec.initial->v_leader;
  GridOptions o;
  o.max_depth = 8;
  o.max_leaves = 400000;
  const GridResult g = grid_invariant(p, *spec.grid->v, *spec.grid->z, t, o);
  REQUIRE_MESSAGE(g.verdict == Verdict::certified, g.note);
  CHECK(g.leader_axis);
  simulate_from_w(p, g, 5, 17);
  const check::CheckOutcome ok = check::check_grid(p, initial_of(t), proof_of(g));
  CHECK_MESSAGE(ok.valid, ok.failure);
}
