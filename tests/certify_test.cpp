// The one-step engine: the paper's lemmas and findings, hand-derived cases,
// and every certified verdict checked against brute-force sampling.
#include <doctest/doctest.h>

#include <random>
#include <string>

#include "cfcert/engine/certify.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {
Rational q(const char* s) { return *parse_rational(s); }
std::string spec_path(const char* name) { return std::string(CFCERT_SPECS_DIR) + "/" + name; }

CertifyProblem problem_of(const char* spec, PrincipleId id) {
  for (auto& p : certify_problems(read_spec_file(spec_path(spec))))
    if (p.principle == id) return p;
  FAIL("principle not in spec " << spec);
  return {};
}

// The stationary-leader problem with the paper's parameters.
CertifyProblem stationary(ModelId m, PrincipleId id, std::vector<PrincipleId> premises, Rational e_lo,
                          Rational e_hi) {
  Spec spec;
  spec.model = m;
  spec.dt = RationalRange{e_lo, e_hi};
  CertifyProblem p = certify_problems(spec).front();
  p.principle = id;
  p.premises = std::move(premises);
  return p;
}

const std::vector<PrincipleId> css_ft = {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel};

// Exact re-evaluation at random points of the domain: no point where the
// premises hold and the model is defined may violate a certified principle.
void check_by_sampling(const CertifyProblem& p, int samples) {
  std::mt19937_64 rng(12345);
  const auto free = free_variables(p);
  const auto names = obligation_names(p.principle);
  int checked = 0;
  for (int s = 0; s < samples; ++s) {
    Point pt;
    for (int i = 0; i < var_count; ++i) {
      const Range& r = p.domain[i];
      // Corners and edges are where violations hide: draw them often.
      const auto k = rng() % 8;
      const Rational t = k == 0 ? Rational(0) : k == 1 ? Rational(1) : Rational(static_cast<int>(rng() % 100000), 100000);
      pt[i] = free[static_cast<std::size_t>(i)] ? r.lo + t * (r.hi - r.lo) : r.lo;
    }
    for (const auto& name : names) {
      const PointCheck c = check_point(p, name, pt);
      if (!certainly(c.premises) || !certainly(c.defined)) continue;
      ++checked;
      INFO(principle_info(p.principle).name << "/" << name << " at v=" << to_nearest_double(pt[0])
                                            << " z=" << to_nearest_double(pt[1]) << " e=" << to_nearest_double(pt[5]));
      REQUIRE(possibly(c.holds));
    }
  }
  CHECK(checked > samples / 10);
}

void expect(const CertifyResult& r, Verdict v) {
  INFO("verdict " << to_string(r.verdict) << ", boxes " << r.stats.boxes);
  REQUIRE(r.verdict == v);
  if (v == Verdict::violated) {
    REQUIRE(r.counterexample);
    CHECK(r.counterexample->check.violated());
  }
}
}  // namespace

TEST_CASE("Lemma 3.1 and 3.3: comfort jam spacing and forward travel for every e <= tau") {
  for (const char* spec : {"newell-lemma-3-1.json", "ba-newell-lemma-3-3.json"}) {
    for (PrincipleId id : css_ft) {
      const CertifyProblem p = problem_of(spec, id);
      CHECK(p.domain[static_cast<int>(Var::e)].hi == q("1.6"));
      const CertifyResult r = certify(p);
      expect(r, Verdict::certified);
      CHECK_FALSE(r.vacuous);
      check_by_sampling(p, 400);
    }
  }
}

TEST_CASE("Newell and BA-Newell: comfort jam spacing fails for some e > tau, and holds at e = tau exactly") {
  for (ModelId m : {ModelId::newell, ModelId::ba_newell}) {
    const auto beyond = certify(stationary(m, PrincipleId::comfort_jam_spacing, css_ft, q("1.6"), q("3.2")));
    expect(beyond, Verdict::violated);
    CHECK(q("1.6") < beyond.counterexample->point[static_cast<int>(Var::e)]);
    // Tangent everywhere on e = tau: z(t+e) - zeta = (z - zeta)(1 - e/tau) = 0.
    expect(certify(stationary(m, PrincipleId::comfort_jam_spacing, css_ft, q("1.6"), q("1.6"))), Verdict::certified);
    const auto just = certify(stationary(m, PrincipleId::comfort_jam_spacing, css_ft, q("1.600001"), q("1.600001")));
    expect(just, Verdict::violated);
    CHECK(just.counterexample->check.margin.upper() < Rational(0));
  }
}

