// Certificates and their checker: every certified verdict of a bundled spec
// comes with a certificate that checks, and tampered certificates or false
// claims are rejected with the failing obligation named.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <string>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/diagram.hpp"
#include "cfcert/io/certificate.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/spec.hpp"
#include "certificates.hpp"

using namespace cfcert;
using check::CheckOutcome;
using check::PrincipleClaim;

namespace {
using namespace certificates;

PrincipleClaim claim(const Made& m, PrincipleId id) {
  for (const auto& c : m.certificate.claims)
    if (c.problem.principle == id) return c;
  FAIL("no claim for " << principle_info(id).name);
  return {};
}

// The claim's one-step cover with the most entries.
Cover& largest_cover(PrincipleClaim& c) {
  Cover* best = nullptr;
  for (auto& o : c.one_step->obligations)
    if (!best || o.second.size() > best->size()) best = &o.second;
  return *best;
}

bool rejected_naming(const CheckOutcome& out, const std::string& what) {
  INFO("failure: " << out.failure);
  return !out.valid && out.failure.find(what) != std::string::npos;
}
}  // namespace

TEST_CASE("Every certified verdict of the bundled specs has a certificate that checks") {
  for (const char* name : {"newell-lemma-3-1.json", "ba-newell-lemma-3-3.json", "newell.json", "ba-newell.json",
                           "bda-newell.json", "gipps-simplified.json", "gipps.json", "krauss.json",
                           "ba-newell-all-time.json", "gipps-simplified-all-time.json"}) {
    CAPTURE(name);
    const Made m = make(name);
    std::size_t certified = 0;
    for (std::size_t i = 0; i < m.problems.size(); ++i) {
      const bool one = m.results[i].verdict == Verdict::certified;
      const bool all = !m.all_time.empty() && m.all_time[i].result.verdict == Verdict::certified;
      if (!one && !all) continue;
      ++certified;
      const PrincipleClaim c = claim(m, m.problems[i].principle);
      CHECK(c.one_step.has_value() == one);
      CHECK(c.all_time.has_value() == all);
      const CheckOutcome out = check::check_claim(c);
      INFO(principle_info(m.problems[i].principle).name << ": " << out.failure);
      CHECK(out.valid);
      CHECK(out.leaves >= 1);
    }
    CHECK(m.certificate.claims.size() == certified);
    CHECK(certificate_drift(m.certificate, m.spec).empty());
  }
}

TEST_CASE("A cover with a box removed, added, moved or mislabelled is rejected, naming the obligation") {
  const Made m = make("gipps-simplified.json");
  PrincipleClaim base = claim(m, PrincipleId::minimum_jam_spacing);
  REQUIRE(check::check_claim(base).valid);
  const Cover& original = largest_cover(base);
  REQUIRE(original.size() > 10);
  std::string name;
  for (const auto& o : base.one_step->obligations)
    if (&o.second == &original) name = o.first;
  const std::string obligation = "obligation " + name + ": ";
  std::size_t first_leaf = 0, first_split = 0;
  while (original[first_leaf].kind == CoverNode::split) ++first_leaf;
  REQUIRE(original[first_split].kind == CoverNode::split);

  SUBCASE("a box removed") {
    PrincipleClaim c = base;
    Cover& cover = largest_cover(c);
    cover.erase(cover.begin() + static_cast<std::ptrdiff_t>(first_leaf));
    CHECK(rejected_naming(check::check_claim(c), obligation));
  }
  SUBCASE("the last box removed: the domain is not covered") {
    PrincipleClaim c = base;
    largest_cover(c).pop_back();
    CHECK(rejected_naming(check::check_claim(c), "the cover ends before the domain is covered"));
  }
  SUBCASE("a box added") {
    PrincipleClaim c = base;
    largest_cover(c).push_back({CoverNode::interval, -1, Rational(0)});
    CHECK(rejected_naming(check::check_claim(c), "entries left after the domain is covered"));
  }
  SUBCASE("a split moved outside its box") {
    PrincipleClaim c = base;
    CoverNode& split = largest_cover(c)[first_split];
    split.cut = split.cut + Rational(100000);
    CHECK(rejected_naming(check::check_claim(c), "not inside the box"));
  }
  SUBCASE("a proved box relabelled as discarded or undefined") {
    for (CoverNode::Kind k : {CoverNode::discarded, CoverNode::undefined}) {
      PrincipleClaim c = base;
      Cover& cover = largest_cover(c);
      std::size_t i = 0;
      while (cover[i].kind == CoverNode::split || cover[i].kind == k || cover[i].kind == CoverNode::undefined ||
             cover[i].kind == CoverNode::discarded)
        ++i;
      cover[i].kind = k;
      CHECK(rejected_naming(check::check_claim(c), obligation));
    }
  }
  SUBCASE("every box of the cover collapsed into one") {
    PrincipleClaim c = base;
    largest_cover(c) = Cover{{CoverNode::branches, -1, Rational(0)}};
    CHECK(rejected_naming(check::check_claim(c), obligation + "entry 0"));
  }
}

