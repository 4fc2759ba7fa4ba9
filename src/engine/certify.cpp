#include "cfcert/engine/certify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <stdexcept>
#include <thread>

#include <Eigen/Eigenvalues>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"
#include "cfcert/number/gradient.hpp"

namespace cfcert {

bool PointCheck::violated() const {
  return certainly(in_domain) && certainly(premises) && certainly_not(holds);
}

namespace {

using Clock = std::chrono::steady_clock;

// Boxes per round of the branch and bound, at most (between rounds the
// deadline is checked; a box costs microseconds to milliseconds).
constexpr std::size_t max_round = 8192;
// The obligations of a principle take turns, each this many boxes at first,
// then twice as many each turn (a violation of any decides the principle).
constexpr std::uint64_t first_turn_boxes = 16;
// Candidates beside premise boundaries and kinks (BoxProcessor::
// edge_points): on boxes at least this large (the geometric mean of the
// sides over the domain's), at most this many surfaces, this many steps.
constexpr double edge_min_size = 1.0 / 64;
constexpr std::size_t edge_limit = 8;
constexpr int edge_iterations = 40;
// A tangent proof in doubles that misses 0 by more than this is not redone
// in exact rationals (BoxProcessor::tangent_at).
constexpr double exact_tangent_slack = 1e-12;
// The tangent tier is tried where the margin, or the margin less a
// premise's, reaches no lower than this on the box.
constexpr double tangent_nearness = 1e-4;

using namespace problem;  // build, problem_obligations, premise_conditions

std::size_t obligation_index(const CertifyProblem& pr, const std::string& name) {
  const auto names = obligation_names(pr);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  throw std::invalid_argument("principle " + std::string(principle_info(pr.principle).name) +
                              " has no obligation \"" + name + "\"");
}

std::vector<RationalInterval> point_values(const Point& pt) {
  std::vector<RationalInterval> x;
  for (const Rational& q : pt) x.emplace_back(q);
  return x;
}

// The parameters are lifted here (square roots at the current precision).
PointCheck check_point_at(const CertifyProblem& pr, std::size_t k, const Point& pt) {
  PointCheck c;
  const auto x = point_values(pt);
  const Params<RationalInterval> p = problem::params_at(pr, x);
  Tri in_domain(true);
  const auto free = free_variables(pr);
  for (int i = 0; i < var_count; ++i)
    if (free[static_cast<std::size_t>(i)] &&
        ((pt[i] < pr.domain[i].lo && !pr.unbounded.below[static_cast<std::size_t>(i)]) ||
         (pr.domain[i].hi < pt[i] && !pr.unbounded.above[static_cast<std::size_t>(i)])))
      in_domain = Tri(false);
  c.in_domain = in_domain;
  const Built<RationalInterval> b = build(pr, p, x);
  const auto obs = problem_obligations(pr, p, b);
  const Obligation<RationalInterval>& o = obs.at(k);
  Tri premises(true);
  for (const auto& cond : premise_conditions(pr, p, b, o)) premises = premises & cond.holds();
  c.premises = premises;
  c.defined = b.defined;
  c.issue = b.issue;
  if (o.definedness) {
    c.holds = b.defined;
    return c;
  }
  if (certainly_not(b.defined)) {
    c.holds = tri_unknown();  // not decided where undefined
    return c;
  }
  c.v_next = b.t.v_next;
  c.z_next = b.t.z_next();
  const auto sides = formula_sides(o);
  c.lhs = sides.left;
  c.rhs = sides.right;
  c.relation = sides.relation;
  c.margin = o.conclusion.lhs - o.conclusion.rhs;
  c.holds = certainly(b.defined) ? o.conclusion.holds() : tri_unknown();
  return c;
}

// A point check that tightens square-root enclosures once if undecided.
PointCheck check_point_tight(const CertifyProblem& pr, std::size_t k, const Point& pt) {
  PointCheck c = check_point_at(pr, k, pt);
  const bool undecided = !c.holds.is_certain() || !c.premises.is_certain() || !c.defined.is_certain();
  if (undecided && certainly(c.in_domain)) {
    ScopedSqrtBits precise(512);
    c = check_point_at(pr, k, pt);
  }
  return c;
}

// ---- the symbolic form of one obligation ---------------------------------

struct CompiledCondition {
  int margin;  // node: lhs - rhs
  bool strict;
  int index;   // in premise_conditions(), which certificates name (bounds of one variable included)
};

struct Compiled {
  sym::Program program;
  std::vector<CompiledCondition> premises;
  int margin = -1;
  // The problem's unbounded ends, less those a premise bounds (the root box
  // then starts at the premise's bound), and the root box they are ends of.
  Unbounded unbounded;
  Box root;
  // The margin as a conjunction: min(b_1, ..., b_k) >= 0 iff every b_i >= 0.
  // Each branch lists ways to prove it: b_i itself, and b_i - p_j for each
  // premise margin p_j (b_i >= p_j >= 0 wherever premise j holds: the
  // S-procedure with multiplier 1, for margins tangent to a premise).
  std::vector<std::vector<int>> branches;
  // Other forms of the same margin, lhs - rhs with a min or max pushed
  // out (c - min(a, b) = max(c - a, c - b): either suffices; c - max(a, b)
  // = min(c - a, c - b): both are needed), each difference expanded so that
  // what cancels does. Each form is a list of branches as above, all
  // needed; any one form proves the box. A margin tangent to its premise
  // through one argument of a min (the time gap a model keeps exactly) is
  // then decided on the whole box, where the expanded margin straddles 0.
  std::vector<std::vector<std::vector<int>>> forms;
  bool definedness = false;
  std::string name, formula;
};

// The forms of a - b, each a conjunction of nodes (all >= 0 imply
// a - b >= 0), at most max_forms of them.
constexpr std::size_t max_forms = 16;
std::vector<std::vector<int>> difference_forms(sym::Program& g, int a, int b, int depth) {
  const sym::Node na = g.node(a), nb = g.node(b);  // copies: g grows below
  std::vector<std::vector<int>> out;
  auto any_of = [&](const std::vector<int>& args, bool args_subtracted) {
    for (int arg : args)
      for (auto& f : difference_forms(g, args_subtracted ? a : arg, args_subtracted ? arg : b, depth + 1))
        if (out.size() < max_forms) out.push_back(std::move(f));
  };
  auto all_of = [&](const std::vector<int>& args, bool args_subtracted) {
    // Every argument's difference, each in any of its forms: the products.
    out = {{}};
    for (int arg : args) {
      const auto f = difference_forms(g, args_subtracted ? a : arg, args_subtracted ? arg : b, depth + 1);
      std::vector<std::vector<int>> next;
      for (const auto& partial : out)
        for (const auto& form : f) {
          if (next.size() == max_forms) break;
          std::vector<int> joined = partial;
          joined.insert(joined.end(), form.begin(), form.end());
          next.push_back(std::move(joined));
        }
      out = std::move(next);
    }
  };
  if (depth < 4 && nb.op == sym::Op::min) any_of(nb.args, true);
  else if (depth < 4 && na.op == sym::Op::max) any_of(na.args, false);
  else if (depth < 4 && nb.op == sym::Op::max) all_of(nb.args, true);
  else if (depth < 4 && na.op == sym::Op::min) all_of(na.args, false);
  else out.push_back({g.expanded_sub(a, b)});
  return out;
}

// After the ways above, each margin less a premise with the nodes that do
// not expand as atoms, where that cancels (the IDM's acceleration in a
// template and its step): appended, so earlier ways keep their places.
template <class Premises>
void add_opaque_ways(sym::Program& g, int b, const Premises& premises, std::vector<int>& ways) {
  for (const auto& cond : premises)
    if (const int w = g.expanded_sub_opaque(b, cond.margin); w >= 0) ways.push_back(w);
}

Compiled compile(const CertifyProblem& pr, std::size_t k, Box& box) {
  Compiled c;
  sym::ScopedProgram scope(c.program);
  using sym::Expr;
  std::vector<Expr> x;
  for (int i = 0; i < var_count; ++i) x.push_back(Expr::variable(i));
  const Params<Expr> p = problem::params_at(pr, x);
  const Built<Expr> b = build(pr, p, x);
  const auto obs = problem_obligations(pr, p, b);
  const Obligation<Expr>& o = obs.at(k);
  c.name = o.name;
  c.formula = o.formula;
  c.definedness = o.definedness;
  if (!o.definedness) {
    c.margin = o.conclusion.margin().id;
    // A margin that is constant once expanded (a state form on the
    // equilibrium line, (zeta + tau v - zeta) / tau - v = 0) is that
    // constant: intervals cannot see the cancellation.
    const int expanded = c.program.expanded_sub(o.conclusion.lhs.id, o.conclusion.rhs.id);
    if (c.program.node(expanded).op == sym::Op::constant) c.margin = expanded;
  }
  // Premises that bound one variable by a constant shrink the box instead
  // of being tested box by box.
  const auto free = free_variables(pr);
  c.unbounded = pr.unbounded;
  int index = -1;
  for (const auto& cond : premise_conditions(pr, p, b, o)) {
    ++index;
    const int m = cond.margin().id;
    const sym::Node& n = c.program.node(m);
    const sym::Program& g = c.program;
    int var = -1;
    bool lower = true;
    Rational bound(0);
    if (n.op == sym::Op::variable) {
      var = n.index;
    } else if (n.op == sym::Op::sub && g.node(n.args[0]).op == sym::Op::variable &&
               g.node(n.args[1]).op == sym::Op::constant) {
      var = g.node(n.args[0]).index;
      bound = g.node(n.args[1]).value;
    } else if (n.op == sym::Op::sub && g.node(n.args[0]).op == sym::Op::constant &&
               g.node(n.args[1]).op == sym::Op::variable) {
      var = g.node(n.args[1]).index;
      bound = g.node(n.args[0]).value;
      lower = false;
    }
    if (var >= 0 && free[static_cast<std::size_t>(var)]) {
      Range& r = box[static_cast<std::size_t>(var)];
      auto& below = c.unbounded.below[static_cast<std::size_t>(var)];
      auto& above = c.unbounded.above[static_cast<std::size_t>(var)];
      if (lower && (r.lo < bound || below)) r.lo = bound, below = false;
      if (!lower && (bound < r.hi || above)) r.hi = bound, above = false;
      if (!cond.strict) continue;  // fully expressed by the box
    }
    c.premises.push_back({m, cond.strict, index});
  }
  reopen_windows(box, c.unbounded);
  c.root = box;
  if (!c.definedness) {
    std::vector<int> parts = {c.margin};
    if (c.program.node(c.margin).op == sym::Op::min) parts = c.program.node(c.margin).args;
    for (int b : parts) {
      std::vector<int> ways = {b};
      for (const auto& cond : c.premises) ways.push_back(c.program.expanded_sub(b, cond.margin));
      add_opaque_ways(c.program, b, c.premises, ways);
      c.branches.push_back(std::move(ways));
    }
    const auto forms = difference_forms(c.program, o.conclusion.lhs.id, o.conclusion.rhs.id, 0);
    // One form of one term is the margin expanded: worth a try only where
    // something cancelled (a Gipps-type template's root squared away).
    if (forms.size() > 1 || forms[0].size() > 1 || forms[0][0] != c.margin)
      for (const auto& form : forms) {
        std::vector<std::vector<int>> branches;
        for (int b : form) {
          std::vector<int> ways = {b};
          for (const auto& cond : c.premises) ways.push_back(c.program.expanded_sub(b, cond.margin));
          add_opaque_ways(c.program, b, c.premises, ways);
          branches.push_back(std::move(ways));
        }
        c.forms.push_back(std::move(branches));
      }
  }
  return c;
}

// ---- one box ---------------------------------------------------------------

enum class Outcome { proved, discarded, undefined, counterexample, split, unresolved };

struct BoxResult {
  Outcome outcome = Outcome::unresolved;
  CoverNode::Kind proof = CoverNode::interval;  // how, when proved
  int split_var = -1;
  Rational cut{0};
  bool partly_undefined = false;
  bool monotone = false;
  std::uint64_t exact_checks = 0;
  std::shared_ptr<const TangentProof> tangent;  // proof tangent
  Box first, second;  // the halves, when split
  std::optional<Counterexample> counterexample;
  std::string reason;
};


Rational mid(const Range& r) { return short_rational_near_middle(r.lo, r.hi); }

class BoxProcessor {
 public:
  BoxProcessor(const CertifyProblem& pr, const Compiled& c, std::size_t k, const Box& initial)
      : pr_(pr), c_(c), k_(k), free_(free_variables(pr)), initial_(initial),
        interval_(c.program), gradient_fast_(c.program), gradient_(c.program), exact_(c.program), hessian_(c.program),
        p_interval_(lift_params<Interval>(pr.parameters)) {
    for (int i = 0; i < var_count; ++i) initial_width_[static_cast<std::size_t>(i)] = to_nearest_double(initial[i].hi - initial[i].lo);
  }

