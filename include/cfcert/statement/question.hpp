#pragma once
// The statement of what cfcert proves, shared by the search engines and
// the certificate checker (which must agree on what is proved, not on
// how): the free variables and their domain, the leader class, the
// question (a principle one step ahead, an invariant's induction or its
// initial set), the transition built from them in any number type, the
// obligations and their premises, the for-all-time questions of an
// invariant, and the shape of a proof (a cover). No search code: the
// checker links this, the number, model and principle code, and nothing
// of engine/ (docs/certificate.md, "What is trusted").
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cfcert/model/gipps.hpp"
#include "cfcert/model/models.hpp"
#include "cfcert/number/bounds.hpp"
#include "cfcert/number/expr.hpp"
#include "cfcert/number/rational_interval.hpp"
#include "cfcert/principle/principles.hpp"

namespace cfcert {

// The free variables of a one-step question. A problem whose parameters
// range (docs/regions.md) has each ranging parameter as a variable too:
// parameter_1 is CertifyProblem::ranged[0], and so on.
enum class Var : int {
  v, z, v_leader, v_leader_next, v_leader_next2, e, dawdle, dawdle2,
  parameter_1, parameter_2, parameter_3, parameter_4,
};
inline constexpr int var_count = 12;
inline constexpr int first_parameter_var = 8;
inline constexpr std::size_t max_ranged_parameters = 4;
const char* var_name(Var x);  // "v", "z", "v_leader", ..., "parameter_1"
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

// Ends of a domain that reach to infinity (for v and z: an invariant need
// not lie in any bounded box, docs/all-time.md "Unbounded invariants").
// The domain's own end there is a window for the search (its points, its
// splits); a box that reaches that end of the window reaches to -infinity
// (below) or +infinity (above), and is decided by outward-rounded double
// intervals over the half-line, which hold infinite ends.
struct Unbounded {
  std::array<bool, var_count> below{}, above{};
  bool any() const {
    for (int i = 0; i < var_count; ++i)
      if (below[static_cast<std::size_t>(i)] || above[static_cast<std::size_t>(i)]) return true;
    return false;
  }
};
// The enclosure in doubles of a box of the window `root`, each side that
// reaches an unbounded end of it extended to infinity there; `extended`
// says whether any was.
std::vector<Interval> extended_enclosure(const Box& box, const Box& root, const Unbounded& u, bool* extended);
// Both sets of ends.
Unbounded either(const Unbounded& a, const Unbounded& b);
// A root box whose premises moved one end past an open end (z >= a bound
// beyond the window's top): the open end moves on, one unit or the bound's
// own size past it, so the window is a box again (the engine and the
// checker apply this alike, after the premises' bounds).
void reopen_windows(Box& root, const Unbounded& u);
// The tightest interval of doubles that encloses the range.
Interval enclosing_interval(const Range& r);
using Point = std::array<Rational, var_count>;

// A set-shaping condition on the clearance c = z - zeta + v_L^2/(2 beta)
// (m) at a state, for invariant sets (docs/all-time.md):
//   time_gap           c >= tau v
//   stopping_distance  c >= v tau' + v^2 / (2 beta)
//   braking_envelope   c >= v^2 / (2 b)
//   closing            c <= tau v (at or inside the time-gap line: a follower
//                      that never speeds up, such as Newell's behind a
//                      stopped car, stays there)
//   desired_gap        z - zeta' >= k (zeta - zeta' + tau v + v (v - v_L) /
//                      (2 sqrt(alpha beta))): the IDM's desired gap s*,
//                      scaled by k (0 < k <= 1); as the gap closes to k s*,
//                      the IDM brakes at alpha (1/k^2 - 1) and more
//   energy             v^2/(2 alpha) + g + s0^2/g - tilt v (g - s0)/(g + s0)
//                      <= level, g = z - zeta', s0 = zeta - zeta' (m): a
//                      level set of the IDM's energy behind a stopped car
//                      (which its damping lowers), tilted so that it also
//                      falls where the speed turns (v = 0); stated times
//                      2 alpha g (g + s0), polynomial, as g > 0 on it
struct Template {
  enum Kind { time_gap, stopping_distance, braking_envelope, closing, desired_gap, energy } kind = time_gap;
  Rational b{1};  // braking_envelope's deceleration, m/s^2
  Rational k{1};      // desired_gap's scale (1)
  Rational level{0};  // energy's level, m
  Rational tilt{0};   // energy's tilt, s (m of level per m/s of speed)
  // stopping_distance with the reaction time r = this parameter less the
  // step e (s) in place of tau': the level set of a Gipps-type safe speed,
  // v <= -beta r + sqrt((beta r)^2 + 2 beta c), which such a model's step
  // enters with r = its own reaction time less the e the step then closes.
  // The set depends on e, so e must be one value (not a dt range).
  std::optional<ParameterId> reaction_of = std::nullopt;
  // braking_envelope with b = the parameter beta itself (as beta ranges,
  // the envelope follows it); `b` is then not read.
  bool b_is_beta = false;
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
  // Parameters that range over the domain's parameter_k variables, in the
  // parameter table's order; their value in `parameters` is not read.
  std::vector<ParameterId> ranged;
  // With a ranging jam spacing assumed (premise z >= zeta, or >= zeta'):
  // the variable z holds the gap z - that parameter, so the premise bounds
  // one variable (gap >= 0) instead of cutting the box diagonally; z's own
  // range is z_range, assumed as a premise.
  std::optional<ParameterId> gap_from;
  Range z_range{Rational(0), Rational(0)};
  Box domain;  // every variable; a variable not free has lo == hi
  // Ends of the domain that reach to infinity (v and z only); the domain's
  // ends there are the search's window.
  Unbounded unbounded;
  // Question::invariance from the initial set, which the domain's v and z
  // then hold (docs/all-time.md, "entered after one step"): nothing of I is
  // assumed at t, and after one step the state lies in I and within this
  // box, I's domain.
  std::optional<Box> entry_target;
  // Assumed at t, for a two-part invariant's outer part: the state lies
  // outside this template's set (its condition reversed), in the part the
  // core does not hold.
  std::optional<Template> outside_of;
};

// Which variables the problem reads (others are fixed at their lo).
std::array<bool, var_count> free_variables(const CertifyProblem& p);
// Does `inner` lie in the problem's range of x (z's own range where z holds
// a gap), its open ends reaching to infinity?
bool within_domain(const CertifyProblem& p, Var x, const Range& inner);
// A variable's name and unit in this problem: a ranging parameter's own
// ("beta", "m/s^2"); z as a gap, "z_minus_zeta".
std::string variable_name(const CertifyProblem& p, int var);
std::string variable_unit(const CertifyProblem& p, int var);
// The spacing z (m) at a point: the gap plus its jam spacing with gap_from.
Rational spacing_at(const CertifyProblem& p, const Point& x);
// A parameter's range in the problem: its own where it ranges, else its one value.
Range parameter_range(const CertifyProblem& p, ParameterId id);
// Each ranging parameter with its range, in `ranged` order (for an
// enclosure over the whole box: the QR stepper, the checker's mean-value step).
struct ParameterRange {
  ParameterId id;
  Range range;
};
std::vector<ParameterRange> parameter_ranges(const CertifyProblem& p);
// The problem at one value of its ranging parameters (in `ranged` order):
// those values set, nothing ranging, z its own spacing again.
CertifyProblem at_parameter_point(const CertifyProblem& p, const std::vector<Rational>& values);

enum class Verdict { certified, violated, inconclusive };
const char* to_string(Verdict v);

// The proof of a certified obligation (docs/certificate.md): the tree of
// box splits from the domain, in preorder, each leaf saying how its box was
// decided. A split's first child is [lo, cut] in its variable, the second
// [cut, hi].
//
// A tangent leaf (docs/certificate.md, "Tangencies"): where the margin m
// touches 0 on the box, often where a premise p is 0 too, the claim is
// g = m - lambda p >= 0 on the whole box (lambda >= 0; then m >= g >= 0
// wherever p >= 0), by Taylor's theorem about a point q of the box:
//   g(x) >= g(q) + grad g(q) . (x - q) + mu/2 |x - q|^2,
// with mu at most the least eigenvalue of every Hessian of g over the box.
// Over the free variables of the box only.
struct TangentProof {
  int premise = -1;  // the premise's index in the statement's premises; -1: g = m
  Rational lambda{0}, mu{0};
  std::vector<std::pair<int, Rational>> at;  // q: (variable, value) for each free variable of the box
};
struct CoverNode {
  enum Kind : char {
    split = 's',
    interval = 'i',   // every branch of the margin >= 0 by interval evaluation
    gradient = 'g',   // the margin >= 0 by exact derivatives (monotone faces, mean value)
    branches = 'b',   // each branch >= 0, by intervals or by exact derivatives
    discarded = 'd',  // the premises certainly fail
    undefined = 'u',  // the model is certainly undefined
    tangent = 't',    // g = margin - lambda premise >= 0 by second order (TangentProof)
  };
  CoverNode() = default;
  CoverNode(Kind k, int v = -1, Rational c = Rational(0), std::shared_ptr<const TangentProof> t = nullptr)
      : kind(k), var(v), cut(std::move(c)), tangent_proof(std::move(t)) {}
  Kind kind = interval;
  int var = -1;  // split: the variable cut
  Rational cut{0};
  std::shared_ptr<const TangentProof> tangent_proof;  // kind tangent
};
using Cover = std::vector<CoverNode>;

// Names of a principle's obligations.
std::vector<std::string> obligation_names(PrincipleId id);
// Names of a problem's obligations (its principle's, or its question's).
std::vector<std::string> obligation_names(const CertifyProblem& problem);

enum class InitialKind {
  box,          // v, z (and v_leader) ranges
  equilibrium,  // z = zeta + tau v, v in a range
  premises,     // every state of the domain where the principle's premises hold
};
const char* to_string(InitialKind k);

struct InitialSet {
  InitialKind kind = InitialKind::premises;
  Range v{Rational(0), Rational(0)}, z{Rational(0), Rational(0)};
  std::optional<Range> v_leader;  // moving leaders; default: the domain's v_L range
};

// Limits no proof may exceed: the engines' defaults, and what the checker
// accepts (a certificate past them is rejected before any work).
inline constexpr std::uint64_t max_trace_steps = 2'000'000;  // steps of one trace (a lead-in)
inline constexpr std::uint64_t max_cell_steps = 4096;        // model steps of one grid cell's transition
inline constexpr unsigned max_grid_depth = 30;               // halvings of a coarse grid cell

// Exact traces keep their numbers short: past trace_max_bits each end of
// an enclosure is rounded outward to trace_keep_bits significant bits, so
// the enclosure stays rigorous (the lead-in checker uses the same).
inline constexpr std::size_t trace_max_bits = 512;
inline constexpr unsigned trace_keep_bits = 128;

// How a trace's states were enclosed, tried in this order: boxes of
// outward-rounded doubles; Lohner's QR method in doubles
// (engine/enclosure.hpp) when the boxes grow too wide; exact rational
// intervals, within the exact budgets, when that fails too.
enum class TraceArithmetic { interval, qr, exact };
const char* to_string(TraceArithmetic a);  // "interval", "qr", "exact"

// The proved trace before a grid invariant (method "trace into a grid
// invariant"): from the exact initial state, `steps` steps of e, every one
// certainly keeping the principle, its states enclosed as `arithmetic` says.
// With v0_to, from every state of a segment of the equilibrium line
// instead, v in [v0, v0_to] and z = zeta + tau v (z0 its state at v0),
// behind a stationary leader, enclosed by the QR method from the whole
// segment ("traces into a grid invariant").
struct LeadIn {
  Rational v0, z0, v_leader0;
  std::optional<Rational> v0_to;
  Rational e;
  std::uint64_t steps = 0;
  TraceArithmetic arithmetic = TraceArithmetic::interval;
  Bounds v_end{0, 0}, z_end{0, 0};  // the enclosure of the state reached
};

// The one-step questions that together prove a principle for all time on
// an invariant I (the premises and templates): "initial", the initial set
// lies in I (box and equilibrium initial sets; the premises' states are I);
// "inductive", I keeps its conditions and the domain's bounds one step
// later; "principle", the principle holds one step ahead everywhere on I.
// With reached_after = 1 (box and equilibrium initial sets), I need not
// hold the initial set but its image after one step: "initial" is replaced
// by "first-step", the principle one step ahead from every initial state
// (under no premise), and "entry", one step from every initial state
// lands in I within the domain. With `relaxed` ends (v and z only; I
// entered at once), I reaches to infinity there: its inductive and
// principle questions range over the half-lines and ask nothing of the
// state's staying within those ends. The principle question assumes I's
// conditions only, never the principle's one-step premises: for all time
// every transition taken must keep the obligation.
struct InvariantQuestion {
  const char* role;
  CertifyProblem problem;
};
// The core O of a two-part invariant I = T u O (docs/all-time.md, "A core
// round the stop"): the states of the box (v, z) where its one template (an
// energy level set) holds. The box must hold the whole level set, so that
// "outside O" is the template's failing alone.
struct Core {
  Template level_set{Template::energy};
  Range v{Rational(0), Rational(0)};  // m/s
  Range z{Rational(0), Rational(0)};  // m
};
// Does the core's box hold every state (of gap g = z - zeta' > 0) of its
// level set, at every value of alpha in its range, and does the invariant
// (its premises, or the domain) keep z >= zeta', where the level set's
// polynomial form means what it says? Exact. Empty when so, else why not.
std::string core_box_holds_level_set(const CertifyProblem& problem, const Core& core, const std::vector<PrincipleId>& premises);
// "the core <level set> (v in [..] m/s, z in [..] m)".
std::string to_string(const Core& core);
std::vector<InvariantQuestion> invariant_questions(const CertifyProblem& problem, const InitialSet& initial,
                                                   const std::vector<PrincipleId>& premises,
                                                   const std::vector<Template>& templates,
                                                   unsigned reached_after = 0, const Unbounded& relaxed = {},
                                                   const std::optional<Core>& core = std::nullopt);

// The shortest rational in [lo + w/4, hi - w/4] (w = hi - lo): a split
// point that keeps reported numbers short.
Rational short_rational_near_middle(const Rational& lo, const Rational& hi);

// The proofs of a fundamental diagram (engine/diagram.hpp).
struct DiagramCover {
  Cover at_zero, at_mu, unique;
};

}  // namespace cfcert