TEST_CASE("A claim the model does not satisfy is rejected, whatever the cover") {
  // A principle BDA-Newell violates one step ahead (the last with a counterexample).
  const Made m = make("bda-newell.json");
  const CertifyProblem* problem = nullptr;
  for (std::size_t i = 0; i < m.problems.size(); ++i)
    if (m.results[i].verdict == Verdict::violated && m.results[i].counterexample) problem = &m.problems[i];
  REQUIRE(problem);
  const auto names = obligation_names(*problem);
  // A uniform grid of 2^8 boxes in (v, z), every leaf claimed by each method.
  for (CoverNode::Kind k : {CoverNode::interval, CoverNode::gradient, CoverNode::branches, CoverNode::discarded}) {
    check::QuestionProof proof{"one_step", {}};
    for (const auto& n : names) {
      Cover cover;
      std::vector<Box> stack;
      // Preorder of a tree that halves v then z, four times each.
      std::function<void(const Box&, int)> grid = [&](const Box& b, int depth) {
        if (depth == 8) {
          cover.push_back({k, -1, Rational(0)});
          return;
        }
        const int var = depth % 2 == 0 ? 0 : 1;
        const Rational cut = (b[var].lo + b[var].hi) / Rational(2);
        cover.push_back({CoverNode::split, var, cut});
        Box lo = b, hi = b;
        lo[var].hi = cut, hi[var].lo = cut;
        grid(lo, depth + 1);
        grid(hi, depth + 1);
      };
      Box root = problem->domain;
      if (root[1].lo < problem->parameters[ParameterId::zeta] &&
          std::find(problem->premises.begin(), problem->premises.end(), PrincipleId::comfort_jam_spacing) != problem->premises.end())
        root[1].lo = problem->parameters[ParameterId::zeta];
      grid(root, 0);
      proof.obligations.push_back({n, cover});
    }
    PrincipleClaim c{*problem, proof, std::nullopt};
    const CheckOutcome out = check::check_claim(c);
    CAPTURE(static_cast<char>(k));
    CHECK_FALSE(out.valid);
    CHECK(out.failure.find("obligation ") != std::string::npos);
  }
}

TEST_CASE("A nudged bound or a changed parameter: rejected by the proof, or as drift from the spec") {
  const Made m = make("newell-lemma-3-1.json");
  const PrincipleClaim base = claim(m, PrincipleId::comfort_jam_spacing);
  REQUIRE(check::check_claim(base).valid);
  constexpr int e = static_cast<int>(Var::e);
  SUBCASE("the step range nudged past tau: Lemma 3.1 needs e <= tau") {
    PrincipleClaim c = base;
    c.problem.domain[e].hi = *parse_rational("1.61");
    CHECK(rejected_naming(check::check_claim(c), "obligation "));
  }
  SUBCASE("tau lowered below the step range") {
    PrincipleClaim c = base;
    c.problem.parameters.set(ParameterId::tau, *parse_rational("1.5"));
    CHECK(rejected_naming(check::check_claim(c), "obligation "));
  }
  SUBCASE("a parameter the proof does not depend on: valid, but not the spec's") {
    CertificateFile f = m.certificate;
    for (auto& c : f.claims) c.problem.parameters.set(ParameterId::alpha, *parse_rational("0.8"));
    CHECK(check::check_claim(f.claims.front()).valid);
    const std::string drift = certificate_drift(f, m.spec);
    INFO(drift);
    CHECK(drift.find("/principles/0/problem/parameters/alpha: the certificate has 0.8, the spec 0.73") == 0);
  }
  SUBCASE("a shrunken domain is drift") {
    CertificateFile f = m.certificate;
    f.claims[1].problem.domain[static_cast<int>(Var::v)].hi = Rational(20);
    CHECK(certificate_drift(f, m.spec).find("/principles/1/problem/domain/v:") == 0);
  }
}