  BoxResult process(const Box& box) {
    BoxResult r;
    // A box at an unbounded end of the window reaches to infinity there:
    // only intervals over the half-line decide it (no exact corner, no
    // derivatives, which see the window alone); its points are real ones.
    bool extended = false;
    const std::vector<Interval> x = extended_enclosure(box, c_.root, c_.unbounded, &extended);
    // Premises.
    std::vector<Interval> values;
    const sym::EvalStatus st = interval_.run(x, values);
    Tri premises(true);
    if (st == sym::EvalStatus::failed) {
      premises = c_.premises.empty() ? Tri(true) : tri_unknown();
    } else {
      for (const auto& cond : c_.premises) {
        const Interval& m = values[static_cast<std::size_t>(cond.margin)];
        premises = premises & (cond.strict ? Tri(m > Interval(0)) : Tri(m >= Interval(0)));
      }
    }
    if (certainly_not(premises)) {
      r.outcome = Outcome::discarded;
      return r;
    }
    // Where is the model defined?
    const Built<Interval> model = build(pr_, pr_.ranged.empty() ? p_interval_ : problem::params_at(pr_, x), x);
    const Tri defined = model.defined;
    std::optional<Point> corner;
    std::array<double, var_count> smear{};
    bool have_smear = false;
    if (c_.definedness) {
      if (certainly(defined)) {
        r.outcome = Outcome::proved;
        r.proof = CoverNode::interval;
        return r;
      }
    } else {
      if (certainly_not(defined)) {
        r.outcome = Outcome::undefined;
        return r;
      }
      std::vector<const std::vector<int>*> pending;
      if (st != sym::EvalStatus::failed) {
        auto proved = [&](int node) { return certainly(values[static_cast<std::size_t>(node)] >= Interval(0)); };
        for (const auto& ways : c_.branches)
          if (std::none_of(ways.begin(), ways.end(), proved)) pending.push_back(&ways);
        for (const auto& form : c_.forms) {
          if (!pending.empty())
            if (std::all_of(form.begin(), form.end(), [&](const std::vector<int>& ways) { return std::any_of(ways.begin(), ways.end(), proved); }))
              pending.clear();
        }
        if (pending.empty()) {
          r.outcome = Outcome::proved;
          r.proof = CoverNode::interval;
          r.partly_undefined = !certainly(defined);
          return r;
        }
      }
      if (certainly(defined) && !extended) {
        const GradientVerdict g = gradient_tier(box, c_.margin, &smear, &have_smear);
        r.exact_checks += g.exact_checks;
        bool proved = g.proved;
        bool monotone = g.monotone;
        r.proof = CoverNode::gradient;
        if (!proved && st != sym::EvalStatus::failed && (pending.size() < c_.branches.size() || c_.branches[0].size() > 1)) {
          // Branch by branch, each in any of its ways.
          proved = true;
          r.proof = CoverNode::branches;
          for (const auto* ways : pending) {
            bool branch = false;
            for (int node : *ways) {
              const GradientVerdict gb = gradient_tier(box, node, nullptr, nullptr);
              r.exact_checks += gb.exact_checks;
              if (gb.proved) {
                branch = true;
                monotone = monotone || gb.monotone;
                break;
              }
            }
            if (!branch) {
              proved = false;
              break;
            }
          }
        }
        if (proved) {
          r.outcome = Outcome::proved;
          r.monotone = monotone;
          return r;
        }
        // Near a tangency: second order about a point of the box.
        // The margin itself reaches far below 0 across a premise's boundary
        // (by the premise's own range), so the nearness is that of its best
        // way, the margin less a premise's.
        double nearest = -std::numeric_limits<double>::infinity();
        if (st != sym::EvalStatus::failed && c_.branches.size() == 1)
          for (int way : c_.branches[0]) nearest = std::max(nearest, values[static_cast<std::size_t>(way)].inf());
        if (st != sym::EvalStatus::failed && c_.branches.size() == 1 && nearest > -tangent_nearness) {
          ++r.exact_checks;
          if ((r.tangent = tangent_tier(box, values))) {
            r.outcome = Outcome::proved;
            r.proof = CoverNode::tangent;
            return r;
          }
        }
        corner = g.corner;
      }
    }
    // Look for a confirmed violation at the worst corner the derivatives
    // point to, and at the middle; without derivatives (a step or an
    // undecided if() in the box), at its lowest and highest corners too:
    // a violation on a thin sliver along a face (a spacing just above a
    // jam spacing) is found there long before the middle reaches it.
    std::vector<Point> candidates;
    if (corner) candidates.push_back(*corner);
    Point centre;
    for (int i = 0; i < var_count; ++i) centre[i] = mid(box[i]);
    candidates.push_back(centre);
    if (!corner && !c_.definedness) {
      Point low, high;
      for (int i = 0; i < var_count; ++i) low[i] = box[i].lo, high[i] = box[i].hi;
      candidates.push_back(low);
      candidates.push_back(high);
    }
    // Past an unbounded end of the window: real points out there, one and
    // 64 window widths beyond it.
    if (extended)
      for (int i = 0; i < var_count; ++i) {
        const auto k = static_cast<std::size_t>(i);
        const Range& root = c_.root[k];
        const Rational w = root.hi - root.lo;
        if (!free_[k] || !(Rational(0) < w)) continue;
        for (const Rational& far : {w, Rational(64) * w}) {
          if (c_.unbounded.below[k] && box[i].lo == root.lo) {
            Point p = centre;
            p[i] = root.lo - far;
            candidates.push_back(p);
          }
          if (c_.unbounded.above[k] && box[i].hi == root.hi) {
            Point p = centre;
            p[i] = root.hi + far;
            candidates.push_back(p);
          }
        }
      }
    for (const Point& pt : candidates) {
      if (!c_.definedness && certainly_not_violated_at(pt)) continue;
      ++r.exact_checks;
      PointCheck check = check_point_tight(pr_, k_, pt);
      const bool confirmed = c_.definedness
                                 ? certainly(check.in_domain) && certainly(check.premises) &&
                                       certainly_not(check.defined)
                                 : check.violated() && certainly(check.defined);
      if (confirmed) {
        r.outcome = Outcome::counterexample;
        r.counterexample = Counterexample{c_.name, c_.formula, pt, std::move(check)};
        return r;
      }
    }
    if (!c_.definedness && st != sym::EvalStatus::failed && scaled_size_of(x) >= edge_min_size) {
      for (const Point& pt : edge_points(box, values)) {
        if (certainly_not_violated_at(pt)) continue;
        ++r.exact_checks;
        PointCheck check = check_point_tight(pr_, k_, pt);
        if (check.violated() && certainly(check.defined)) {
          r.outcome = Outcome::counterexample;
          r.counterexample = Counterexample{c_.name, c_.formula, pt, std::move(check)};
          return r;
        }
      }
    }
    // Split.
    // Over ranging parameters, undecided premises are split where their
    // own derivatives say: a narrow parameter range scaled to its width
    // would otherwise be split as often as the state.
    std::array<double, var_count> premise_smear{};
    bool have_premise_smear = false;
    if (!certainly(premises) && !pr_.ranged.empty() && st != sym::EvalStatus::failed) {
      std::vector<Grad<Interval>> gx(var_count), gvalues;
      for (int i = 0; i < var_count; ++i)
        gx[static_cast<std::size_t>(i)] = free_[static_cast<std::size_t>(i)] && box[i].lo < box[i].hi
                                              ? Grad<Interval>::variable(enclosing_interval(box[i]), static_cast<std::size_t>(i), var_count)
                                              : Grad<Interval>::constant(enclosing_interval(box[i]));
      if (gradient_fast_.run(gx, gvalues) != sym::EvalStatus::failed) {
        for (const auto& cond : c_.premises) {
          const Interval& m = values[static_cast<std::size_t>(cond.margin)];
          if (certainly(m >= Interval(0))) continue;
          const Grad<Interval>& g = gvalues[static_cast<std::size_t>(cond.margin)];
          for (int i = 0; i < var_count; ++i) {
            const Interval d = g.partial(static_cast<std::size_t>(i));
            premise_smear[static_cast<std::size_t>(i)] +=
                std::max(std::fabs(d.inf()), std::fabs(d.sup())) * to_nearest_double(box[i].hi - box[i].lo);
          }
        }
        // The way nearest to proving the margin (less a premise, most often)
        // needs no premise decided: its own spread counts as much, or a box
        // across a premise's edge is cut along the edge for ever while the
        // parameters that keep that way from 0 are never cut.
        if (!c_.definedness && c_.branches.size() == 1 && c_.branches[0].size() > 1) {
          int nearest = -1;
          for (int way : c_.branches[0])
            if (nearest < 0 || values[static_cast<std::size_t>(way)].inf() > values[static_cast<std::size_t>(nearest)].inf()) nearest = way;
          const Grad<Interval>& g = gvalues[static_cast<std::size_t>(nearest)];
          for (int i = 0; i < var_count; ++i) {
            const Interval d = g.partial(static_cast<std::size_t>(i));
            premise_smear[static_cast<std::size_t>(i)] +=
                std::max(std::fabs(d.inf()), std::fabs(d.sup())) * to_nearest_double(box[i].hi - box[i].lo);
          }
        }
        have_premise_smear = true;
      }
    }
    // A box partly undefined (the IDM across z = zeta'): per variable, the
    // halves wholly defined, wholly undefined or outside the premises.
    // Splitting where the most are cuts the edge of the model's domain off
    // in a few cuts, where the widest side would cut along it for ever.
    // Only while the side is wider than 2^-20 of the domain's: beside a
    // boundary point of the domain (z = zeta') every cut leaves a half
    // wholly defined, and the margin may need the other sides cut.
    std::array<int, var_count> settled{};
    bool any_settled = false;
    if (!certainly(defined)) {
      for (int i = 0; i < var_count; ++i) {
        if (!free_[static_cast<std::size_t>(i)] || !(box[i].lo < box[i].hi)) continue;
        const Rational side = box[i].hi - box[i].lo, whole = initial_[i].hi - initial_[i].lo;
        if (side * Rational(1 << 20) < whole) continue;
        const Rational cut = mid(box[i]);
        for (const bool upper : {false, true}) {
          std::vector<Interval> half = x;
          half[static_cast<std::size_t>(i)] = enclosing_interval(upper ? Range{cut, box[i].hi} : Range{box[i].lo, cut});
          const Tri d = build(pr_, pr_.ranged.empty() ? p_interval_ : problem::params_at(pr_, half), half).defined;
          bool discarded = false;  // a premise certainly fails: the half is out of the question
          std::vector<Interval> half_values;
          if (!certainly(premises) && interval_.run(half, half_values) != sym::EvalStatus::failed)
            for (const auto& cond : c_.premises) {
              const Interval& m = half_values[static_cast<std::size_t>(cond.margin)];
              discarded = discarded || certainly_not(cond.strict ? Tri(m > Interval(0)) : Tri(m >= Interval(0)));
            }
          if (certainly(d) || certainly_not(d) || discarded) ++settled[static_cast<std::size_t>(i)], any_settled = true;
        }
      }
    }
    int best = -1;
    double best_score = -1;
    for (int i = 0; i < var_count; ++i) {
      if (!free_[static_cast<std::size_t>(i)] || !(box[i].lo < box[i].hi)) continue;
      const double w = to_nearest_double(box[i].hi - box[i].lo);
      const double w0 = to_nearest_double(initial_[i].hi - initial_[i].lo);
      double score = w0 > 0 ? w / w0 : w;
      // The margin's derivatives say where to split, unless the premises
      // are what is undecided: then the widest scaled side.
      if (have_smear && certainly(premises)) score = smear[static_cast<std::size_t>(i)] + 1e-12 * score;
      else if (have_premise_smear) score = premise_smear[static_cast<std::size_t>(i)] + 1e-12 * score;
      if (any_settled) score = settled[static_cast<std::size_t>(i)] + 1e-3 * std::min(1.0, score);
      if (score > best_score) best_score = score, best = i;
    }
    if (best < 0) {
      r.outcome = Outcome::unresolved;
      r.reason = c_.definedness ? "definedness undecided at a point"
                                : "the margin could not be decided at a point";
      return r;
    }
    const Rational cut = mid(box[best]);
    r.outcome = Outcome::split;
    r.split_var = best;
    r.cut = cut;
    r.first = box;
    r.second = box;
    r.first[best].hi = cut;
    r.second[best].lo = cut;
    if (!certainly(premises)) r.reason = "premises undecided";
    else if (!certainly(defined)) r.reason = c_.definedness ? "definedness undecided" : "partly undefined";
    else r.reason = "margin straddles 0";
    return r;
  }