namespace cfcert::problem {

constexpr int vi(Var x) { return static_cast<int>(x); }

template <class N> struct Built {
  Transition<N> t;
  Tri defined{true};
  DomainIssue issue = DomainIssue::none;
  std::vector<Condition<N>> leader_conditions;
  std::vector<UpdateCase<N>> cases;  // of the first step's update
};

template <class N>
N leader_next(const LeaderAssumption& l, const N& v_leader, const N& e, const N& free_value,
              std::vector<Condition<N>>& conditions) {
  switch (l.kind) {
    case LeaderClass::stationary: return N(0);
    case LeaderClass::constant: return v_leader;
    case LeaderClass::braking: return num::max(N(0), v_leader - e * num::lift<N>(l.decel));
    case LeaderClass::bounded:
      if (l.max_accel) conditions.push_back({e * num::lift<N>(*l.max_accel), free_value - v_leader});
      if (l.max_decel) conditions.push_back({free_value - v_leader + e * num::lift<N>(*l.max_decel), N(0)});
      return free_value;
  }
  return N(0);
}

// The problem's parameters at x: its parameter set, each ranging
// parameter the value of its variable.
template <class N> Params<N> params_at(const CertifyProblem& pr, const std::vector<N>& x) {
  Params<N> p = lift_params<N>(pr.parameters);
  if (pr.ranged.empty()) return p;
  for (std::size_t k = 0; k < pr.ranged.size(); ++k)
    if (!set_parameter(p, pr.ranged[k], x[static_cast<std::size_t>(first_parameter_var) + k]))
      throw std::invalid_argument("delta cannot range");
  refresh_derived(p);
  return p;
}

// A range as an enclosure in N (Interval, FastInterval or RationalInterval).
template <class N> N enclosure_of(const Range& r) {
  if constexpr (std::is_same_v<N, RationalInterval>) return RationalInterval(r.lo, r.hi);
  else if constexpr (std::is_same_v<N, FastInterval>) return to_fast(enclosing_interval(r));
  else return enclosing_interval(r);
}

// Each ranging parameter's variable of x set to its whole range, so that
// a step from x holds for every value of the parameter box.
template <class N> void parameter_box_into(const CertifyProblem& pr, std::vector<N>& x) {
  for (std::size_t k = 0; k < pr.ranged.size(); ++k)
    x[static_cast<std::size_t>(first_parameter_var) + k] =
        enclosure_of<N>(pr.domain[static_cast<std::size_t>(first_parameter_var) + k]);
}

// The problem's parameters over its whole parameter box: each ranging
// parameter the hull of its range, so one enclosure holds for every value
// in the box.
template <class N> Params<N> params_over_box(const CertifyProblem& pr) {
  std::vector<N> x(var_count, N(0));
  parameter_box_into(pr, x);
  return params_at(pr, x);
}

template <class N>
Built<N> build(const CertifyProblem& pr, const Params<N>& p, const std::vector<N>& x) {
  Built<N> b;
  const N& e = x[vi(Var::e)];
  const N v_leader = pr.leader.kind == LeaderClass::stationary ? N(0) : x[vi(Var::v_leader)];
  const N z = pr.equilibrium_line ? p.zeta + p.tau * x[vi(Var::v)]
              : !pr.gap_from          ? x[vi(Var::z)]
                                      : x[vi(Var::z)] + (*pr.gap_from == ParameterId::zeta ? p.zeta : p.zeta_min);
  const State<N> now{x[vi(Var::v)], z, v_leader};
  const N vl1 = leader_next(pr.leader, v_leader, e, x[vi(Var::v_leader_next)], b.leader_conditions);
  const Update<N> u1 = evaluate(pr.model, p, now, e, x[vi(Var::dawdle)]);
  b.t = Transition<N>{now, e, u1.v_next, vl1};
  b.defined = u1.defined;
  b.issue = u1.issue;
  // The initial question takes no step: whether the update is defined at a
  // state says nothing of whether the state lies in I, so no box of it is
  // exempt as undefined (and I's own definedness is the inductive question's).
  if (pr.question == Question::initial) {
    b.defined = Tri(true);
    b.issue = DomainIssue::none;
    return b;
  }
  b.cases = u1.cases;
  if (is_two_step(pr.principle) && !certainly_not(u1.defined)) {
    const State<N> next = b.t.next_state();
    const N vl2 = leader_next(pr.leader, vl1, e, x[vi(Var::v_leader_next2)], b.leader_conditions);
    const Update<N> u2 = evaluate(pr.model, p, next, e, x[vi(Var::dawdle2)]);
    b.t.v_next2 = u2.v_next;
    b.t.v_leader_next2 = vl2;
    b.defined = b.defined & u2.defined;
    if (b.issue == DomainIssue::none) b.issue = u2.issue;
  }
  return b;
}

template <class N>
Condition<N> template_condition(const Template& t, const Params<N>& p, const State<N>& s, const N& e) {
  const N c = principle_detail::clearance(p, s);
  switch (t.kind) {
    case Template::time_gap: return {c, p.tau * s.v};
    // As v >= c / tau: a principle's margin minus this one cancels the
    // time-gap speed (z - zeta) / tau the Newell family writes.
    case Template::closing: return {s.v, c / p.tau};
    case Template::stopping_distance:
      if (t.reaction_of) {
        N r = p.tau_1;
        if (*t.reaction_of == ParameterId::tau_reaction) r = p.tau_reaction;
        else if (*t.reaction_of != ParameterId::tau_1) throw std::invalid_argument("a reaction time is tau_1 or tau_reaction");
        return {c, s.v * (r - e) + num::square(s.v) / (N(2) * p.beta)};
      }
      return {c, principle_detail::stopping_distance(p, s.v)};
    case Template::braking_envelope:
      // With b = beta (> 0), as 2 beta c >= v^2: polynomial, so that the
      // premise and its image after a step cancel when expanded.
      if (t.b_is_beta) return {N(2) * p.beta * c, num::square(s.v)};
      return {c, num::square(s.v) / (N(2) * num::lift<N>(t.b))};
    case Template::desired_gap: {
      // Times 2 sqrt(alpha beta) (> 0): no division, so that the template
      // and its image after a step cancel when expanded.
      const N s0 = p.zeta - p.zeta_min, r2 = N(2) * p.sqrt_alpha_beta;
      return {r2 * (s.z - p.zeta_min), num::lift<N>(t.k) * (r2 * (s0 + p.tau * s.v) + s.v * (s.v - s.v_leader))};
    }
    case Template::energy: {
      // 2 alpha level g >= v^2 g + 2 alpha (g^2 + s0^2), times g so that it
      // is polynomial: the same set where g > 0, which the core's box keeps.
      const N g = s.z - p.zeta_min, s0 = p.zeta - p.zeta_min;
      const N two_alpha = N(2) * p.alpha;
      if (t.tilt == Rational(0))
        return {two_alpha * num::lift<N>(t.level) * g, num::square(s.v) * g + two_alpha * (num::square(g) + num::square(s0))};
      const N w = g + s0;
      return {two_alpha * num::lift<N>(t.level) * g * w,
              num::square(s.v) * g * w + two_alpha * (num::square(g) + num::square(s0)) * w -
                  two_alpha * num::lift<N>(t.tilt) * s.v * g * (g - s0)};
    }
  }
  return {c, c};
}

// The obligations of a problem: its principle's, or its question's.
template <class N>
std::vector<Obligation<N>> problem_obligations(const CertifyProblem& pr, const Params<N>& p, const Built<N>& b) {
  if (pr.question == Question::principle) return obligations(pr.principle, p, b.t, pr.options);
  std::vector<Obligation<N>> out;
  const State<N> at = pr.question == Question::initial ? b.t.now : b.t.next_state();
  // For all time every state reached must be defined, not only where the
  // one-step engine looks: I is inductive only if the update is defined on
  // all of it (docs/all-time.md).
  if (pr.question == Question::invariance)
    out.push_back({"defined", "the update is defined at every state of the invariant", {}, true, {}});
  for (PrincipleId id : pr.premises)
    if (auto c = premise_condition(id, p, at)) out.push_back({principle_info(id).name, principle_info(id).premise_form, {}, false, *c,
                                                           premise_reads_upper(id)});
  static const char* template_names[] = {"template-1", "template-2", "template-3", "template-4"};
  if (pr.templates.size() > 4) throw std::invalid_argument("at most 4 templates");
  // For the inductive question a template is quadratic in v(t+e): where the
  // model gives its branches, the template is proved branch by branch, each
  // where its branch is the update.
  static const char* case_names[4][6] = {
      {"template-1 [case 1]", "template-1 [case 2]", "template-1 [case 3]", "template-1 [case 4]", "template-1 [case 5]", "template-1 [case 6]"},
      {"template-2 [case 1]", "template-2 [case 2]", "template-2 [case 3]", "template-2 [case 4]", "template-2 [case 5]", "template-2 [case 6]"},
      {"template-3 [case 1]", "template-3 [case 2]", "template-3 [case 3]", "template-3 [case 4]", "template-3 [case 5]", "template-3 [case 6]"},
      {"template-4 [case 1]", "template-4 [case 2]", "template-4 [case 3]", "template-4 [case 4]", "template-4 [case 5]", "template-4 [case 6]"}};
  const bool by_case = pr.question == Question::invariance && !b.cases.empty() && b.cases.size() <= 6 &&
                       !is_two_step(pr.principle);
  for (std::size_t i = 0; i < pr.templates.size(); ++i) {
    if (!by_case) {
      out.push_back({template_names[i], "the invariant's template", {}, false, template_condition(pr.templates[i], p, at, b.t.e)});
      continue;
    }
    for (std::size_t k = 0; k < b.cases.size(); ++k) {
      Transition<N> t = b.t;
      t.v_next = b.cases[k].value;
      std::vector<Condition<N>> when;
      for (const auto& [lhs, rhs] : b.cases[k].when) when.push_back({lhs, rhs});
      out.push_back({case_names[i][k], "the invariant's template, where v(t+e) is this branch of the update", when,
                     false, template_condition(pr.templates[i], p, t.next_state(), b.t.e)});
    }
  }
  if (pr.question == Question::initial && !pr.initial_premises.empty()) {
    // The initial set is the states where these hold: each conclusion is
    // proved under them.
    std::vector<Condition<N>> assumed;
    for (PrincipleId id : pr.initial_premises)
      if (auto c = premise_condition(id, p, b.t.now)) assumed.push_back(*c);
    for (auto& o : out) o.premises.insert(o.premises.end(), assumed.begin(), assumed.end());
  }
  if (pr.question == Question::invariance) {
    const Box& d = pr.entry_target ? *pr.entry_target : pr.domain;
    auto bound = [&](const char* name, const char* formula, const N& value, Var x, bool upper) {
      // Nothing to stay within at an end that reaches to infinity.
      if (!pr.entry_target && (upper ? pr.unbounded.above : pr.unbounded.below)[static_cast<std::size_t>(vi(x))]) return;
      // Where z holds a gap, the spacing z(t+e) stays within z's own range
      // (then the gap does too, once z(t+e) >= the jam spacing is proved).
      const Range& r = x == Var::z && pr.gap_from ? pr.z_range : d[vi(x)];
      const N edge = num::lift<N>(upper ? r.hi : r.lo);
      out.push_back({name, formula, {}, false, upper ? Condition<N>{edge, value} : Condition<N>{value, edge}});
    };
    bound("stays-v-min", "v(t+e) >= the domain's least v", at.v, Var::v, false);
    bound("stays-v-max", "v(t+e) <= the domain's largest v", at.v, Var::v, true);
    if (!pr.equilibrium_line || pr.entry_target) {
      bound("stays-z-min", "z(t+e) >= the domain's least z", at.z, Var::z, false);
      bound("stays-z-max", "z(t+e) <= the domain's largest z", at.z, Var::z, true);
    }
    if (pr.leader.kind != LeaderClass::stationary) {
      bound("stays-v_leader-min", "v_L(t+e) >= the domain's least v_L", at.v_leader, Var::v_leader, false);
      bound("stays-v_leader-max", "v_L(t+e) <= the domain's largest v_L", at.v_leader, Var::v_leader, true);
    }
  }
  return out;
}

// clearance >= v tau' + v^2/(2 beta), solved for v: v <= -beta tau' +
// sqrt(beta^2 tau'^2 + 2 beta (z - zeta) + v_L^2). Implied by the premise
// (the argument is then >= (v + beta tau')^2 >= 0), so adding it leaves the
// premises' set unchanged; written as the simplified Gipps model writes its
// safe speed, so that its difference with the model's branch cancels.
template <class N> Condition<N> stopping_distance_speed_form(const Params<N>& p, const State<N>& s) {
  return {models::gipps_safe_speed(p, s, p.tau_reaction).root, s.v};
}

template <class N> std::vector<Condition<N>> premise_conditions(const CertifyProblem& pr, const Params<N>& p,
                                                                const Built<N>& b, const Obligation<N>& o) {
  std::vector<Condition<N>> out;
  if (pr.question == Question::initial) return o.premises;  // the premises are what is checked
  // The safe-stopping premise solved for v, v <= sqrt((beta tau')^2 + 2 beta
  // (z - zeta) + v_L^2) - beta tau', is implied by the premise for every
  // model (its root's argument is then >= (v + beta tau')^2): added where it
  // cancels against the model's own branch, the simplified Gipps model's and
  // any custom model's (which may write that branch).
  const bool solved_form = pr.model == ModelId::gipps_simplified || pr.model == ModelId::custom;
  // Entering I from the initial set: nothing of I holds yet.
  const bool assume_invariant = !pr.entry_target;
  if (assume_invariant)
  for (PrincipleId id : pr.premises)
    if (auto c = premise_condition(id, p, b.t.now)) {
      out.push_back(*c);
      if (solved_form && id == PrincipleId::safe_stopping_distance) out.push_back(stopping_distance_speed_form(p, b.t.now));
    }
  for (const auto& c : o.premises) out.push_back(c);
  for (const auto& c : b.leader_conditions) out.push_back(c);
  if (pr.outside_of && pr.question != Question::initial) {
    const Condition<N> inside = template_condition(*pr.outside_of, p, b.t.now, b.t.e);
    out.push_back({inside.rhs, inside.lhs});
  }
  if (pr.gap_from) {  // z itself within its range
    out.push_back({b.t.now.z, num::lift<N>(pr.z_range.lo)});
    out.push_back({num::lift<N>(pr.z_range.hi), b.t.now.z});
  }
  if (pr.question != Question::initial && assume_invariant)
    for (const Template& t : pr.templates) {
      out.push_back(template_condition(t, p, b.t.now, b.t.e));
      if (solved_form && t.kind == Template::stopping_distance && !t.reaction_of) out.push_back(stopping_distance_speed_form(p, b.t.now));
      // The same premise as c >= v^2 / (2 beta): what cancels against a
      // spacing's own step (c(t+e) = c - e v(t+e)) is this form.
      if (t.kind == Template::braking_envelope && t.b_is_beta)
        out.push_back({principle_detail::clearance(p, b.t.now), num::square(b.t.now.v) / (N(2) * p.beta)});
    }
  return out;
}

// Is the update defined at every state, every step e and every dawdling,
// whatever the leader does? True when running the model on symbols shows
// no domain condition and its expression takes square roots of positive
// constants only and divides by nonzero constants only (the Newell
// family: (z - zeta) / tau). Then well-definedness holds for all time from
// any initial set, however far the trajectories go (BDA-Newell's collision
// included). False is no claim: the model may still be defined where its
// trajectories go.
inline bool defined_everywhere(ModelId model, const ParameterSet& parameters) {
  sym::Program program;
  sym::ScopedProgram scope(program);
  using sym::Expr;
  const Params<Expr> p = lift_params<Expr>(parameters);
  const Update<Expr> u = evaluate(model, p, State<Expr>{Expr::variable(0), Expr::variable(1), Expr::variable(2)},
                                  Expr::variable(3), Expr::variable(4));
  if (!certainly(u.defined)) return false;
  for (std::size_t i = 0; i < program.size(); ++i) {
    const sym::Node& n = program.node(static_cast<int>(i));
    if (n.op != sym::Op::div && n.op != sym::Op::sqrt) continue;
    const sym::Node& arg = program.node(n.op == sym::Op::div ? n.args[1] : n.args[0]);
    if (arg.op != sym::Op::constant) return false;
    if (n.op == sym::Op::div ? arg.value == Rational(0) : !(Rational(0) < arg.value)) return false;
  }
  return true;
}

}  // namespace cfcert::problem