TEST_CASE("BA-Newell brakes without bound; BDA-Newell bounds braking but violates comfort jam spacing") {
  const Rational ms = q("0.001");
  const auto ba = certify(stationary(ModelId::ba_newell, PrincipleId::bounded_deceleration, css_ft, ms, ms));
  expect(ba, Verdict::violated);
  // From (30 m/s, zeta) BA-Newell stops in one step: a = -30/e.
  CHECK(ba.counterexample->check.margin.upper() < Rational(-29));
  const auto bda_decel = certify(stationary(ModelId::bda_newell, PrincipleId::bounded_deceleration, css_ft, ms, ms));
  expect(bda_decel, Verdict::certified);
  const auto bda_css = certify(stationary(ModelId::bda_newell, PrincipleId::comfort_jam_spacing, css_ft, ms, ms));
  expect(bda_css, Verdict::violated);
  const Point& pt = bda_css.counterexample->point;
  // Hand check: z(t+e) = z - e max(v - e beta, ...) < zeta needs z < zeta + e v.
  CHECK(pt[static_cast<int>(Var::z)] < Rational(7) + ms * pt[static_cast<int>(Var::v)]);
}

TEST_CASE("IDM travels backward at spacings between zeta' and zeta") {
  CertifyProblem p = problem_of("idm.json", PrincipleId::forward_travel);
  p.domain[static_cast<int>(Var::z)] = {q("5.001"), q("6.999")};
  p.domain[static_cast<int>(Var::v)] = {Rational(0), Rational(0)};
  const auto r = certify(p);
  expect(r, Verdict::violated);
  CHECK(r.counterexample->check.v_next.upper() < Rational(0));
  // From rest at comfort jam spacing or beyond, the first step is forward.
  p.domain[static_cast<int>(Var::z)] = {Rational(7), Rational(600)};
  expect(certify(p), Verdict::certified);
}

TEST_CASE("IDM brakes far beyond the safe stopping distance") {
  const auto r = certify(problem_of("idm.json", PrincipleId::safe_stopping_distance));
  expect(r, Verdict::violated);
  CHECK(r.counterexample->obligation == "no-early-braking");
}

TEST_CASE("Simplified Gipps is not well-defined for zeta' <= z < zeta") {
  CertifyProblem p = problem_of("gipps-simplified.json", PrincipleId::well_defined);
  p.domain[static_cast<int>(Var::z)] = {Rational(5), q("6.999")};
  const auto r = certify(p);
  expect(r, Verdict::violated);
  const Rational z = r.counterexample->point[static_cast<int>(Var::z)];
  // The root's argument beta^2 tau'^2 + 2 beta (z - zeta) < 0 below zeta - beta tau'^2 / 2.
  CHECK(z < Rational(7) - q("1.67") / Rational(2));
  CHECK(Rational(5) <= z);
  p.domain[static_cast<int>(Var::z)] = {Rational(7), Rational(600)};
  expect(certify(p), Verdict::certified);
}

TEST_CASE("Engine: a predicate true on the whole box is proved in one box") {
  const auto r = certify(stationary(ModelId::newell, PrincipleId::speed_limit, {}, q("0.001"), q("0.001")));
  expect(r, Verdict::certified);
  CHECK(r.stats.boxes == 1);
}

TEST_CASE("Engine: a violation confined to a sliver 1e-6 m wide at the domain's edge is found") {
  CertifyProblem p = stationary(ModelId::ba_newell, PrincipleId::forward_travel, {PrincipleId::forward_travel},
                                q("0.001"), q("0.001"));
  p.domain[static_cast<int>(Var::z)] = {q("6.999999"), Rational(600)};
  const auto r = certify(p);
  expect(r, Verdict::violated);
  CHECK(r.counterexample->point[static_cast<int>(Var::z)] < Rational(7));
  p.domain[static_cast<int>(Var::z)] = {Rational(7), Rational(600)};
  expect(certify(p), Verdict::certified);
}

TEST_CASE("Engine: vacuous premises and spent budgets are reported as such") {
  CertifyProblem p = stationary(ModelId::newell, PrincipleId::comfort_jam_spacing, css_ft, q("0.001"), q("0.001"));
  p.domain[static_cast<int>(Var::z)] = {Rational(0), Rational(6)};
  const auto vac = certify(p);
  CHECK(vac.verdict == Verdict::certified);
  CHECK(vac.vacuous);
  CertifyProblem hard = problem_of("gipps.json", PrincipleId::comfort_jam_spacing);
  CertifyBudget tiny;
  tiny.max_boxes = 3;
  const auto r = certify(hard, tiny);
  CHECK(r.verdict == Verdict::inconclusive);
  CHECK(r.unresolved_total > 0);
  CHECK_FALSE(r.unresolved.empty());
  CHECK(r.stats.boxes == 3);
}