 private:
  using RI = RationalInterval;

  // A box's size against the domain's: the geometric mean of its sides'
  // ratios (in doubles, from the box's enclosure x), so a sliver is small
  // however long it is.
  double scaled_size_of(const std::vector<Interval>& x) const {
    double log_sum = 0;
    int sides = 0;
    for (int i = 0; i < var_count; ++i) {
      const double w0 = initial_width_[static_cast<std::size_t>(i)];
      if (!free_[static_cast<std::size_t>(i)] || !(w0 > 0)) continue;
      const Interval& xi = x[static_cast<std::size_t>(i)];
      log_sum += std::log(std::max((xi.sup() - xi.inf()) / w0, 1e-300));
      ++sides;
    }
    return sides ? std::exp(log_sum / sides) : 1;
  }

  // Points beside the surfaces where the question changes its form on the
  // box: an undecided premise's boundary (safe stopping: clearance >= B(v)
  // now, not after the step, fails on a sliver along it), and where an
  // undecided min or max switches argument (a jerk across a phase change).
  // From the box's middle along each open side, such a surface is bracketed
  // in doubles (regula falsi); the candidates are a short rational just
  // beside it (on the premise's side; on both sides of a kink) and the
  // bracket's ends themselves. The exact check decides.
  struct Edge {
    int a, b;         // the surface: value(a) - value(b) = 0 (b = -1: value(a) = 0)
    bool both_sides;  // a kink; else a premise, whose side is value >= 0
  };
  std::vector<Point> edge_points(const Box& box, const std::vector<Interval>& box_values) {
    std::vector<Edge> edges;
    for (const auto& cond : c_.premises)
      if (!certainly(box_values[static_cast<std::size_t>(cond.margin)] >= Interval(0))) edges.push_back({cond.margin, -1, false});
    for (std::size_t n = 0; n < c_.program.size() && edges.size() < edge_limit; ++n) {
      const sym::Node& node = c_.program.node(static_cast<int>(n));
      if ((node.op != sym::Op::min && node.op != sym::Op::max) || node.args.size() != 2) continue;
      const Interval &x = box_values[static_cast<std::size_t>(node.args[0])], &y = box_values[static_cast<std::size_t>(node.args[1])];
      if (x.sup() < y.inf() || y.sup() < x.inf()) continue;  // decided on the box
      edges.push_back({node.args[0], node.args[1], true});
    }
    std::vector<Point> out;
    std::vector<double> centre(var_count);
    for (int i = 0; i < var_count; ++i) centre[static_cast<std::size_t>(i)] = to_nearest_double(mid(box[i]));
    std::vector<Interval> xs(var_count), vals;
    auto midpoint = [&](int node) {
      const Interval& m = vals[static_cast<std::size_t>(node)];
      return 0.5 * (m.inf() + m.sup());
    };
    auto eval = [&](const std::vector<double>& at, const Edge& edge) {
      for (int i = 0; i < var_count; ++i) xs[static_cast<std::size_t>(i)] = Interval(at[static_cast<std::size_t>(i)]);
      if (interval_.run(xs, vals) == sym::EvalStatus::failed) return std::numeric_limits<double>::quiet_NaN();
      return edge.b < 0 ? midpoint(edge.a) : midpoint(edge.a) - midpoint(edge.b);
    };
    for (const Edge& edge : edges) {
      for (int i = 0; i < var_count; ++i) {
        if (!free_[static_cast<std::size_t>(i)] || !(box[i].lo < box[i].hi)) continue;
        std::vector<double> at = centre;
        double a = to_nearest_double(box[i].lo), b = to_nearest_double(box[i].hi);
        at[static_cast<std::size_t>(i)] = a;
        double pa = eval(at, edge);
        at[static_cast<std::size_t>(i)] = b;
        double pb = eval(at, edge);
        if (!(pa < 0 && pb >= 0) && !(pb < 0 && pa >= 0)) continue;  // no sign change (or NaN)
        int stale = 0;  // Illinois: halve the value at an end kept twice
        for (int it = 0; it < edge_iterations && std::fabs(b - a) > 1e-13 * (std::fabs(a) + std::fabs(b) + 1); ++it) {
          double t = b - pb * (b - a) / (pb - pa);
          if (!(t > std::min(a, b) && t < std::max(a, b))) t = 0.5 * (a + b);
          at[static_cast<std::size_t>(i)] = t;
          const double pt = eval(at, edge);
          if (std::isnan(pt)) break;
          if ((pt < 0) == (pb < 0)) {
            b = t, pb = pt;
            if (stale == -1) pa *= 0.5;
            stale = -1;
          } else {
            a = t, pa = pt;
            if (stale == 1) pb *= 0.5;
            stale = 1;
          }
        }
        const double inside = pa >= 0 ? a : b, outside = pa >= 0 ? b : a;
        const double step = std::max(std::fabs(inside - outside), 1e-12 * (std::fabs(inside) + 1));
        Point q;
        for (int j = 0; j < var_count; ++j) q[j] = j == i ? Rational(0) : mid(box[j]);
        auto add = [&](double from, double towards) {
          const Rational end = rational_from_double(from), far = rational_from_double(from + (towards > from ? 64 : -64) * step);
          for (const Rational& value : {end < far ? short_rational_near_middle(end, far) : short_rational_near_middle(far, end), end}) {
            if (value < box[i].lo || box[i].hi < value) continue;
            q[i] = value;
            out.push_back(q);
          }
        };
        add(inside, inside + (inside - outside));
        if (edge.both_sides) add(outside, outside + (outside - inside));
      }
    }
    return out;
  }