TEST_CASE("For all time: the initial set, the invariant and its questions are checked") {
  Spec spec = read_spec_file(spec_path("ba-newell-all-time.json"));
  InitialSet box;
  box.kind = InitialKind::box;
  box.v = {Rational(0), Rational(30)};
  box.z = {Rational(7), Rational(100)};
  spec.initial = box;
  const Made m = make(spec, "ba-newell-box");
  const PrincipleClaim base = claim(m, PrincipleId::comfort_jam_spacing);
  REQUIRE(base.all_time);
  REQUIRE(base.all_time->questions.size() == 3);
  REQUIRE(check::check_claim(base).valid);
  SUBCASE("an initial state below zeta") {
    PrincipleClaim c = base;
    c.all_time->initial.z.lo = *parse_rational("6.9");
    CHECK(rejected_naming(check::check_claim(c), "for all time (initial), obligation comfort-jam-spacing"));
  }
  SUBCASE("an initial set outside the domain") {
    PrincipleClaim c = base;
    c.all_time->initial.v.hi = Rational(31);
    CHECK(rejected_naming(check::check_claim(c), "the initial set does not lie in the domain"));
  }
  SUBCASE("a condition dropped from the invariant") {
    PrincipleClaim c = base;
    c.all_time->premises.pop_back();
    CHECK_FALSE(check::check_claim(c).valid);
  }
  SUBCASE("a question left out") {
    PrincipleClaim c = base;
    c.all_time->questions.erase(c.all_time->questions.begin() + 1);
    CHECK(rejected_naming(check::check_claim(c), "3 questions to prove, the certificate has 2"));
  }
  SUBCASE("an obligation of the inductive question left out") {
    PrincipleClaim c = base;
    c.all_time->questions[1].obligations.pop_back();
    CHECK(rejected_naming(check::check_claim(c), "obligations"));
  }
}

TEST_CASE("Certificates read back exactly; bad files name the JSON path") {
  const Made m = make("gipps-simplified-all-time.json");
  const nlohmann::json j = certificate_to_json("x", m.problems, m.results, m.spec.initial, m.all_time);
  const CertificateFile again = round_trip(j, "again");
  REQUIRE(again.claims.size() == m.certificate.claims.size());
  CHECK(cover_to_text(again.claims[0].one_step->obligations[0].second) ==
        cover_to_text(m.certificate.claims[0].one_step->obligations[0].second));
  nlohmann::json bad = j;
  bad["principles"][0]["one_step"]["obligations"][0]["cover"] = "z:8 i q";
  CHECK_THROWS_WITH_AS(round_trip(bad, "bad"), doctest::Contains("/principles/0/one_step/obligations/0/cover (entry 2, \"q\")"),
                       InputError);
  bad = j;
  bad["principles"][0]["problem"]["parameters"]["zeta"] = -1;
  CHECK_THROWS_AS(round_trip(bad, "bad"), InputError);
  bad = j;
  bad["version"] = 7;
  CHECK_THROWS_WITH_AS(round_trip(bad, "bad"), doctest::Contains("/version"), InputError);
}