TEST_CASE("Engine: the verdict and counterexample do not depend on the thread count") {
  for (PrincipleId id : {PrincipleId::safe_stopping_distance, PrincipleId::minimum_jam_spacing}) {
    const CertifyProblem p = problem_of("gipps-simplified.json", id);
    CertifyBudget one, two;
    one.threads = 1;
    two.threads = 2;
    one.max_boxes = two.max_boxes = 3000;
    one.time_limit = two.time_limit = 0;
    const auto a = certify(p, one), b = certify(p, two);
    CHECK(a.verdict == b.verdict);
    CHECK(a.stats.boxes == b.stats.boxes);
    CHECK(a.stats.proved == b.stats.proved);
    REQUIRE(a.counterexample.has_value() == b.counterexample.has_value());
    if (a.counterexample) CHECK(a.counterexample->point == b.counterexample->point);
  }
}

TEST_CASE("Every certified verdict of the bundled specs survives brute-force sampling") {
  for (const char* spec : {"newell.json", "ba-newell.json", "bda-newell.json", "gipps-simplified.json", "krauss.json",
                           "newell-lemma-3-1.json", "ba-newell-lemma-3-3.json"}) {
    for (const CertifyProblem& p : certify_problems(read_spec_file(spec_path(spec)))) {
      if (p.principle == PrincipleId::well_defined) continue;
      CertifyBudget budget;
      budget.max_boxes = 3000;
      const auto r = certify(p, budget);
      INFO(spec << " " << principle_info(p.principle).name);
      if (r.verdict == Verdict::certified) check_by_sampling(p, 150);
      if (r.verdict == Verdict::violated) CHECK(r.counterexample->check.violated());
    }
  }
}

TEST_CASE("short_rational_near_middle keeps split points short") {
  CHECK(short_rational_near_middle(Rational(0), Rational(654)) == Rational(164));
  CHECK(short_rational_near_middle(Rational(0), Rational(1)) == Rational(1, 2));
  // [0.00125, 0.00175]: 1/571 is above it, so 1/572 has the smallest denominator.
  CHECK(short_rational_near_middle(q("0.001"), q("0.002")) == Rational(1, 572));
  CHECK(short_rational_near_middle(Rational(-3), Rational(-1)) == Rational(-2));
  CHECK(short_rational_near_middle(Rational(-1), Rational(1)) == Rational(0));
  const Rational m = short_rational_near_middle(q("6.999999"), Rational(7));
  CHECK(q("6.999999") < m);
  CHECK(m < Rational(7));
}

TEST_CASE("short_rational_near_middle has the smallest denominator in the middle half, by search") {
  // Independent: for each denominator d = 1, 2, ..., the least numerator n
  // with n/d >= a; the first d whose n/d is also <= b is the answer (unique
  // for d > 1: two fractions of one denominator hold a simpler one between
  // them). Below 0 by symmetry, the answer nearest 0.
  auto smallest_denominator = [](const Rational& a, const Rational& b) {
    for (long d = 1;; ++d) {
      const Rational scaled = a * Rational(d);
      Rational cand = Rational(CGAL::Gmpz(scaled.numerator() / scaled.denominator())) / Rational(d);
      while (cand < a) cand += Rational(1, d);
      if (!(b < cand)) return cand;
    }
  };
  std::mt19937 rng(1224);
  for (int i = 0; i < 3000; ++i) {
    const Rational lo(static_cast<int>(rng() % 2001) - 1000, 1 + static_cast<int>(rng() % 97));
    const Rational hi = lo + Rational(1 + static_cast<int>(rng() % 500), 1 + static_cast<int>(rng() % 3000));
    const Rational a = lo + (hi - lo) / Rational(4), b = hi - (hi - lo) / Rational(4);
    Rational expected(0);
    if (Rational(0) < a) expected = smallest_denominator(a, b);
    else if (b < Rational(0)) expected = -smallest_denominator(-b, -a);
    INFO(lo << " " << hi);
    CHECK(short_rational_near_middle(lo, hi) == expected);
  }
}

TEST_CASE("Simplified Gipps brakes no harder than beta wherever clearance >= B(v)") {
  // The premise in its solved form (v <= the model's safe speed) cancels the
  // model's branch, so one box decides it; sampling checks it independently.
  CertifyProblem p = stationary(ModelId::gipps_simplified, PrincipleId::bounded_deceleration,
                                {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel,
                                 PrincipleId::safe_stopping_distance},
                                Rational(1, 1000), Rational(1, 1000));
  const CertifyResult r = certify(p);
  expect(r, Verdict::certified);
  CHECK(r.stats.boxes <= 4);
  check_by_sampling(p, 4000);
  // Without the premise, far from the braking curve, it brakes harder.
  p.premises = css_ft;
  expect(certify(p), Verdict::violated);
}