  // A cheap filter before an exact point check: outward-rounded intervals
  // at the point that already show the margin >= 0 or a premise failing
  // rule the point out; the exact check would only agree.
  bool certainly_not_violated_at(const Point& pt) {
    std::vector<Interval> xs(var_count), vals;
    for (int i = 0; i < var_count; ++i) xs[static_cast<std::size_t>(i)] = num::lift<Interval>(pt[i]);
    if (interval_.run(xs, vals) == sym::EvalStatus::failed) return false;
    if (certainly(vals[static_cast<std::size_t>(c_.margin)] >= Interval(0))) return true;
    for (const auto& cond : c_.premises) {
      const Interval& m = vals[static_cast<std::size_t>(cond.margin)];
      if (certainly_not(cond.strict ? Tri(m > Interval(0)) : Tri(m >= Interval(0)))) return true;
    }
    return false;
  }

  // ---- tangencies (CoverNode::tangent) --------------------------------------
  // The margin m touches 0 on the box, often on the boundary of the one
  // premise p the box straddles: no first-order form decides it. Try
  // g = m - lambda p >= 0 on the whole box by Taylor's theorem about a point
  // q: the box's middle, its faces' middles, and their projections onto
  // p = 0 (where the multiplier lambda = <grad m, grad p> / |grad p|^2 at q
  // cancels the gradient across the premise's boundary).
  std::shared_ptr<const TangentProof> tangent_tier(const Box& box, const std::vector<Interval>& values) {
    std::vector<int> open;
    for (int i = 0; i < var_count; ++i)
      if (free_[static_cast<std::size_t>(i)] && box[i].lo < box[i].hi) open.push_back(i);
    if (open.empty() || open.size() > 6) return nullptr;
    int premise = -1;
    for (std::size_t k = 0; k < c_.premises.size(); ++k) {
      const Interval& m = values[static_cast<std::size_t>(c_.premises[k].margin)];
      if (certainly(c_.premises[k].strict ? m > Interval(0) : m >= Interval(0))) continue;
      if (premise >= 0) return nullptr;  // two undecided premises
      premise = static_cast<int>(k);
    }
    std::vector<Point> bases;
    Point centre;
    for (int i = 0; i < var_count; ++i) centre[i] = box[i].lo < box[i].hi ? mid(box[i]) : box[i].lo;
    bases.push_back(centre);
    for (int i : open)
      for (const Rational& edge : {box[i].lo, box[i].hi}) {
        Point b = centre;
        b[i] = edge;
        bases.push_back(b);
      }
    std::vector<Point> points;
    auto add = [&](const Point& q) {
      if (std::find(points.begin(), points.end(), q) == points.end()) points.push_back(q);
    };
    for (const Point& b : bases) {
      if (premise >= 0)
        for (std::size_t s = 0; s < open.size(); ++s)
          if (auto q = project(box, open, b, c_.premises[static_cast<std::size_t>(premise)].margin, s)) add(*q);
      add(b);
    }
    // The second derivatives over the box, once for every point, in
    // outward-rounded doubles (the bounds are exact doubles, so the
    // factorization below stays short).
    using H2 = Grad<Grad<Interval>>;
    const std::size_t n = open.size();
    std::vector<H2> x(var_count), hv;
    for (int i = 0; i < var_count; ++i)
      x[static_cast<std::size_t>(i)] = H2::constant(Grad<Interval>::constant(enclosing_interval(box[i])));
    for (std::size_t s = 0; s < n; ++s) {
      H2 v{Grad<Interval>::variable(enclosing_interval(box[open[s]]), s, n),
           std::vector<Grad<Interval>>(n, Grad<Interval>::constant(Interval(0)))};
      v.d[s] = Grad<Interval>::constant(Interval(1));
      x[static_cast<std::size_t>(open[s])] = v;
    }
    sym::Branches branches;
    try {
      if (hessian_.run(x, hv, &branches) != sym::EvalStatus::ok) return nullptr;
    } catch (const std::domain_error&) {
      return nullptr;
    }
    branches.mode = sym::Branches::replay;
    for (const Point& q : points)
      if (auto proof = tangent_at(box, open, q, premise, hv, branches)) return proof;
    return nullptr;
  }