TEST_CASE("Fundamental diagram certificates: Newell's and Gipps's check; tampered ones do not") {
  for (ModelId model : {ModelId::newell, ModelId::gipps, ModelId::gipps_simplified, ModelId::krauss}) {
    CAPTURE(model_info(model).name);
    const Spec spec = default_spec(model_info(model).name);
    const Rational e = single_step(spec);
    const DiagramResult r = fundamental_diagram(model, spec.parameters, e, Rational(200), 8, 200000, true);
    REQUIRE(r.verdict == Verdict::certified);
    REQUIRE(r.cover);
    const check::DiagramClaim claim{model, spec.parameters, e, r.z_range, *r.cover};
    const nlohmann::json j = diagram_certificate_to_json("x", claim);
    const CertificateFile f = round_trip(j, "fd");
    REQUIRE(f.diagram);
    const CheckOutcome out = check::check_diagram(*f.diagram);
    INFO(out.failure);
    CHECK(out.valid);
    CHECK(certificate_drift(f, spec).empty());
    if (model != ModelId::gipps) continue;
    // Gipps's cover is deep enough to tamper with.
    REQUIRE(claim.cover.unique.size() > 10);
    SUBCASE("a uniqueness box relabelled") {
      check::DiagramClaim c = claim;
      bool changed = false;
      for (auto& n : c.cover.unique)
        if (n.kind == CoverNode::gradient) {
          n.kind = CoverNode::interval;  // g != 0 by intervals: false where the steady speed is
          changed = true;
        }
      REQUIRE(changed);
      CHECK(rejected_naming(check::check_diagram(c), "fundamental diagram, uniqueness: entry"));
    }
    SUBCASE("a box removed") {
      check::DiagramClaim c = claim;
      c.cover.unique.pop_back();
      CHECK(rejected_naming(check::check_diagram(c), "the cover ends before the range is covered"));
    }
    SUBCASE("spacings below zeta, where Gipps is ill-defined") {
      check::DiagramClaim c = claim;
      c.z.lo = Rational(6);
      CHECK(rejected_naming(check::check_diagram(c), "zeta <= z_lo"));
    }
    SUBCASE("a step the spec does not have") {
      CertificateFile g = f;
      g.diagram->e = Rational(1, 100);
      CHECK(certificate_drift(g, spec) == "/diagram/e: the certificate has 0.01, the spec 0.001");
    }
  }
}

TEST_CASE("A state form that is an identity on the equilibrium line is proved, and its proof checks") {
  // v <= (z - zeta) / tau on z = zeta + tau v: the margin is exactly 0,
  // which interval evaluation of (zeta + tau v - zeta) / tau - v cannot see.
  Spec spec = default_spec("newell");
  InitialSet line;
  line.kind = InitialKind::equilibrium;
  line.v = {Rational(0), Rational(30)};
  CertifyProblem p;
  for (const auto& x : certify_problems(spec))
    if (x.principle == PrincipleId::minimum_time_gap) p = x;
  const std::vector<PrincipleId> premises = {PrincipleId::minimum_time_gap, PrincipleId::forward_travel};
  const auto questions = invariant_questions(p, line, premises, {});
  REQUIRE(std::string(questions.front().role) == "initial");
  const CertifyProblem& initial = questions.front().problem;
  CertifyBudget budget;
  budget.record_cover = true;
  budget.threads = 1;
  const CertifyResult r = certify(initial, budget);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK(r.stats.boxes <= 4);
  check::QuestionProof proof{"initial", {}};
  for (const auto& o : r.obligations) proof.obligations.push_back({o.name, *o.cover});
  CHECK(check::check_question(initial, proof).valid);
  // Off the line the same form is false: the box below it is refuted.
  CertifyProblem below = initial;
  below.equilibrium_line = false;
  below.domain[static_cast<int>(Var::v)] = {Rational(10), Rational(10)};
  below.domain[static_cast<int>(Var::z)] = {Rational(20), Rational(20)};  // zeta + tau 10 = 23
  CHECK(certify(below).verdict == Verdict::violated);
}

