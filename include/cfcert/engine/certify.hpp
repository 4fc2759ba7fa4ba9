#pragma once
// One-step certification by branch and bound: does a principle hold after
// one transition from every state of a domain where its premises hold?
//
// A box of the free variables (state, leader, step, disturbance) is
//  - proved when the obligation's margin is >= 0 on all of it: by interval
//    evaluation of the symbolic margin, or, failing that, by exact
//    (rational) forward derivatives: where the margin is monotone in a
//    variable its minimum lies on a face, and a box monotone in every
//    variable is decided at one exact corner;
//  - refuted when a point in it is confirmed violating by exact arithmetic
//    (the model and principle re-evaluated directly on RationalInterval,
//    not through the symbolic form: a counterexample is a fact);
//  - discarded when its premises certainly fail; excluded (and counted)
//    where the model is certainly undefined;
//  - split otherwise, on the variable with the largest derivative times
//    width (the smear heuristic), at a short rational near the middle.
// Boxes are processed breadth first, each layer in parallel; results are
// merged in box order, so verdicts and counterexamples do not depend on the
// thread count.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/progress.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

struct CertifyBudget {
  std::uint64_t max_boxes = 200000;  // per obligation
  int max_depth = 64;
  double time_limit = 60;  // s per principle; 0: none
  unsigned threads = 0;    // 0: the machine's hardware threads
  bool record_cover = false;  // keep each certified obligation's cover (certificates)
  ProgressCounters* progress = nullptr;  // advanced as boxes are processed (display only)
};

// What an exact re-evaluation of one point says.
struct PointCheck {
  Tri in_domain{true}, premises{true}, defined{true}, holds{true};
  DomainIssue issue = DomainIssue::none;
  // lhs and rhs as the formula reads them ("lhs <= rhs" or "lhs >= rhs");
  // margin is the slack, >= 0 where the obligation holds, < 0 where violated.
  RationalInterval v_next, z_next, lhs, rhs, margin;
  std::string relation = ">=";
  bool violated() const;  // confirmed: in domain, premises and definedness certain, and fails
};

struct Counterexample {
  std::string obligation;  // its name within the principle
  std::string formula;
  Point point;
  PointCheck check;
};

struct UnresolvedBox {
  Box box;
  std::string reason;
};

struct CertifyStats {
  std::uint64_t boxes = 0, proved = 0, discarded = 0, undefined = 0, partly_undefined = 0, split = 0,
                exact_checks = 0, monotone_decisions = 0;
  int depth = 0;
  double seconds = 0;
};

struct ObligationResult {
  std::string name, formula;
  Verdict verdict = Verdict::certified;
  CertifyStats stats;
  std::optional<Cover> cover;  // certified, when CertifyBudget::record_cover
};

struct CertifyResult {
  Verdict verdict = Verdict::certified;
  bool vacuous = false;  // the premises left no state of the domain
  std::vector<ObligationResult> obligations;
  std::optional<Counterexample> counterexample;
  std::vector<UnresolvedBox> unresolved;  // the smallest, at most unresolved_shown
  std::uint64_t unresolved_total = 0;
  CertifyStats stats;  // summed over obligations
};
inline constexpr std::size_t unresolved_shown = 5;

// Throws std::invalid_argument for an inverted domain range.
CertifyResult certify(const CertifyProblem& problem, const CertifyBudget& budget = {});

// Re-checks a claimed violation exactly. obligation: its name; throws
// std::invalid_argument for an unknown obligation.
PointCheck check_point(const CertifyProblem& problem, const std::string& obligation, const Point& point);

// The symbolic form of an obligation as the engine sees it, for
// independent back ends (bench/ poses the same questions to an SMT solver):
// margin >= 0 must hold on box wherever every premise margin is >= 0 (> 0
// when strict). Definedness obligations have no margin (-1).
struct SymbolicObligation {
  std::string name;
  sym::Program program;
  std::vector<std::pair<int, bool>> premises;  // node, strict
  int margin = -1;
  Box box;  // the domain after the premises that bound one variable
};
std::vector<SymbolicObligation> symbolic_obligations(const CertifyProblem& problem);


}  // namespace cfcert