  // Exact values and gradients (in the open variables) at a point.
  bool point_gradients(const std::vector<int>& open, const Point& q, std::vector<Grad<RI>>& out,
                       sym::Branches* branches = nullptr) const {
    std::vector<Grad<RI>> x(var_count);
    for (int i = 0; i < var_count; ++i) x[static_cast<std::size_t>(i)] = Grad<RI>::constant(RI(q[i]));
    for (std::size_t s = 0; s < open.size(); ++s)
      x[static_cast<std::size_t>(open[s])] = Grad<RI>::variable(RI(q[open[s]]), s, open.size());
    try {
      return gradient_.run(x, out, branches) == sym::EvalStatus::ok;
    } catch (const std::domain_error&) {
      return false;
    }
  }

  // b moved onto p = 0 along the open variable `slot` (Newton in doubles,
  // then the shortest rational within 1e-12 of it, so that a linear p
  // lands on its exact root), within the box.
  std::optional<Point> project(const Box& box, const std::vector<int>& open, Point q, int pnode, std::size_t slot) const {
    const int i = open[slot];
    double x = to_nearest_double(q[i]);
    std::vector<Grad<Interval>> at(var_count), g;
    for (int round = 0; round < 6; ++round) {
      for (int k = 0; k < var_count; ++k) at[static_cast<std::size_t>(k)] = Grad<Interval>::constant(num::lift<Interval>(q[k]));
      at[static_cast<std::size_t>(i)] = Grad<Interval>::variable(Interval(x), 0, 1);
      try {
        if (gradient_fast_.run(at, g) == sym::EvalStatus::failed) return std::nullopt;
      } catch (const std::domain_error&) {
        return std::nullopt;
      }
      const Grad<Interval>& p = g[static_cast<std::size_t>(pnode)];
      const double value = (p.v.inf() + p.v.sup()) / 2, slope = (p.partial(0).inf() + p.partial(0).sup()) / 2;
      if (!std::isfinite(value) || !std::isfinite(slope) || slope == 0) return std::nullopt;
      const double next = x - value / slope;
      if (!std::isfinite(next)) return std::nullopt;
      const bool done = std::fabs(next - x) <= 1e-15 * std::max(1.0, std::fabs(x));
      x = next;
      if (done) break;
    }
    const double tol = 1e-12 * std::max(1.0, std::fabs(x));
    Rational r = short_rational_near_middle(rational_from_double(x - tol), rational_from_double(x + tol));
    if (r < box[i].lo) r = box[i].lo;
    if (box[i].hi < r) r = box[i].hi;
    q[i] = r;
    return q;
  }

  std::shared_ptr<const TangentProof> tangent_at(const Box& box, const std::vector<int>& open, const Point& q,
                                                 int premise, const std::vector<Grad<Grad<Interval>>>& hv,
                                                 sym::Branches& branches) const {
    const int pnode = premise < 0 ? -1 : c_.premises[static_cast<std::size_t>(premise)].margin;
    // The margin and premise at q in outward-rounded doubles first (enough
    // wherever g(q) is not 0), then exactly.
    {
      std::vector<Grad<Interval>> x(var_count), at;
      for (int i = 0; i < var_count; ++i) x[static_cast<std::size_t>(i)] = Grad<Interval>::constant(num::lift<Interval>(q[i]));
      for (std::size_t s = 0; s < open.size(); ++s)
        x[static_cast<std::size_t>(open[s])] = Grad<Interval>::variable(num::lift<Interval>(q[open[s]]), s, open.size());
      bool ok = false;
      try {
        ok = gradient_fast_.run(x, at, &branches) == sym::EvalStatus::ok;
      } catch (const std::domain_error&) {
      }
      auto exact = [&](int node) {
        Grad<RI> g;
        if (node < 0) return g;
        const Grad<Interval>& d = at[static_cast<std::size_t>(node)];
        auto to = [](const Interval& y) { return RI(rational_from_double(y.inf()), rational_from_double(y.sup())); };
        g.v = to(d.v);
        for (std::size_t s = 0; s < open.size(); ++s) g.d.push_back(to(d.partial(s)));
        return g;
      };
      auto finite = [&](int node) {
        if (node < 0) return true;
        const Grad<Interval>& d = at[static_cast<std::size_t>(node)];
        bool f = std::isfinite(d.v.inf()) && std::isfinite(d.v.sup());
        for (std::size_t s = 0; s < open.size(); ++s) f = f && std::isfinite(d.partial(s).inf()) && std::isfinite(d.partial(s).sup());
        return f;
      };
      if (ok && finite(c_.margin) && finite(pnode)) {
        double closest = -std::numeric_limits<double>::infinity();
        if (auto proof = tangent_with(box, open, q, premise, hv, exact(c_.margin), exact(pnode), &closest)) return proof;
        // The exact values at q change the bound only by the doubles'
        // rounding (the second derivatives are the same): worth it only
        // where the bound missed 0 by about that.
        if (closest < -exact_tangent_slack) return nullptr;
      }
    }
    std::vector<Grad<RI>> at;
    if (!point_gradients(open, q, at, &branches)) return nullptr;
    return tangent_with(box, open, q, premise, hv, at[static_cast<std::size_t>(c_.margin)],
                        pnode < 0 ? Grad<RI>() : at[static_cast<std::size_t>(pnode)]);
  }