TEST_CASE("Well-definedness for all time by an update defined everywhere: checked, and refused for other claims") {
  Spec spec = read_spec_file(spec_path("bda-newell-all-time.json"));
  PrincipleSelection defined;
  defined.id = PrincipleId::well_defined;
  spec.principles = {defined};
  const Made m = make(spec, "bda-newell-defined");
  const PrincipleClaim base = claim(m, PrincipleId::well_defined);
  REQUIRE(base.all_time);
  CHECK(base.all_time->defined_everywhere);
  CHECK(check::check_claim(base).valid);
  PrincipleClaim other = base;
  other.one_step.reset();  // the all-time claim alone
  other.problem.principle = PrincipleId::comfort_jam_spacing;
  CHECK(rejected_naming(check::check_claim(other), "only well-definedness follows"));
  PrincipleClaim idm = base;
  idm.one_step.reset();
  idm.problem.model = ModelId::idm;
  idm.problem.parameters = default_spec("idm").parameters;
  CHECK(rejected_naming(check::check_claim(idm), "not defined at every state"));
}

TEST_CASE("A tangent leaf is re-proved by the checker's own second-order test; a changed multiplier, curvature or point is rejected") {
  for (const char* name : {"idm.json", "idm-2013.json"}) {
    CAPTURE(name);
    const Made m = make(name);
    PrincipleClaim base = claim(m, PrincipleId::minimum_time_gap);
    REQUIRE(base.one_step);
    REQUIRE(check::check_claim(base).valid);
    // The tangent leaf at the stop (v, z) = (0, zeta).
    Cover* cover = nullptr;
    std::size_t at = 0;
    for (auto& o : base.one_step->obligations)
      for (std::size_t i = 0; i < o.second.size(); ++i) {
        const CoverNode& n = o.second[i];
        if (n.kind != CoverNode::tangent || !n.tangent_proof) continue;
        for (const auto& [var, value] : n.tangent_proof->at)
          if (var == static_cast<int>(Var::z) && value == Rational(7)) cover = &o.second, at = i;
      }
    REQUIRE(cover);
    const TangentProof original = *(*cover)[at].tangent_proof;
    auto with = [&](auto change) {
      PrincipleClaim c = base;
      for (auto& o : c.one_step->obligations)
        if (o.second.size() == cover->size()) {
          auto t = std::make_shared<TangentProof>(original);
          change(*t);
          o.second[at].tangent_proof = t;
        }
      return check::check_claim(c);
    };
    CHECK(with([](TangentProof&) {}).valid);
    CHECK(rejected_naming(with([](TangentProof& t) { t.lambda = Rational(1); }), "second order does not show g >= 0"));
    CHECK(rejected_naming(with([](TangentProof& t) { t.lambda = Rational(-1); }), "a negative multiplier"));
    CHECK(rejected_naming(with([](TangentProof& t) { t.mu = t.mu * Rational(100); }), "not shown >= mu"));
    CHECK(rejected_naming(with([](TangentProof& t) { t.premise = 7; }), "not one of the question's"));
    CHECK(rejected_naming(with([](TangentProof& t) {
                            for (auto& [var, value] : t.at)
                              if (var == static_cast<int>(Var::z)) value = value + Rational(1, 100000);
                          }),
                          "second order does not show g >= 0"));
    CHECK(rejected_naming(with([](TangentProof& t) { t.at.pop_back(); }), "leaves a variable of the box out"));
    CHECK(rejected_naming(with([](TangentProof& t) {
                            for (auto& [var, value] : t.at)
                              if (var == static_cast<int>(Var::z)) value = Rational(1000);
                          }),
                          "outside the box"));
  }
}

TEST_CASE("Newell never speeds up behind a stopped car: the closing invariant, checked, and refused where it is not inductive") {
  const Made m = make("newell-all-time.json");
  for (PrincipleId id : {PrincipleId::bounded_acceleration, PrincipleId::maximum_speed}) {
    CAPTURE(principle_info(id).name);
    const PrincipleClaim c = claim(m, id);
    REQUIRE(c.all_time);
    REQUIRE(c.all_time->templates.size() == 1);
    CHECK(c.all_time->templates[0].kind == Template::closing);
    CHECK(check::check_claim(c).valid);
    // Without the template the principle fails one step ahead on the set:
    // far behind the stopped car Newell jumps to its speed limit.
    bool refuted = false;
    for (const auto& q : invariant_questions(c.problem, c.all_time->initial, c.all_time->premises, {}))
      if (std::string(q.role) != "initial" && std::string(q.role) != "inductive")
        refuted = refuted || certify(q.problem).verdict == Verdict::violated;
    CHECK(refuted);
  }
}