TEST_CASE("The IDM's minimum time gap touches 0 at its stop: decided by second order about the tangent point") {
  // On the premise v <= (z - zeta)/tau the margin m = (z - zeta)/tau - v - e a
  // is 0 at (v, z) = (0, zeta) with the premise's own margin p: no box
  // around that corner decides m >= 0 to first order. The multiplier that
  // cancels the gradient across p = 0 there is lambda = 1 - tau e alpha
  // (da/dv = -tau alpha / (zeta - zeta') * 2 (zeta - zeta') / 2 = -tau alpha,
  // da/dz = alpha at the stop), so g = m - lambda p has a minimum 0 at the
  // corner, and a positive definite Hessian around it.
  for (const char* spec : {"idm.json", "idm-2013.json"}) {
    CAPTURE(spec);
    const CertifyProblem p = problem_of(spec, PrincipleId::minimum_time_gap);
    CertifyBudget budget;
    budget.record_cover = true;
    budget.threads = 1;
    const CertifyResult r = certify(p, budget);
    REQUIRE(r.verdict == Verdict::certified);
    const Rational e = p.domain[static_cast<int>(Var::e)].lo;
    const Rational lambda = Rational(1) - p.parameters[ParameterId::tau] * e * p.parameters[ParameterId::alpha];
    CHECK(lambda == q("0.998832"));
    int tangents = 0;
    bool at_stop = false;
    for (const auto& o : r.obligations)
      for (const CoverNode& n : *o.cover) {
        if (n.kind != CoverNode::tangent) continue;
        ++tangents;
        REQUIRE(n.tangent_proof);
        const TangentProof& t = *n.tangent_proof;
        CHECK(!(t.lambda < Rational(0)));
        bool v0 = false, z7 = false;
        for (const auto& [var, value] : t.at) {
          if (var == static_cast<int>(Var::v) && value == Rational(0)) v0 = true;
          if (var == static_cast<int>(Var::z) && value == Rational(7)) z7 = true;
        }
        if (v0 && z7) {
          at_stop = true;
          CHECK(t.lambda == lambda);
          CHECK(Rational(0) < t.mu);
        }
      }
    CHECK(tangents >= 1);
    CHECK(at_stop);
    // Exact re-evaluation round the corner, where the margin is of order v^2.
    std::mt19937_64 rng(7);
    int checked = 0;
    for (int s = 0; s < 3000; ++s) {
      Point pt;
      for (int i = 0; i < var_count; ++i) pt[i] = p.domain[i].lo;
      pt[static_cast<int>(Var::v)] = Rational(static_cast<int>(rng() % 10001), 1000000);  // [0, 0.01] m/s
      pt[static_cast<int>(Var::z)] = Rational(7) + Rational(static_cast<int>(rng() % 20001), 1000000);  // [7, 7.02] m
      const PointCheck c = check_point(p, obligation_names(p.principle).front(), pt);
      if (!certainly(c.premises) || !certainly(c.defined)) continue;
      ++checked;
      REQUIRE(possibly(c.holds));
    }
    CHECK(checked > 1000);
  }
}

TEST_CASE("Violations on a sliver beside a premise's boundary or a kink are found on the first large boxes") {
  // Safe stopping fails where clearance(t) >= B(v(t)) holds by less than
  // the step's own shortening; a jerk fails across a phase change. Both
  // lie on slivers that breadth first alone reached after 742 and 4051
  // boxes; the points beside those surfaces find them on the top boxes.
  struct Case {
    const char* spec;
    PrincipleId principle;
  };
  for (const Case c : {Case{"gipps-simplified.json", PrincipleId::safe_stopping_distance},
                       Case{"bda-newell-beta2.json", PrincipleId::bounded_jerk},
                       Case{"newell.json", PrincipleId::safe_stopping_distance}}) {
    CAPTURE(c.spec);
    CertifyBudget budget;
    budget.threads = 1;
    const CertifyResult r = certify(problem_of(c.spec, c.principle), budget);
    REQUIRE(r.verdict == Verdict::violated);
    CHECK(r.stats.boxes <= 64);
    // The reported point re-checks exactly, from the problem alone.
    const PointCheck again = check_point(problem_of(c.spec, c.principle), r.counterexample->obligation, r.counterexample->point);
    CHECK(again.violated());
    CHECK(certainly(again.defined));
  }
}

TEST_CASE("Projected braking's minimum time gap is one box, through the distributed margin") {
  CertifyBudget budget;
  budget.threads = 1;
  const CertifyProblem p = problem_of("projected-braking.json", PrincipleId::minimum_time_gap);
  const CertifyResult r = certify(p, budget);
  expect(r, Verdict::certified);
  CHECK(r.stats.boxes == 1);
  check_by_sampling(p, 4000);
}