  // m, p: the margin and the premise (if any) with their gradients at q.
  std::shared_ptr<const TangentProof> tangent_with(const Box& box, const std::vector<int>& open, const Point& q,
                                                   int premise, const std::vector<Grad<Grad<Interval>>>& hv,
                                                   const Grad<RI>& m, const Grad<RI>& p, double* closest = nullptr) const {
    const std::size_t n = open.size();
    const int pnode = premise < 0 ? -1 : c_.premises[static_cast<std::size_t>(premise)].margin;
    auto second = [&](int node, std::size_t i, std::size_t j) {
      return hv[static_cast<std::size_t>(node)].partial(i).partial(j);
    };
    for (int node : {c_.margin, pnode})
      for (std::size_t i = 0; node >= 0 && i < n; ++i)
        for (std::size_t j = 0; j < n; ++j)
          if (!std::isfinite(second(node, i, j).inf()) || !std::isfinite(second(node, i, j).sup())) return nullptr;
    {
      // The screen first, with lambda in doubles.
      double num = 0, den = 0;
      for (std::size_t s = 0; pnode >= 0 && s < n; ++s) {
        num += mid_of(m.partial(s)) * mid_of(p.partial(s));
        den += mid_of(p.partial(s)) * mid_of(p.partial(s));
      }
      const double lambda_estimate = pnode >= 0 && den > 0 ? std::max(0.0, num / den) : 0;
      if (!bound_may_hold_in_doubles(box, open, q, pnode, second, m, p, lambda_estimate)) return nullptr;
    }
    Rational lambda(0);
    if (pnode >= 0) {
      RI num(0), den(0);
      for (std::size_t s = 0; s < n; ++s) {
        num = num + m.partial(s) * p.partial(s);
        den = den + num::square(p.partial(s));
      }
      if (!certainly(den > RI(0))) return nullptr;
      const RI l = num / den;
      lambda = l.lower() == l.upper() ? l.lower() : short_rational_near_middle(l.lower(), l.upper());
      if (lambda < Rational(0)) lambda = Rational(0);
    }
    std::vector<std::vector<Rational>> centre(n, std::vector<Rational>(n)), radius(n, std::vector<Rational>(n));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        auto exact = [](const Interval& y) { return RI(rational_from_double(y.inf()), rational_from_double(y.sup())); };
        RI h = exact(second(c_.margin, i, j)), t = exact(second(c_.margin, j, i));
        if (pnode >= 0)
          h = h - RI(lambda) * exact(second(pnode, i, j)), t = t - RI(lambda) * exact(second(pnode, j, i));
        const Rational lo = std::min(h.lower(), t.lower()), hi = std::max(h.upper(), t.upper());
        centre[i][j] = (lo + hi) / Rational(2);
        radius[i][j] = (hi - lo) / Rational(2);
      }
    Rational rho(0);
    for (std::size_t i = 0; i < n; ++i) {
      Rational row(0);
      for (std::size_t j = 0; j < n; ++j) row = row + radius[i][j];
      if (rho < row) rho = row;
    }
    Eigen::MatrixXd hc(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        hc(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = to_nearest_double(centre[i][j]);
    const double least = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hc, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (!std::isfinite(least)) return nullptr;
    // Gradient of g at q.
    std::vector<RI> grad(n);
    RI value = m.v;
    for (std::size_t s = 0; s < n; ++s) grad[s] = m.partial(s);
    if (pnode >= 0) {
      value = value - RI(lambda) * p.v;
      for (std::size_t s = 0; s < n; ++s) grad[s] = grad[s] - RI(lambda) * p.partial(s);
    }
    for (double share : {0.9, 0.5, 1.1, 2.0}) {
      if ((least > 0) != (share < 1)) continue;
      const Rational shifted = rational_from_double(share * least);  // mu + rho
      if (!positive_definite(centre, shifted)) continue;
      // A short mu at most shifted - rho keeps centre - (mu + rho) I definite.
      const Rational exact_mu = shifted - rho;
      const Rational slack = (exact_mu < Rational(0) ? -exact_mu : exact_mu) / Rational(1000);
      const Rational mu = slack == Rational(0) ? exact_mu : short_rational_near_middle(exact_mu - slack, exact_mu);
      Rational bound = value.lower();
      for (std::size_t s = 0; s < n; ++s) {
        const Range& r = box[open[s]];
        bound = bound + least_of_quadratic(grad[s], mu, r.lo - q[open[s]], r.hi - q[open[s]]);
      }
      if (closest) *closest = std::max(*closest, to_nearest_double(bound));
      if (Rational(0) <= bound) {
        auto proof = std::make_shared<TangentProof>();
        proof->premise = premise < 0 ? -1 : c_.premises[static_cast<std::size_t>(premise)].index;
        proof->lambda = lambda;
        proof->mu = mu;
        for (int i : open) proof->at.push_back({i, q[i]});
        return proof;
      }
    }
    return nullptr;
  }

  // The middle of an exact enclosure, as a double (for the screen below).
  static double mid_of(const RI& y) { return 0.5 * (to_nearest_double(y.lower()) + to_nearest_double(y.upper())); }

  // The bound below in plain doubles, as a screen: the exact computation
  // (rational Hessian bounds, an exact LDL^T) is done only where this comes
  // within rounding of a proof. A screen only: it decides nothing proved.
  template <class Second>
  bool bound_may_hold_in_doubles(const Box& box, const std::vector<int>& open, const Point& q, int pnode,
                                 const Second& second, const Grad<RI>& m, const Grad<RI>& p, double lambda) const {
    const std::size_t n = open.size();
    Eigen::MatrixXd hc(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    double rho = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double row = 0;
      for (std::size_t j = 0; j < n; ++j) {
        double lo = std::min(second(c_.margin, i, j).inf(), second(c_.margin, j, i).inf());
        double hi = std::max(second(c_.margin, i, j).sup(), second(c_.margin, j, i).sup());
        if (pnode >= 0) {
          const double plo = std::min(second(pnode, i, j).inf(), second(pnode, j, i).inf());
          const double phi = std::max(second(pnode, i, j).sup(), second(pnode, j, i).sup());
          lo -= lambda * phi, hi -= lambda * plo;
        }
        hc(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = 0.5 * (lo + hi);
        row += 0.5 * (hi - lo);
      }
      rho = std::max(rho, row);
    }
    const double least = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(hc, Eigen::EigenvaluesOnly).eigenvalues()(0);
    if (!std::isfinite(least)) return false;
    const double value = mid_of(m.v) - (pnode >= 0 ? lambda * mid_of(p.v) : 0);
    double best = -std::numeric_limits<double>::infinity();
    for (double share : {0.9, 0.5, 1.1, 2.0}) {
      if ((least > 0) != (share < 1)) continue;
      const double mu = share * least - rho;
      double bound = value;
      for (std::size_t s = 0; s < n; ++s) {
        const double g = mid_of(m.partial(s)) - (pnode >= 0 ? lambda * mid_of(p.partial(s)) : 0);
        const double lo = to_nearest_double(box[open[s]].lo - q[open[s]]), hi = to_nearest_double(box[open[s]].hi - q[open[s]]);
        double low = std::min(g * lo + mu * lo * lo / 2, g * hi + mu * hi * hi / 2);
        if (mu > 0 && lo < -g / mu && -g / mu < hi) low = std::min(low, -g * g / (2 * mu));
        bound += low;
      }
      best = std::max(best, bound);
    }
    return best >= -1e-9 * (1 + std::fabs(value));
  }

  // Is A - shift I positive definite? Exact LDL^T: every pivot > 0.
  static bool positive_definite(const std::vector<std::vector<Rational>>& a, const Rational& shift) {
    const std::size_t n = a.size();
    std::vector<std::vector<Rational>> l(n, std::vector<Rational>(n, Rational(0)));
    std::vector<Rational> d(n, Rational(0));
    for (std::size_t i = 0; i < n; ++i) {
      Rational pivot = a[i][i] - shift;
      for (std::size_t j = 0; j < i; ++j) pivot = pivot - l[i][j] * l[i][j] * d[j];
      if (!(Rational(0) < pivot)) return false;
      d[i] = pivot;
      for (std::size_t r = i + 1; r < n; ++r) {
        Rational s = a[r][i];
        for (std::size_t j = 0; j < i; ++j) s = s - l[r][j] * l[i][j] * d[j];
        l[r][i] = s / pivot;
      }
    }
    return true;
  }

  // min of a t + mu t^2 / 2 over t in [lo, hi] and a in the enclosure.
  static Rational least_of_quadratic(const RI& a, const Rational& mu, const Rational& lo, const Rational& hi) {
    Rational best(0);
    bool first = true;
    for (const Rational& slope : {a.lower(), a.upper()}) {
      std::vector<Rational> ts = {lo, hi};
      if (Rational(0) < mu) {
        const Rational t = -slope / mu;
        if (lo < t && t < hi) ts.push_back(t);
      }
      for (const Rational& t : ts) {
        const Rational v = slope * t + mu * t * t / Rational(2);
        if (first || v < best) best = v, first = false;
      }
    }
    return best;
  }

  struct GradientVerdict {
    bool proved = false, monotone = false;
    bool near_tangent = false, near_zero_derivative = false;  // worth an exact retry
    std::optional<Point> corner;
    std::uint64_t exact_checks = 0;
  };

  // Exact forward derivatives: fix every variable in which the margin is
  // monotone at its minimizing end, repeat on the face, and decide a
  // corner exactly; otherwise try the mean-value form on the face.
  // Forward derivatives, first in doubles (fast), then, where that fails
  // near a tangency or a derivative that may be exactly 0, in exact
  // rationals: fix every variable in which the margin is monotone at its
  // minimizing end, repeat on the face, and decide a corner; otherwise try
  // the mean-value form on the face.
  GradientVerdict gradient_tier(const Box& box, int target, std::array<double, var_count>* smear, bool* have_smear) {
    GradientVerdict fast = gradient_tier_in<Interval>(box, target, smear, have_smear, gradient_fast_, interval_);
    if (fast.proved || !(fast.near_tangent || fast.near_zero_derivative)) return fast;
    GradientVerdict exact = gradient_tier_in<RationalInterval>(box, target, nullptr, nullptr, gradient_, exact_);
    exact.exact_checks += fast.exact_checks;
    if (!exact.corner) exact.corner = fast.corner;
    return exact;
  }

  static Interval make_range(const Range& r, Interval*) { return enclosing_interval(r); }
  static RationalInterval make_range(const Range& r, RationalInterval*) { return RationalInterval(r.lo, r.hi); }

  template <class C>
  GradientVerdict gradient_tier_in(const Box& box, int target, std::array<double, var_count>* smear, bool* have_smear,
                                   const sym::Evaluator<Grad<C>>& gev, const sym::Evaluator<C>& pev) {
    GradientVerdict out;
    Box face = box;
    std::vector<Grad<C>> x(var_count);
    std::vector<Grad<C>> values;
    Grad<C> g;
    bool any_fixed = false;
    const C zero(0);
    // Derivative slots only for the box's open sides (slot_of[i], -1 for
    // none): every operation on a gradient costs one step per slot.
    std::array<int, var_count> slot_of{};
    auto partial = [&](int i) { return slot_of[static_cast<std::size_t>(i)] < 0 ? zero : g.partial(static_cast<std::size_t>(slot_of[static_cast<std::size_t>(i)])); };
    for (int round = 0; round <= var_count; ++round) {
      std::size_t open = 0;
      for (int i = 0; i < var_count; ++i)
        slot_of[static_cast<std::size_t>(i)] = free_[static_cast<std::size_t>(i)] && face[i].lo < face[i].hi ? static_cast<int>(open++) : -1;
      for (int i = 0; i < var_count; ++i) {
        const C range = make_range(face[i], static_cast<C*>(nullptr));
        const int slot = slot_of[static_cast<std::size_t>(i)];
        x[static_cast<std::size_t>(i)] = slot >= 0 ? Grad<C>::variable(range, static_cast<std::size_t>(slot), open)
                                                   : Grad<C>::constant(range);
      }
      if (gev.run(x, values) == sym::EvalStatus::failed) return out;
      g = values[static_cast<std::size_t>(target)];
      if (certainly(g.v >= zero)) {
        out.proved = true;
        out.monotone = any_fixed;
        return out;
      }
      if (round == 0 && smear) {
        *have_smear = true;
        for (int i = 0; i < var_count; ++i) {
          const C d = partial(i);
          const double mag = std::max(std::fabs(num::lower(d)), std::fabs(num::upper(d)));
          (*smear)[static_cast<std::size_t>(i)] = mag * to_nearest_double(box[i].hi - box[i].lo);
        }
      }
      bool fixed = false;
      for (int i = 0; i < var_count; ++i) {
        if (!free_[static_cast<std::size_t>(i)] || !(face[i].lo < face[i].hi)) continue;
        const C d = partial(i);
        if (certainly(d >= zero)) face[i].hi = face[i].lo, fixed = true;
        else if (certainly(d <= zero)) face[i].lo = face[i].hi, fixed = true;
        else {
          // Straddling 0 by rounding only: the exact sign may be certain.
          const double lo = -num::lower(d), hi = num::upper(d);
          if (std::min(lo, hi) <= 1e-9 * std::max(lo, hi) + 1e-300) out.near_zero_derivative = true;
        }
      }
      if (!fixed) break;
      any_fixed = true;
    }
    out.near_tangent = num::lower(g.v) > -1e-7;
    bool point = true;
    for (int i = 0; i < var_count; ++i)
      if (free_[static_cast<std::size_t>(i)] && face[i].lo < face[i].hi) point = false;
    Point c;
    for (int i = 0; i < var_count; ++i) c[i] = point ? face[i].lo : mid(face[i]);
    if (any_fixed) out.corner = c;
    if (point) return out;  // the corner's value was < 0 or undecided: a candidate
    // Mean-value form on the face: g(X) in g(c) + sum g_i(X) (X_i - c_i).
    std::vector<C> xc;
    for (int i = 0; i < var_count; ++i) xc.push_back(num::lift<C>(c[i]));
    std::vector<C> vc;
    ++out.exact_checks;
    if (pev.run(xc, vc) == sym::EvalStatus::failed) return out;
    C mv = vc[static_cast<std::size_t>(target)];
    for (int i = 0; i < var_count; ++i) {
      if (!free_[static_cast<std::size_t>(i)] || !(face[i].lo < face[i].hi)) continue;
      Range offset{face[i].lo - c[i], face[i].hi - c[i]};
      mv = mv + partial(i) * make_range(offset, static_cast<C*>(nullptr));
    }
    if (certainly(mv >= zero)) out.proved = true;
    return out;
  }

  const CertifyProblem& pr_;
  const Compiled& c_;
  std::size_t k_;
  std::array<bool, var_count> free_;
  Box initial_;
  std::array<double, var_count> initial_width_{};
  sym::Evaluator<Interval> interval_;
  sym::Evaluator<Grad<Interval>> gradient_fast_;
  sym::Evaluator<Grad<RationalInterval>> gradient_;
  sym::Evaluator<RationalInterval> exact_;
  sym::Evaluator<Grad<Grad<Interval>>> hessian_;
  Params<Interval> p_interval_;  // without ranging parameters
};

// Relative size of a box: its largest side over the domain's.
double scaled_size(const Box& b, const Box& initial, const std::array<bool, var_count>& free) {
  double s = 0;
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const double w0 = to_nearest_double(initial[i].hi - initial[i].lo);
    if (w0 > 0) s = std::max(s, to_nearest_double(b[i].hi - b[i].lo) / w0);
  }
  return s;
}

struct ObligationRun {
  ObligationResult result;
  std::optional<Counterexample> counterexample;
  std::vector<UnresolvedBox> unresolved;
  std::uint64_t unresolved_total = 0;
  bool vacuous = false;
  bool skipped = false;  // not run, because another obligation was violated
};

// The search for one obligation, resumable: advance() processes boxes in
// breadth-first order up to a box count, so obligations can take turns on
// growing budgets without redoing work.
class ObligationSearch {
 public:
  ObligationSearch(const CertifyProblem& pr, std::size_t k, unsigned threads, bool record_cover)
      : pr_(pr), free_(free_variables(pr)), threads_(threads) {
    record_ = record_cover;
    Box box = pr.domain;
    compiled_ = std::make_unique<Compiled>(compile(pr, k, box));
    run_.result.name = compiled_->name;
    run_.result.formula = compiled_->formula;
    for (int i = 0; i < var_count; ++i)
      if (free_[static_cast<std::size_t>(i)] && box[i].hi < box[i].lo) run_.vacuous = true;
    if (run_.vacuous) return;
    for (unsigned t = 0; t < threads_; ++t)
      processors_.push_back(std::make_unique<BoxProcessor>(pr, *compiled_, k, pr.domain));
    // Each box carries why its parent was split, so that unresolved boxes
    // say what was undecided, not just that the budget ran out.
    pending_.push_back({box, "not examined", 0, new_node()});
  }