TEST_CASE("A margin whose min holds the premise's own bound is proved on one box, and only under that premise") {
  // Projected braking: v(t+e) = max(0, min(accel, mu, follow, stop)) with
  // follow = max(v - e beta, (z - zeta)/tau). Wherever v <= (z - zeta)/tau,
  // follow is (z - zeta)/tau itself, so (z - zeta)/tau - v(t+e) >= 0
  // through that one argument: c - min(..) >= c - follow = 0 once the
  // subtraction is distributed and expanded. The whole domain is one box.
  const Made m = make("projected-braking.json");
  PrincipleClaim c = claim(m, PrincipleId::minimum_time_gap);
  REQUIRE(c.one_step.has_value());
  for (const auto& o : c.one_step->obligations) CHECK(o.second.size() == 1);
  const CheckOutcome out = check::check_claim(c);
  INFO(out.failure);
  CHECK(out.valid);
  // Without the time-gap premise, v(t+e) may be v - e beta > (z - zeta)/tau:
  // the same one-box cover must be refused.
  PrincipleClaim weaker = c;
  auto& premises = weaker.problem.premises;
  premises.erase(std::remove(premises.begin(), premises.end(), PrincipleId::minimum_time_gap), premises.end());
  REQUIRE(premises.size() + 1 == c.problem.premises.size());
  CHECK(!check::check_claim(weaker).valid);
}

TEST_CASE("An invariant entered after one step: Gipps's certificate checks; the entry, the first step and the step e are required") {
  const Made m = make("gipps-all-time.json");
  const PrincipleClaim base = claim(m, PrincipleId::forward_travel);
  REQUIRE(base.all_time);
  REQUIRE(base.all_time->reached_after == 1);
  REQUIRE(base.all_time->questions.size() == 4);
  CHECK(base.all_time->questions[0].role == "first-step");
  CHECK(base.all_time->questions[1].role == "entry");
  REQUIRE(check::check_claim(base).valid);
  SUBCASE("claimed to hold the initial set itself") {
    PrincipleClaim c = base;
    c.all_time->reached_after = 0;
    CHECK_FALSE(check::check_claim(c).valid);
  }
  SUBCASE("the entry question left out") {
    PrincipleClaim c = base;
    c.all_time->questions.erase(c.all_time->questions.begin() + 1);
    CHECK(rejected_naming(check::check_claim(c), "4 questions to prove, the certificate has 3"));
  }
  SUBCASE("the template's reaction time not less the step") {
    PrincipleClaim c = base;
    c.all_time->templates[0].reaction_of.reset();
    CHECK_FALSE(check::check_claim(c).valid);
  }
  SUBCASE("over a dt range") {
    PrincipleClaim c = base;
    c.problem.domain[static_cast<int>(Var::e)].hi = Rational(1, 500);
    CHECK(rejected_naming(check::check_claim(c), "needs one step e"));
  }
  SUBCASE("an initial set of premises") {
    PrincipleClaim c = base;
    c.all_time->initial.kind = InitialKind::premises;
    CHECK(rejected_naming(check::check_claim(c), "entered after one step needs a box or equilibrium"));
  }
}

TEST_CASE("An invariant unbounded in v and z: BDA-Newell's certificate checks; its ends and its leaves are checked") {
  const Made m = make("bda-newell-all-time.json");
  const PrincipleClaim base = claim(m, PrincipleId::bounded_acceleration);
  REQUIRE(base.all_time);
  REQUIRE(base.all_time->relaxed.any());
  REQUIRE(check::check_claim(base).valid);
  SUBCASE("claimed bounded: then the state must stay in the domain, which the collision leaves") {
    PrincipleClaim c = base;
    c.all_time->relaxed = {};
    CHECK_FALSE(check::check_claim(c).valid);
  }
  SUBCASE("a leaf out to an unbounded end claimed by derivatives") {
    PrincipleClaim c = base;
    auto& cover = c.all_time->questions.back().obligations.front().second;
    REQUIRE(cover.size() == 1);
    cover[0].kind = CoverNode::gradient;
    CHECK(rejected_naming(check::check_claim(c), "decided by intervals only"));
  }
  SUBCASE("entered after one step as well") {
    PrincipleClaim c = base;
    c.all_time->reached_after = 1;
    CHECK(rejected_naming(check::check_claim(c), "an unbounded invariant is entered at once"));
  }
}

