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

#include "cfcert/model/models.hpp"
#include "cfcert/number/rational_interval.hpp"
#include "cfcert/principle/principles.hpp"

namespace cfcert {

// The free variables of a one-step question.
enum class Var : int { v, z, v_leader, v_leader_next, v_leader_next2, e, dawdle, dawdle2 };
inline constexpr int var_count = 8;
const char* var_name(Var x);  // "v", "z", "v_leader", ...
const char* var_unit(Var x);  // "m/s", "m", "s", "1"

// How the leader's next speeds are determined.
enum class LeaderClass {
  stationary,  // v_L = 0
  constant,    // v_L(t+e) = v_L(t)
  braking,     // v_L(t+e) = max(0, v_L(t) - e b)
  bounded,     // any v_L(t+e) in [0, max_speed], within the optional
               // acceleration and deceleration bounds
};
const char* to_string(LeaderClass c);

struct LeaderAssumption {
  LeaderClass kind = LeaderClass::stationary;
  Rational decel{0};                    // braking leader, m/s^2
  Rational max_speed{0};                // bounded leader, m/s
  std::optional<Rational> max_accel;    // bounded leader, m/s^2
  std::optional<Rational> max_decel;    // bounded leader, m/s^2
};

struct Range {
  Rational lo, hi;
};
using Box = std::array<Range, var_count>;
// The tightest interval of doubles that encloses the range.
Interval enclosing_interval(const Range& r);
using Point = std::array<Rational, var_count>;

// A set-shaping condition on the clearance c = z - zeta + v_L^2/(2 beta)
// (m) at a state, for invariant sets (docs/all-time.md):
//   time_gap           c >= tau v
//   stopping_distance  c >= v tau' + v^2 / (2 beta)
//   braking_envelope   c >= v^2 / (2 b)
struct Template {
  enum Kind { time_gap, stopping_distance, braking_envelope } kind = time_gap;
  Rational b{1};  // braking_envelope's deceleration, m/s^2
};
std::string to_string(const Template& t);

// What the engine proves over the domain:
//   principle:  the principle's obligations after one step;
//   invariance: the update is defined, and every premise and template
//               holds again after one step, and the state stays in the
//               domain;
//   initial:    every premise and template holds at the state itself.
enum class Question { principle, invariance, initial };

struct CertifyProblem {
  Question question = Question::principle;
  std::vector<Template> templates;  // extra premises (and, for invariance, conclusions)
  bool equilibrium_line = false;    // z = zeta + tau v (z not free)
  ModelId model = ModelId::newell;
  ParameterSet parameters;
  PrincipleId principle = PrincipleId::comfort_jam_spacing;
  std::vector<PrincipleId> premises;  // assumed at t (their premise forms)
  // Question::initial over an initial set of premises: the set's own
  // conditions (its principle's premises), assumed at the state.
  std::vector<PrincipleId> initial_premises;
  PrincipleOptions options;
  LeaderAssumption leader;
  Box domain;  // every variable; a variable not free has lo == hi
};

// Which variables the problem reads (others are fixed at their lo).
std::array<bool, var_count> free_variables(const CertifyProblem& p);

struct CertifyBudget {
  std::uint64_t max_boxes = 200000;  // per obligation
  int max_depth = 64;
  double time_limit = 60;  // s per principle; 0: none
  unsigned threads = 0;    // 0: the machine's hardware threads
  bool record_cover = false;  // keep each certified obligation's cover (certificates)
};

enum class Verdict { certified, violated, inconclusive };
const char* to_string(Verdict v);

// What an exact re-evaluation of one point says.
struct PointCheck {
  Tri in_domain{true}, premises{true}, defined{true}, holds{true};
  DomainIssue issue = DomainIssue::none;
  RationalInterval v_next, z_next, lhs, rhs, margin;  // margin = lhs - rhs (>= 0 holds)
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

// The proof of a certified obligation (docs/certificate.md): the tree of
// box splits from the domain, in preorder, each leaf saying how its box was
// decided. A split's first child is [lo, cut] in its variable, the second
// [cut, hi].
struct CoverNode {
  enum Kind : char {
    split = 's',
    interval = 'i',   // every branch of the margin >= 0 by interval evaluation
    gradient = 'g',   // the margin >= 0 by exact derivatives (monotone faces, mean value)
    branches = 'b',   // each branch >= 0, by intervals or by exact derivatives
    discarded = 'd',  // the premises certainly fail
    undefined = 'u',  // the model is certainly undefined
  };
  Kind kind = interval;
  int var = -1;  // split: the variable cut
  Rational cut{0};
};
using Cover = std::vector<CoverNode>;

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

// Names of a principle's obligations.
std::vector<std::string> obligation_names(PrincipleId id);
// Names of a problem's obligations (its principle's, or its question's).
std::vector<std::string> obligation_names(const CertifyProblem& problem);

// The shortest rational in [lo + w/4, hi - w/4] (w = hi - lo): a split
// point that keeps reported numbers short.
Rational short_rational_near_middle(const Rational& lo, const Rational& hi);

}  // namespace cfcert