  bool finished() const { return run_.vacuous || run_.counterexample || pending_.empty(); }
  bool violated() const { return run_.counterexample.has_value(); }
  std::uint64_t boxes() const { return run_.result.stats.boxes; }

  // Processes boxes until `box_limit` boxes in all, a violation, or the
  // deadline (checked between rounds).
  void advance(std::uint64_t box_limit, int max_depth, bool use_deadline, Clock::time_point deadline,
               ProgressCounters* progress) {
    const auto start = Clock::now();
    CertifyStats& st = run_.result.stats;
    while (!finished() && st.boxes < box_limit) {
      if (use_deadline && Clock::now() > deadline) {
        timed_out_ = true;
        break;
      }
      // The next round: the pending boxes in order, as many as the limit allows.
      // At most max_round boxes, so that the deadline is looked at often
      // enough; the rest stay pending ahead of this round's children.
      std::size_t take = std::min<std::size_t>({pending_.size(), static_cast<std::size_t>(box_limit - st.boxes), max_round});
      std::vector<BoxResult> results(take);
      auto work = [&](unsigned t) {
        for (std::size_t i = t; i < take; i += threads_)
          if (pending_[i].depth <= max_depth) results[i] = processors_[t]->process(pending_[i].box);
      };
      if (threads_ == 1 || take < 2) {
        for (unsigned t = 0; t < threads_; ++t) work(t);
      } else {
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < threads_; ++t) pool.emplace_back(work, t);
        work(0);
        for (auto& th : pool) th.join();
      }
      count_progress(&ProgressCounters::boxes, progress, take);
      std::vector<Pending> next;
      const Counterexample* best = nullptr;
      for (std::size_t i = 0; i < take; ++i) {
        Pending& from = pending_[i];
        if (from.depth > max_depth) {
          leftover_.push_back({from.box, from.why + "; depth limit reached"});
          continue;
        }
        ++st.boxes;
        st.depth = std::max(st.depth, from.depth);
        BoxResult& r = results[i];
        st.exact_checks += r.exact_checks;
        switch (r.outcome) {
          case Outcome::proved:
            set_node(from.node, {r.proof, -1, Rational(0), r.tangent});
            ++st.proved;
            if (r.partly_undefined) ++st.partly_undefined;
            if (r.monotone) ++st.monotone_decisions;
            break;
          case Outcome::discarded:
            set_node(from.node, {CoverNode::discarded, -1, Rational(0), nullptr});
            ++st.discarded;
            break;
          case Outcome::undefined:
            set_node(from.node, {CoverNode::undefined, -1, Rational(0), nullptr});
            ++st.undefined;
            break;
          case Outcome::counterexample:
            // The most violating of the round (the first among equals).
            if (!best || (!compiled_->definedness &&
                          r.counterexample->check.margin.upper() < best->check.margin.upper()))
              best = &*r.counterexample;
            break;
          case Outcome::split:
            ++st.split;
            set_node(from.node, {CoverNode::split, r.split_var, r.cut});
            if (record_) {
              tree_[from.node].first = new_node();
              tree_[from.node].second = new_node();
            }
            next.push_back({std::move(r.first), r.reason, from.depth + 1, record_ ? tree_[from.node].first : 0});
            next.push_back({std::move(r.second), r.reason, from.depth + 1, record_ ? tree_[from.node].second : 0});
            break;
          case Outcome::unresolved: leftover_.push_back({from.box, r.reason}); break;
        }
      }
      if (best) {
        run_.counterexample = *best;
        run_.result.verdict = Verdict::violated;
      }
      // Unprocessed boxes first, then the children: breadth first.
      pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(take));
      for (auto& n : next) pending_.push_back(std::move(n));
    }
    st.seconds += std::chrono::duration<double>(Clock::now() - start).count();
  }