TEST_CASE("Unbounded ends: a leaf reaching one is evaluated over the half-line, not the window") {
  // Newell's forward travel, v(t+e) = min(mu, (z - zeta)/tau) >= 0, with no
  // premise: it holds on spacings z in [7, 100] and fails below zeta.
  CertifyProblem pr;
  for (const auto& p : certify_problems(default_spec("newell")))
    if (p.principle == PrincipleId::forward_travel) pr = p;
  REQUIRE(pr.principle == PrincipleId::forward_travel);
  pr.premises = {};
  pr.domain[static_cast<int>(Var::z)] = {Rational(7), Rational(100)};
  CertifyBudget b;
  b.record_cover = true;
  b.threads = 1;
  b.max_boxes = 2000;
  const CertifyResult window = certify(pr, b);
  REQUIRE(window.verdict == Verdict::certified);
  check::PrincipleClaim c;
  c.problem = pr;
  c.one_step = check::QuestionProof{"one_step", {}};
  for (const auto& o : window.obligations) c.one_step->obligations.push_back({o.name, *o.cover});
  REQUIRE(check::check_claim(c).valid);
  // Reaching z to -infinity the claim is false: the search finds a real
  // point past the window's end, and the window's cover is refused, its
  // leaf at z = 7 now reaching below zeta.
  CertifyProblem below = pr;
  below.unbounded.below[static_cast<int>(Var::z)] = true;
  const CertifyResult refuted = certify(below, b);
  REQUIRE(refuted.verdict == Verdict::violated);
  CHECK(refuted.counterexample->point[static_cast<int>(Var::z)] < Rational(7));
  c.problem = below;
  CHECK(rejected_naming(check::check_claim(c), "unbounded end"));
  // Reaching z to +infinity it holds, and is proved by intervals out there.
  CertifyProblem above = pr;
  above.unbounded.above[static_cast<int>(Var::z)] = true;
  const CertifyResult far = certify(above, b);
  REQUIRE(far.verdict == Verdict::certified);
  c.problem = above;
  c.one_step->obligations.clear();
  for (const auto& o : far.obligations) c.one_step->obligations.push_back({o.name, *o.cover});
  CHECK(check::check_claim(c).valid);
}

TEST_CASE("An open end past which a premise starts: the window moves on, and the claim is not vacuous") {
  // z reaches to +infinity from a window [7, 100], and the premise z >= zeta
  // with zeta = 500 starts the root past the window's top.
  Spec spec = default_spec("newell");
  apply_assignment(spec, "zeta=500");
  CertifyProblem pr;
  for (const auto& p : certify_problems(spec))
    if (p.principle == PrincipleId::comfort_jam_spacing) pr = p;
  pr.premises = {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel};
  pr.domain[static_cast<int>(Var::z)] = {Rational(7), Rational(100)};
  pr.unbounded.above[static_cast<int>(Var::z)] = true;
  CertifyBudget b;
  b.record_cover = true;
  b.threads = 1;
  const CertifyResult r = certify(pr, b);
  REQUIRE(r.verdict == Verdict::certified);
  CHECK_FALSE(r.vacuous);
  check::PrincipleClaim c;
  c.problem = pr;
  c.one_step = check::QuestionProof{"one_step", {}};
  for (const auto& o : r.obligations) c.one_step->obligations.push_back({o.name, *o.cover});
  CHECK(check::check_claim(c).valid);
  // Closed there, the same premise leaves nothing.
  CertifyProblem closed = pr;
  closed.unbounded = {};
  CHECK(certify(closed, b).vacuous);
}