  ObligationRun result() {
    ObligationRun run = run_;
    if (record_ && finished() && !run.counterexample && leftover_.empty()) run.result.cover = run.vacuous ? Cover{} : preorder();
    if (run.counterexample || run.vacuous) return run;
    std::vector<std::pair<Box, std::string>> left = leftover_;
    const char* cause = timed_out_ ? "; time limit reached" : "; box budget spent";
    for (const auto& p : pending_) left.push_back({p.box, p.why + cause});
    if (left.empty()) return run;
    run.result.verdict = Verdict::inconclusive;
    run.unresolved_total = left.size();
    std::stable_sort(left.begin(), left.end(), [&](const auto& a, const auto& b) {
      return scaled_size(a.first, pr_.domain, free_) < scaled_size(b.first, pr_.domain, free_);
    });
    for (std::size_t i = 0; i < left.size() && i < unresolved_shown; ++i)
      run.unresolved.push_back({left[i].first, left[i].second});
    return run;
  }

 private:
  struct Pending {
    Box box;
    std::string why;
    int depth;
    std::size_t node;  // in tree_, when recording
  };
  struct TreeNode {
    CoverNode node;
    std::size_t first = 0, second = 0;  // children of a split
  };
  std::size_t new_node() {
    if (!record_) return 0;
    tree_.push_back({});
    return tree_.size() - 1;
  }
  void set_node(std::size_t i, const CoverNode& n) {
    if (record_) tree_[i].node = n;
  }
  // The tree in preorder: a split, its first subtree, its second.
  Cover preorder() const {
    Cover out;
    out.reserve(tree_.size());
    std::vector<std::size_t> stack = {0};
    while (!stack.empty()) {
      const TreeNode& t = tree_[stack.back()];
      stack.pop_back();
      out.push_back(t.node);
      if (t.node.kind == CoverNode::split) stack.push_back(t.second), stack.push_back(t.first);
    }
    return out;
  }
  bool record_ = false;
  std::vector<TreeNode> tree_;
  const CertifyProblem& pr_;
  std::array<bool, var_count> free_;
  unsigned threads_;
  std::unique_ptr<Compiled> compiled_;
  std::vector<std::unique_ptr<BoxProcessor>> processors_;
  std::deque<Pending> pending_;
  std::vector<std::pair<Box, std::string>> leftover_;
  ObligationRun run_;
  bool timed_out_ = false;
};

}  // namespace

std::vector<SymbolicObligation> symbolic_obligations(const CertifyProblem& problem) {
  std::vector<SymbolicObligation> out;
  const std::size_t count = obligation_names(problem).size();
  for (std::size_t k = 0; k < count; ++k) {
    SymbolicObligation o;
    o.box = problem.domain;
    Compiled c = compile(problem, k, o.box);
    o.name = c.name;
    o.margin = c.definedness ? -1 : c.margin;
    for (const auto& p : c.premises) o.premises.push_back({p.margin, p.strict});
    o.program = std::move(c.program);
    out.push_back(std::move(o));
  }
  return out;
}

PointCheck check_point(const CertifyProblem& problem, const std::string& obligation, const Point& point) {
  return check_point_tight(problem, obligation_index(problem, obligation), point);
}

CertifyResult certify(const CertifyProblem& problem, const CertifyBudget& budget) {
  for (int i = 0; i < var_count; ++i)
    if (problem.domain[i].hi < problem.domain[i].lo)
      throw std::invalid_argument(std::string("domain of ") + var_name(static_cast<Var>(i)) + " is inverted");
  if (problem.principle == PrincipleId::maximum_speed && problem.options.maximum_speed_constraints.empty())
    throw std::invalid_argument("maximum-speed needs at least one constraint");
  CertifyResult out;
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(budget.time_limit > 0 ? budget.time_limit : 0));
  const std::size_t count = obligation_names(problem).size();
  // A violation of any obligation decides the principle, so the
  // obligations take turns on doubling budgets (16 boxes, 32, ... up to
  // the whole budget), resuming where they stopped, until one is violated.
  const unsigned threads = std::max(1u, budget.threads ? budget.threads : std::thread::hardware_concurrency());
  std::vector<std::unique_ptr<ObligationSearch>> searches;
  for (std::size_t k = 0; k < count; ++k) searches.push_back(std::make_unique<ObligationSearch>(problem, k, threads, budget.record_cover));
  bool violated = false;
  for (std::uint64_t stage = first_turn_boxes;; stage *= 2) {
    const std::uint64_t limit = std::min(stage, budget.max_boxes);
    for (std::size_t k = 0; k < count && !violated; ++k) {
      searches[k]->advance(limit, budget.max_depth, budget.time_limit > 0, deadline, budget.progress);
      violated = searches[k]->violated();
    }
    if (violated || limit == budget.max_boxes) break;
  }
  std::vector<ObligationRun> runs;
  for (std::size_t k = 0; k < count; ++k) {
    runs.push_back(searches[k]->result());
    if (violated && runs.back().result.verdict != Verdict::violated && !searches[k]->finished())
      runs.back().skipped = true;
  }
  bool all_vacuous = true;
  for (std::size_t k = 0; k < count; ++k) {
    ObligationRun& run = runs[k];
    if (run.skipped) run.result.verdict = Verdict::inconclusive;  // cut short: another one is violated
    all_vacuous = all_vacuous && run.vacuous;
    CertifyStats& s = out.stats;
    const CertifyStats& r = run.result.stats;
    s.boxes += r.boxes, s.proved += r.proved, s.discarded += r.discarded, s.undefined += r.undefined;
    s.partly_undefined += r.partly_undefined, s.split += r.split, s.exact_checks += r.exact_checks;
    s.monotone_decisions += r.monotone_decisions;
    s.depth = std::max(s.depth, r.depth);
    if (run.result.verdict == Verdict::violated && !out.counterexample) out.counterexample = run.counterexample;
    if (run.result.verdict == Verdict::inconclusive && !run.skipped) {
      out.unresolved_total += run.unresolved_total;
      for (auto& u : run.unresolved)
        if (out.unresolved.size() < unresolved_shown) out.unresolved.push_back(std::move(u));
    }
    out.obligations.push_back(std::move(run.result));
  }
  out.vacuous = all_vacuous && !violated;
  out.verdict = Verdict::certified;
  for (const auto& o : out.obligations) {
    if (o.verdict == Verdict::violated) out.verdict = Verdict::violated;
    else if (violated) continue;
    else if (o.verdict == Verdict::inconclusive && out.verdict != Verdict::violated)
      out.verdict = Verdict::inconclusive;
  }
  out.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace cfcert
