#include "cfcert/check/checker.hpp"

#include <algorithm>
#include <sstream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cfcert/statement/question.hpp"
#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"
#include "cfcert/number/gradient.hpp"

namespace cfcert::check {

namespace {

using RI = RationalInterval;
constexpr unsigned sqrt_precision = 128;  // bits: finer than any tier of the search

// The symbolic statement of one obligation, built from the problem alone.
struct Statement {
  sym::Program program;
  bool definedness = false;
  int margin = -1;
  std::vector<std::pair<int, bool>> premises;  // margin node, strict
  // margin = min(branches); each branch with its ways: b, and b - p for each
  // premise margin p (b >= p >= 0 where the premise holds).
  std::vector<std::vector<int>> branches;
  // lhs - rhs rewritten where a min or max is subtracted or subtracts:
  // c - min(a, b) >= 0 if c - a >= 0 or c - b >= 0; c - max(a, b) >= 0 if
  // both are. Each alternative is a set of branches, all needed (with their
  // ways, as above); any alternative suffices.
  std::vector<std::vector<std::vector<int>>> alternatives;
  Box root;  // the domain, cut down by premises that bound one variable
  Unbounded unbounded;  // the problem's infinite ends, less those a premise bounds
};

// The alternatives for lhs - rhs >= 0: lists of nodes that are all >= 0
// only where it is. Distribution stops 4 levels down and at 16 lists (any
// subset of alternatives stays sufficient).
std::vector<std::vector<int>> rewrite_difference(sym::Program& g, int lhs, int rhs, int level) {
  const sym::Op lop = g.node(lhs).op, rop = g.node(rhs).op;
  const std::vector<int> largs = g.node(lhs).args, rargs = g.node(rhs).args;
  const std::size_t cap = 16;
  const bool deeper = level < 4;
  if (deeper && (rop == sym::Op::min || lop == sym::Op::max)) {
    // max over the pairs: one suffices.
    std::vector<std::vector<int>> any;
    const bool right = rop == sym::Op::min;
    for (int arg : right ? rargs : largs)
      for (auto& alt : rewrite_difference(g, right ? lhs : arg, right ? arg : rhs, level + 1))
        if (any.size() < cap) any.push_back(std::move(alt));
    return any;
  }
  if (deeper && (rop == sym::Op::max || lop == sym::Op::min)) {
    // min over the pairs: all are needed, each in one of its alternatives.
    const bool right = rop == sym::Op::max;
    std::vector<std::vector<int>> all = {{}};
    for (int arg : right ? rargs : largs) {
      const auto options = rewrite_difference(g, right ? lhs : arg, right ? arg : rhs, level + 1);
      std::vector<std::vector<int>> grown;
      for (const auto& prefix : all)
        for (const auto& option : options) {
          if (grown.size() >= cap) break;
          std::vector<int> both(prefix);
          both.insert(both.end(), option.begin(), option.end());
          grown.push_back(std::move(both));
        }
      all.swap(grown);
    }
    return all;
  }
  return {{g.expanded_sub(lhs, rhs)}};
}

// A margin less a premise with what does not expand as atoms (sym::Program::
// expanded_sub_opaque), after the other ways.
void add_opaque_ways(sym::Program& g, int part, const std::vector<std::pair<int, bool>>& premises, std::vector<int>& ways) {
  for (const auto& prem : premises)
    if (const int w = g.expanded_sub_opaque(part, prem.first); w >= 0) ways.push_back(w);
}

void build_statement(const CertifyProblem& pr, std::size_t k, Statement& st) {
  sym::ScopedProgram scope(st.program);
  using sym::Expr;
  std::vector<Expr> x;
  for (int i = 0; i < var_count; ++i) x.push_back(Expr::variable(i));
  const Params<Expr> p = problem::params_at(pr, x);  // a ranging parameter is a variable
  const problem::Built<Expr> b = problem::build(pr, p, x);
  const auto obs = problem::problem_obligations(pr, p, b);
  const Obligation<Expr>& o = obs.at(k);
  st.definedness = o.definedness;
  st.root = pr.domain;
  st.unbounded = pr.unbounded;
  const auto free = free_variables(pr);
  const sym::Program& g = st.program;
  for (const auto& cond : problem::premise_conditions(pr, p, b, o)) {
    const int m = cond.margin().id;
    st.premises.push_back({m, cond.strict});
    // x - c >= 0 or c - x >= 0: the root box starts at the bound.
    const sym::Node& n = g.node(m);
    int var = -1;
    bool lower = true;
    Rational bound(0);
    if (n.op == sym::Op::variable) {
      var = n.index;
    } else if (n.op == sym::Op::sub && g.node(n.args[0]).op == sym::Op::variable &&
               g.node(n.args[1]).op == sym::Op::constant) {
      var = g.node(n.args[0]).index, bound = g.node(n.args[1]).value;
    } else if (n.op == sym::Op::sub && g.node(n.args[0]).op == sym::Op::constant &&
               g.node(n.args[1]).op == sym::Op::variable) {
      var = g.node(n.args[1]).index, bound = g.node(n.args[0]).value, lower = false;
    }
    if (var >= 0 && free[static_cast<std::size_t>(var)]) {
      Range& r = st.root[static_cast<std::size_t>(var)];
      auto& below = st.unbounded.below[static_cast<std::size_t>(var)];
      auto& above = st.unbounded.above[static_cast<std::size_t>(var)];
      if (lower && (r.lo < bound || below)) r.lo = bound, below = false;
      if (!lower && (bound < r.hi || above)) r.hi = bound, above = false;
    }
  }
  reopen_windows(st.root, st.unbounded);
  if (st.definedness) return;
  st.margin = o.conclusion.margin().id;
  // lhs - rhs expanded exactly into monomials: when nothing is left but a
  // constant (a state form on the equilibrium line), the margin is it.
  if (const int d = st.program.expanded_sub(o.conclusion.lhs.id, o.conclusion.rhs.id);
      st.program.node(d).op == sym::Op::constant)
    st.margin = d;
  std::vector<int> parts = {st.margin};
  if (g.node(st.margin).op == sym::Op::min) parts = g.node(st.margin).args;
  for (int part : parts) {
    std::vector<int> ways = {part};
    for (const auto& prem : st.premises) ways.push_back(st.program.expanded_sub(part, prem.first));
    add_opaque_ways(st.program, part, st.premises, ways);
    st.branches.push_back(std::move(ways));
  }
  for (const auto& alternative : rewrite_difference(st.program, o.conclusion.lhs.id, o.conclusion.rhs.id, 0)) {
    std::vector<std::vector<int>> branches;
    for (int node : alternative) {
      std::vector<int> ways = {node};
      for (const auto& prem : st.premises) ways.push_back(st.program.expanded_sub(node, prem.first));
      add_opaque_ways(st.program, node, st.premises, ways);
      branches.push_back(std::move(ways));
    }
    st.alternatives.push_back(std::move(branches));
  }
}

std::string box_text(const CertifyProblem& pr, const Box& box) {
  std::ostringstream out;
  const auto free = free_variables(pr);
  bool first = true;
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    out << (first ? "" : ", ") << variable_name(pr, i) << " in [" << to_exact_string(box[i].lo) << ", "
        << to_exact_string(box[i].hi) << "]";
    first = false;
  }
  return out.str();
}

// The first failing leaf, by entry: leaves are decided on up to two
// threads, each with its own checker from make() (which returns a callable
// std::string(std::size_t leaf), empty when the leaf holds). A thread stops
// at its first failure, so the lowest failing index over the threads is the
// first failure overall.
template <class Make>
std::optional<std::pair<std::size_t, std::string>> first_failure(std::size_t count, const Make& make) {
  const unsigned threads = count < 64 ? 1u : std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
  std::vector<std::optional<std::pair<std::size_t, std::string>>> found(threads);
  auto work = [&](unsigned t) {
    ScopedSqrtBits precision(sqrt_precision);  // per thread
    auto check = make();
    for (std::size_t i = t; i < count; i += threads) {
      std::string why = check(i);
      if (!why.empty()) {
        found[t] = {i, std::move(why)};
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  std::optional<std::pair<std::size_t, std::string>> first;
  for (auto& f : found)
    if (f && (!first || f->first < first->first)) first = std::move(f);
  return first;
}

// Walks a split tree from `root` in preorder: every split must cut a
// splittable variable strictly inside its box, and the tree must close
// exactly when the entries end. Then every leaf is decided by a checker
// from make() (one per thread), a callable (kind, box) -> why not, empty
// when it holds. The failure names the first bad entry.
template <class BoxT, class Splittable, class Text, class Make>
CheckOutcome walk_cover(const Cover& cover, const BoxT& root, const std::string& where, const char* noun,
                        const Splittable& splittable, const Text& text, const Make& make) {
  CheckOutcome out;
  std::vector<std::pair<std::size_t, BoxT>> leaves;          // entry, box
  std::optional<std::pair<std::size_t, std::string>> shape;  // the first error of the tree's shape
  std::vector<BoxT> stack = {root};
  for (std::size_t index = 0; index < cover.size() && !shape; ++index) {
    if (stack.empty()) {
      shape = {index, std::string("entries left after the ") + noun + " is covered (entry " + std::to_string(index) + ")"};
      break;
    }
    const BoxT box = stack.back();
    stack.pop_back();
    const CoverNode& n = cover[index];
    if (n.kind != CoverNode::split) {
      leaves.push_back({index, box});
      continue;
    }
    auto here = [&] { return "entry " + std::to_string(index) + " (" + text(box) + "): "; };  // only on failure
    if (n.var < 0 || static_cast<std::size_t>(n.var) >= box.size() || !splittable(n.var)) {
      shape = {index, here() + "a split of a variable the question does not have"};
      break;
    }
    const Range& r = box[static_cast<std::size_t>(n.var)];
    if (!(r.lo < n.cut && n.cut < r.hi)) {
      shape = {index, here() + "split at " + var_name(static_cast<Var>(n.var)) + " = " + to_exact_string(n.cut) +
                          ", not inside the box"};
      break;
    }
    BoxT first = box, second = box;
    first[static_cast<std::size_t>(n.var)].hi = n.cut;
    second[static_cast<std::size_t>(n.var)].lo = n.cut;
    stack.push_back(second);
    stack.push_back(first);
    ++out.splits;
  }
  if (!shape && !stack.empty())
    shape = {cover.size(), std::string("the cover ends before the ") + noun + " is covered (" +
                               std::to_string(stack.size()) + " boxes missing, the next " + text(stack.back()) + ")"};
  // Every leaf; the first failure by entry wins.
  auto failed = first_failure(leaves.size(), [&] {
    return [&, check = make()](std::size_t i) { return check(cover[leaves[i].first], leaves[i].second); };
  });
  if (failed) {
    const auto& l = leaves[failed->first];
    failed = std::pair<std::size_t, std::string>{
        l.first, "entry " + std::to_string(l.first) + " (" + text(l.second) + "): " + failed->second};
  }
  if (shape && (!failed || shape->first < failed->first)) failed = shape;
  if (failed) {
    out.failure = where + failed->second;
    return out;
  }
  out.leaves = leaves.size();
  out.valid = true;
  return out;
}

class LeafChecker {
 public:
  LeafChecker(const CertifyProblem& pr, const Statement& st)
      : pr_(pr), st_(st), free_(free_variables(pr)), values_(st.program), doubles_(st.program), grads_(st.program), seconds_(st.program),
        params_(lift_params<RI>(pr.parameters)), wide_params_(lift_params<Interval>(pr.parameters)) {}

  // Empty when the leaf is decided as it says; else why not.
  std::string check(const CoverNode& node, const Box& box) {
    const CoverNode::Kind kind = node.kind;
    bool extended = false;
    const std::vector<Interval> reach = extended_enclosure(box, st_.root, st_.unbounded, &extended);
    if (extended) return check_unbounded(kind, reach);
    std::vector<RI> x;
    for (const Range& r : box) x.emplace_back(r.lo, r.hi);
    if (kind == CoverNode::tangent) {
      if (st_.definedness) return "a definedness obligation has no margin";
      if (!node.tangent_proof) return "a tangent leaf without its proof";
      if (!certainly(defined(x))) return "the model is not shown defined on all of it";
      return by_second_order(box, *node.tangent_proof);
    }
    if (kind == CoverNode::gradient) {  // derivatives carry their own values
      if (st_.definedness) return "a definedness obligation has no margin";
      if (!certainly(defined(x))) return "the model is not shown defined on all of it";
      if (by_derivatives(box, st_.margin)) return {};
      return "exact derivatives do not show the margin >= 0";
    }
    std::vector<RI> v;
    const sym::EvalStatus status = values_.run(x, v);
    const bool evaluated = status != sym::EvalStatus::failed;
    // A divisor that touches 0 ends exact evaluation (a rational interval
    // cannot hold the half-line x / (0, w]); CGAL's outward-rounded double
    // intervals can, so they decide such boxes, counting only the
    // quotients where the model is defined.
    std::vector<Interval> w;
    bool widened = false;
    if (!evaluated) {
      std::vector<Interval> xi;
      for (const Range& r : box) xi.push_back(enclosing_interval(r));
      widened = doubles_.run(xi, w) != sym::EvalStatus::failed;
    }
    auto nonnegative = [&](int node) {
      const auto i = static_cast<std::size_t>(node);
      return evaluated ? certainly(v[i] >= RI(0)) : widened && certainly(w[i] >= Interval(0));
    };
    switch (kind) {
      case CoverNode::discarded:
        for (const auto& [m, strict] : st_.premises) {
          const auto i = static_cast<std::size_t>(m);
          if (evaluated && certainly_not(strict ? v[i] > RI(0) : v[i] >= RI(0))) return {};
          if (widened && certainly_not(strict ? w[i] > Interval(0) : w[i] >= Interval(0))) return {};
        }
        return "no premise is shown to fail on it";
      case CoverNode::undefined:
        // Where the obligation is definedness itself, an undefined box is
        // its failure, not an exemption.
        if (st_.definedness) return "the obligation is that the model is defined; the box claims it is not";
        if (certainly_not(defined(x))) return {};
        return "the model is not shown undefined on all of it";
      case CoverNode::interval: {
        if (st_.definedness) return certainly(defined(x)) ? std::string() : "the model is not shown defined on all of it";
        auto holds = [&](const std::vector<std::vector<int>>& branches) {
          return std::all_of(branches.begin(), branches.end(), [&](const std::vector<int>& ways) {
            return std::any_of(ways.begin(), ways.end(), nonnegative);
          });
        };
        if (holds(st_.branches) || std::any_of(st_.alternatives.begin(), st_.alternatives.end(), holds)) return {};
        return "interval evaluation does not show the margin >= 0";
      }
      case CoverNode::gradient: break;  // above
      case CoverNode::branches:
        if (st_.definedness) return "a definedness obligation has no margin";
        if (!certainly(defined(x))) return "the model is not shown defined on all of it";
        if (!evaluated && !widened) return "the margin cannot be evaluated on it";
        for (const auto& ways : st_.branches) {
          if (std::any_of(ways.begin(), ways.end(), nonnegative)) continue;
          if (std::none_of(ways.begin(), ways.end(), [&](int node) { return by_derivatives(box, node); }))
            return "a branch of the margin is not shown >= 0";
        }
        return {};
      case CoverNode::split:
      case CoverNode::tangent: break;
    }
    return "not a leaf";
  }

 private:
  // A leaf at an unbounded end: it reaches to infinity there, so only
  // outward-rounded double intervals over the half-line decide it.
  std::string check_unbounded(CoverNode::Kind kind, const std::vector<Interval>& xi) {
    std::vector<Interval> w;
    const bool evaluated = doubles_.run(xi, w) != sym::EvalStatus::failed;
    Tri wide = tri_unknown();
    try {
      wide = problem::build(pr_, pr_.ranged.empty() ? wide_params_ : problem::params_at(pr_, xi), xi).defined;
    } catch (const std::domain_error&) {
    }
    auto nonnegative = [&](int node) { return evaluated && certainly(w[static_cast<std::size_t>(node)] >= Interval(0)); };
    switch (kind) {
      case CoverNode::discarded:
        for (const auto& [m, strict] : st_.premises) {
          const auto i = static_cast<std::size_t>(m);
          if (evaluated && certainly_not(strict ? w[i] > Interval(0) : w[i] >= Interval(0))) return {};
        }
        return "no premise is shown to fail on it (out to the unbounded end)";
      case CoverNode::undefined:
        if (st_.definedness) return "the obligation is that the model is defined; the box claims it is not";
        if (certainly_not(wide)) return {};
        return "the model is not shown undefined on all of it (out to the unbounded end)";
      case CoverNode::interval: {
        if (st_.definedness) return certainly(wide) ? std::string() : "the model is not shown defined on all of it (out to the unbounded end)";
        auto holds = [&](const std::vector<std::vector<int>>& branches) {
          return std::all_of(branches.begin(), branches.end(), [&](const std::vector<int>& ways) {
            return std::any_of(ways.begin(), ways.end(), nonnegative);
          });
        };
        if (holds(st_.branches) || std::any_of(st_.alternatives.begin(), st_.alternatives.end(), holds)) return {};
        return "interval evaluation out to the unbounded end does not show the margin >= 0";
      }
      default: return "a box reaching an unbounded end is decided by intervals only";
    }
  }

  Tri defined(const std::vector<RI>& x) const {
    Tri exact = tri_unknown();
    try {
      exact = problem::build(pr_, pr_.ranged.empty() ? params_ : problem::params_at(pr_, x), x).defined;
    } catch (const std::domain_error&) {
    }
    if (certainly(exact) || certainly_not(exact)) return exact;
    // An exact enclosure cannot hold an unbounded quotient (a division kept
    // off its divisor's 0 by an if): outward intervals over a box holding x can.
    std::vector<Interval> xi;
    for (const RI& r : x) xi.push_back(Interval(num::lower(r), num::upper(r)));
    try {
      const Tri wide = problem::build(pr_, pr_.ranged.empty() ? wide_params_ : problem::params_at(pr_, xi), xi).defined;
      if (certainly(wide) || certainly_not(wide)) return wide;
    } catch (const std::domain_error&) {
    }
    return exact;
  }

  // node >= 0 on the box: where a partial derivative has a certain sign
  // the minimum lies on that face; repeat on the face; then the value on
  // the face, or its mean-value form about a short rational centre.
  bool by_derivatives(const Box& box, int node) const {
    Box face = box;
    std::vector<Grad<RI>> x(var_count), values;
    Grad<RI> g;
    const RI zero(0);
    for (int round = 0; round <= var_count; ++round) {
      for (int i = 0; i < var_count; ++i) {
        const RI range(face[i].lo, face[i].hi);
        x[static_cast<std::size_t>(i)] = open(face, i) ? Grad<RI>::variable(range, static_cast<std::size_t>(i), var_count)
                                                       : Grad<RI>::constant(range);
      }
      if (grads_.run(x, values) == sym::EvalStatus::failed) return false;
      g = values[static_cast<std::size_t>(node)];
      if (certainly(g.v >= zero)) return true;
      bool fixed = false;
      for (int i = 0; i < var_count; ++i) {
        if (!open(face, i)) continue;
        const RI d = g.partial(static_cast<std::size_t>(i));
        if (certainly(d >= zero)) face[i].hi = face[i].lo, fixed = true;
        else if (certainly(d <= zero)) face[i].lo = face[i].hi, fixed = true;
      }
      if (!fixed) break;
    }
    bool point = true;
    std::vector<RI> centre;
    for (int i = 0; i < var_count; ++i) {
      point = point && !open(face, i);
      centre.emplace_back(open(face, i) ? short_rational_near_middle(face[i].lo, face[i].hi) : face[i].lo);
    }
    if (point) return false;
    std::vector<RI> at_centre;
    if (values_.run(centre, at_centre) == sym::EvalStatus::failed) return false;
    RI mv = at_centre[static_cast<std::size_t>(node)];
    for (int i = 0; i < var_count; ++i)
      if (open(face, i))
        mv = mv + g.partial(static_cast<std::size_t>(i)) * RI(face[i].lo - centre[static_cast<std::size_t>(i)].lower(),
                                                              face[i].hi - centre[static_cast<std::size_t>(i)].lower());
    return certainly(mv >= zero);
  }

  bool open(const Box& face, int i) const { return free_[static_cast<std::size_t>(i)] && face[i].lo < face[i].hi; }

  // A tangent leaf: g = m - lambda p over the box, where p is the named
  // premise (none: g = m) and lambda >= 0, so that m >= g wherever p >= 0.
  // Taylor about the given point q of the box with every Hessian of g over
  // the box >= mu I:  g(x) >= g(q) + sum_i [g_i(q) t_i + mu t_i^2 / 2],
  // t = x - q, each term bounded below on its side of the box.
  std::string by_second_order(const Box& box, const TangentProof& proof) const {
    if (proof.lambda < Rational(0)) return "a negative multiplier";
    if (proof.premise < -1 || proof.premise >= static_cast<int>(st_.premises.size()))
      return "the multiplier's premise is not one of the question's";
    if (proof.premise < 0 && proof.lambda != Rational(0)) return "a multiplier without a premise";
    const int p = proof.premise < 0 ? -1 : st_.premises[static_cast<std::size_t>(proof.premise)].first;
    // q: a value inside the box for exactly its open variables.
    std::vector<int> slots;
    std::vector<Rational> q(var_count);
    for (int i = 0; i < var_count; ++i) q[static_cast<std::size_t>(i)] = box[i].lo;
    for (const auto& [var, value] : proof.at) {
      if (var < 0 || var >= var_count || !open(box, var)) return "the expansion point names a variable the box does not range";
      if (std::find(slots.begin(), slots.end(), var) != slots.end()) return "the expansion point names a variable twice";
      if (value < box[var].lo || box[var].hi < value) return "the expansion point lies outside the box";
      slots.push_back(var);
      q[static_cast<std::size_t>(var)] = value;
    }
    for (int i = 0; i < var_count; ++i)
      if (open(box, i) && std::find(slots.begin(), slots.end(), i) == slots.end())
        return "the expansion point leaves a variable of the box out";
    const std::size_t n = slots.size();
    // g and its gradient at q, exactly.
    std::vector<Grad<RI>> xq(var_count), atq;
    for (int i = 0; i < var_count; ++i) xq[static_cast<std::size_t>(i)] = Grad<RI>::constant(RI(q[static_cast<std::size_t>(i)]));
    for (std::size_t s = 0; s < n; ++s)
      xq[static_cast<std::size_t>(slots[s])] = Grad<RI>::variable(RI(q[static_cast<std::size_t>(slots[s])]), s, n);
    // Second derivatives over the box: derivatives of derivatives.
    using Second = Grad<Grad<RI>>;
    std::vector<Second> xb(var_count), atb;
    for (int i = 0; i < var_count; ++i) xb[static_cast<std::size_t>(i)] = Second::constant(Grad<RI>::constant(RI(box[i].lo, box[i].hi)));
    for (std::size_t s = 0; s < n; ++s) {
      const Range& r = box[slots[s]];
      Second v{Grad<RI>::variable(RI(r.lo, r.hi), s, n), std::vector<Grad<RI>>(n, Grad<RI>::constant(RI(0)))};
      v.d[s] = Grad<RI>::constant(RI(1));
      xb[static_cast<std::size_t>(slots[s])] = v;
    }
    // The point's derivatives along the branches (min, max, if()) that hold
    // on the whole box, where g is twice differentiable.
    sym::Branches branches;
    try {
      if (seconds_.run(xb, atb, &branches) != sym::EvalStatus::ok) return "the margin's second derivatives cannot be enclosed on the box";
      branches.mode = sym::Branches::replay;
      if (grads_.run(xq, atq, &branches) != sym::EvalStatus::ok) return "the margin's derivatives at the expansion point cannot be evaluated";
    } catch (const std::domain_error&) {
      return "the margin is not twice differentiable on the box";
    }
    const RI lambda(proof.lambda);
    auto of_g = [&](auto get) {
      auto v = get(static_cast<std::size_t>(st_.margin));
      if (p >= 0) v = v - lambda * get(static_cast<std::size_t>(p));
      return v;
    };
    const RI value = of_g([&](std::size_t k) { return atq[k].v; });
    // Every Hessian H of g over the box lies within centre +- radius, so
    // H >= centre - r I with r the largest row sum of the radius; mu I <=
    // centre - r I when centre - (mu + r) I has positive LDL^T pivots.
    std::vector<std::vector<Rational>> centre(n, std::vector<Rational>(n)), radius(n, std::vector<Rational>(n));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const RI a = of_g([&](std::size_t k) { return atb[k].partial(i).partial(j); });
        const RI b = of_g([&](std::size_t k) { return atb[k].partial(j).partial(i); });
        const Rational lo = a.lower() < b.lower() ? a.lower() : b.lower();
        const Rational hi = a.upper() < b.upper() ? b.upper() : a.upper();
        centre[i][j] = (lo + hi) / Rational(2);
        radius[i][j] = (hi - lo) / Rational(2);
      }
    Rational r(0);
    for (std::size_t i = 0; i < n; ++i) {
      Rational row(0);
      for (std::size_t j = 0; j < n; ++j) row = row + radius[i][j];
      if (r < row) r = row;
    }
    std::vector<std::vector<Rational>> lower(n, std::vector<Rational>(n, Rational(0)));
    std::vector<Rational> pivots(n, Rational(0));
    for (std::size_t i = 0; i < n; ++i) {
      Rational d = centre[i][i] - proof.mu - r;
      for (std::size_t j = 0; j < i; ++j) d = d - lower[i][j] * lower[i][j] * pivots[j];
      if (!(Rational(0) < d)) return "the Hessians of g over the box are not shown >= mu";
      pivots[i] = d;
      for (std::size_t k = i + 1; k < n; ++k) {
        Rational s = centre[k][i];
        for (std::size_t j = 0; j < i; ++j) s = s - lower[k][j] * lower[i][j] * pivots[j];
        lower[k][i] = s / d;
      }
    }
    Rational bound = value.lower();
    for (std::size_t s = 0; s < n; ++s) {
      const RI slope = of_g([&](std::size_t k) { return atq[k].partial(s); });
      const Rational lo = box[slots[s]].lo - q[static_cast<std::size_t>(slots[s])];
      const Rational hi = box[slots[s]].hi - q[static_cast<std::size_t>(slots[s])];
      // The least of a t + mu t^2 / 2 over t in [lo, hi], a in the slope.
      std::optional<Rational> least;
      for (const Rational& a : {slope.lower(), slope.upper()}) {
        std::vector<Rational> ts = {lo, hi};
        if (Rational(0) < proof.mu && lo < -a / proof.mu && -a / proof.mu < hi) ts.push_back(-a / proof.mu);
        for (const Rational& t : ts) {
          const Rational v = a * t + proof.mu * t * t / Rational(2);
          if (!least || v < *least) least = v;
        }
      }
      bound = bound + *least;
    }
    if (bound < Rational(0)) return "second order does not show g >= 0 on the box";
    return {};
  }

  const CertifyProblem& pr_;
  const Statement& st_;
  std::array<bool, var_count> free_;
  sym::Evaluator<RI> values_;
  sym::Evaluator<Interval> doubles_;
  sym::Evaluator<Grad<RI>> grads_;
  sym::Evaluator<Grad<Grad<RI>>> seconds_;
  Params<RI> params_;
  Params<Interval> wide_params_;
};

}  // namespace

CheckOutcome check_cover(const CertifyProblem& problem, const std::string& obligation, const Cover& cover) {
  CheckOutcome out;
  const auto names = obligation_names(problem);
  const auto at = std::find(names.begin(), names.end(), obligation);
  if (at == names.end()) {
    out.failure = "obligation " + obligation + ": not an obligation of this question";
    return out;
  }
  ScopedSqrtBits precision(sqrt_precision);
  Statement st;
  build_statement(problem, static_cast<std::size_t>(at - names.begin()), st);
  const auto free = free_variables(problem);
  const std::string where = "obligation " + obligation + ": ";
  bool empty = false;
  for (int i = 0; i < var_count; ++i)
    if (free[static_cast<std::size_t>(i)] && st.root[i].hi < st.root[i].lo) empty = true;
  if (empty) {
    // The premises leave no state: nothing to cover.
    out.valid = cover.empty();
    if (!out.valid) out.failure = where + "the premises leave no state, yet the cover has boxes";
    return out;
  }
  return walk_cover(
      cover, st.root, where, "domain", [&](int var) { return free[static_cast<std::size_t>(var)]; },
      [&](const Box& b) { return box_text(problem, b); },
      [&] {
        return [checker = std::make_shared<LeafChecker>(problem, st)](const CoverNode& node, const Box& b) {
          return checker->check(node, b);
        };
      });
}

CheckOutcome check_question(const CertifyProblem& problem, const QuestionProof& proof) {
  CheckOutcome out;
  const auto names = obligation_names(problem);
  if (proof.obligations.size() != names.size()) {
    out.failure = "the question has " + std::to_string(names.size()) + " obligations, the proof " +
                  std::to_string(proof.obligations.size());
    return out;
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (proof.obligations[k].first != names[k]) {
      out.failure = "obligation " + std::to_string(k) + " is " + names[k] + ", not " + proof.obligations[k].first;
      return out;
    }
    const CheckOutcome c = check_cover(problem, names[k], proof.obligations[k].second);
    out.leaves += c.leaves, out.splits += c.splits;
    if (!c.valid) {
      out.failure = c.failure;
      return out;
    }
  }
  out.valid = true;
  return out;
}

namespace {
bool within(const Range& inner, const Range& outer) { return !(inner.lo < outer.lo) && !(outer.hi < inner.hi); }
}  // namespace

CheckOutcome check_claim(const PrincipleClaim& claim) {
  CheckOutcome out;
  const char* name = principle_info(claim.problem.principle).name;
  if (claim.problem.question != Question::principle) {
    out.failure = std::string(name) + ": the claim is not a principle's question";
    return out;
  }
  auto add = [&](const CheckOutcome& c, const std::string& what) {
    out.leaves += c.leaves, out.splits += c.splits;
    if (!c.valid) out.failure = std::string(name) + ", " + what + ", " + c.failure;
    return c.valid;
  };
  if (claim.all_time && !claim.problem.ranged.empty() && claim.all_time->defined_everywhere) {
    // Definedness everywhere is proved for one parameter set. An inductive
    // invariant's questions, and a grid's cells and lead-in, are proved
    // here over the whole parameter box.
    out.failure = std::string(name) +
                  ": a for-all-time claim over a parameter range by definedness everywhere (an inductive "
                  "invariant or a grid may range)";
    return out;
  }
  if (claim.one_step && !add(check_question(claim.problem, *claim.one_step), "one step")) return out;
  if (claim.all_time) {
    const auto& a = *claim.all_time;
    const Box& d = claim.problem.domain;
    constexpr int v = static_cast<int>(Var::v), z = static_cast<int>(Var::z), vl = static_cast<int>(Var::v_leader);
    bool inside = true;
    // z's own range: the domain's, or z_range where z holds a gap.
    const Range& spacing = claim.problem.gap_from ? claim.problem.z_range : d[z];
    // An open end of the domain holds whatever lies past it.
    const Unbounded& open = claim.problem.unbounded;
    auto in = [&](const Range& inner, const Range& outer, int var) {
      return (open.below[static_cast<std::size_t>(var)] || !(inner.lo < outer.lo)) &&
             (open.above[static_cast<std::size_t>(var)] || !(outer.hi < inner.hi));
    };
    if (a.initial.kind == InitialKind::box) inside = in(a.initial.v, d[v], v) && in(a.initial.z, spacing, z);
    if (a.initial.kind == InitialKind::equilibrium) {
      // Every equilibrium state at every value of zeta and tau (> 0; v >= 0).
      const Range zeta = parameter_range(claim.problem, ParameterId::zeta), tau = parameter_range(claim.problem, ParameterId::tau);
      inside = in(a.initial.v, d[v], v) && !(a.initial.v.lo < Rational(0)) &&
               in({zeta.lo + tau.lo * a.initial.v.lo, zeta.hi + tau.hi * a.initial.v.hi}, spacing, z);
    }
    if (a.initial.kind != InitialKind::premises && a.initial.v_leader && claim.problem.leader.kind != LeaderClass::stationary)
      inside = inside && within(*a.initial.v_leader, d[vl]);
    if (!inside) {
      out.failure = std::string(name) + ", for all time: the initial set does not lie in the domain";
      return out;
    }
    if (a.defined_everywhere) {
      if (claim.problem.principle != PrincipleId::well_defined)
        out.failure = std::string(name) + ", for all time: only well-definedness follows from an update defined everywhere";
      else if (!problem::defined_everywhere(claim.problem.model, claim.problem.parameters))
        out.failure = std::string(name) +
                      ", for all time: the update is not defined at every state (it has a domain condition, a square "
                      "root or a division by a variable)";
      out.valid = out.failure.empty();
      return out;
    }
    if (a.grid && claim.problem.unbounded.any()) {
      out.failure = std::string(name) + ", for all time: a grid invariant over a domain with open ends";
      return out;
    }
    if (a.grid) {
      if (!add(check_grid(claim.problem, a.initial, *a.grid), "for all time (grid invariant)")) return out;
      out.valid = true;
      return out;
    }
    if (a.reached_after == 1 && (a.initial.kind == InitialKind::premises || claim.problem.gap_from)) {
      out.failure = std::string(name) + ", for all time: an invariant entered after one step needs a box or equilibrium initial set";
      return out;
    }
    for (const Template& t : a.templates)
      if (t.reaction_of && claim.problem.domain[static_cast<int>(Var::e)].lo != claim.problem.domain[static_cast<int>(Var::e)].hi) {
        out.failure = std::string(name) + ", for all time: a template whose reaction time is less the step needs one step e, not a dt range";
        return out;
      }
    if (a.reached_after > 1) {
      out.failure = std::string(name) + ", for all time: an invariant is entered at once or after one step";
      return out;
    }
    if (a.relaxed.any() && (a.reached_after || claim.problem.gap_from)) {
      out.failure = std::string(name) + ", for all time: an unbounded invariant is entered at once, with no jam spacing held as a gap";
      return out;
    }
    if (a.core) {
      // The core must hold its whole level set, or "outside the core" would
      // leave states of T that no question covers.
      const std::string why = core_box_holds_level_set(claim.problem, *a.core, a.premises);
      if (!why.empty() || a.reached_after || a.relaxed.any() || a.initial.kind == InitialKind::premises) {
        out.failure = std::string(name) + ", for all time: " +
                      (why.empty() ? std::string("an invariant with a core is entered at once, bounded, from a box or equilibrium initial set") : why);
        return out;
      }
    }
    const auto questions = invariant_questions(claim.problem, a.initial, a.premises, a.templates, a.reached_after, a.relaxed, a.core);
    if (questions.size() != a.questions.size()) {
      out.failure = std::string(name) + ", for all time: " + std::to_string(questions.size()) +
                    " questions to prove, the certificate has " + std::to_string(a.questions.size());
      return out;
    }
    for (std::size_t i = 0; i < questions.size(); ++i) {
      if (a.questions[i].role != questions[i].role) {
        out.failure = std::string(name) + ", for all time: question " + std::to_string(i) + " is \"" +
                      questions[i].role + "\", not \"" + a.questions[i].role + "\"";
        return out;
      }
      if (!add(check_question(questions[i].problem, a.questions[i]), std::string("for all time (") + questions[i].role + ")"))
        return out;
    }
  }
  out.valid = true;
  return out;
}

namespace {
std::string box2_text(const std::array<Range, 2>& b) {
  return "v in [" + to_exact_string(b[0].lo) + ", " + to_exact_string(b[0].hi) + "], z in [" +
         to_exact_string(b[1].lo) + ", " + to_exact_string(b[1].hi) + "]";
}
}  // namespace

CheckOutcome check_diagram(const DiagramClaim& claim) {
  ScopedSqrtBits precision(sqrt_precision);
  CheckOutcome out;
  sym::Program program;
  int g_node = -1;
  {
    sym::ScopedProgram scope(program);
    using sym::Expr;
    const Params<Expr> p = lift_params<Expr>(claim.parameters);
    const Expr v = Expr::variable(0), z = Expr::variable(1);
    const Update<Expr> u = evaluate(claim.model, p, State<Expr>{v, z, v}, Expr::constant(claim.e), Expr(0));
    g_node = (u.v_next - v).id;
  }
  const auto g = static_cast<std::size_t>(g_node);
  const sym::Evaluator<RI> values(program);
  const sym::Evaluator<Grad<RI>> grads(program);
  const Rational mu = claim.parameters[ParameterId::mu];
  if (!(Rational(0) < claim.e)) {
    out.failure = "fundamental diagram: the step e must be > 0";
    return out;
  }
  if (!(claim.parameters[ParameterId::zeta] <= claim.z.lo) || !(claim.z.lo < claim.z.hi)) {
    out.failure = "fundamental diagram: the spacings must be a range [z_lo, z_hi] with zeta <= z_lo < z_hi";
    return out;
  }
  // Defined means ok: a partial evaluation does not prove V exists everywhere.
  auto value = [&](const std::array<Range, 2>& b, RI& out_value) {
    std::vector<RI> x = {RI(b[0].lo, b[0].hi), RI(b[1].lo, b[1].hi)}, vals;
    if (values.run(x, vals) != sym::EvalStatus::ok) return false;
    out_value = vals[g];
    return true;
  };
  auto gradient = [&](const std::array<Range, 2>& b, std::vector<Grad<RI>>& vals) {
    std::vector<Grad<RI>> x;
    for (std::size_t i = 0; i < 2; ++i) {
      const RI r(b[i].lo, b[i].hi);
      x.push_back(b[i].lo < b[i].hi ? Grad<RI>::variable(r, i, 2) : Grad<RI>::constant(r));
    }
    return grads.run(x, vals) == sym::EvalStatus::ok;
  };
  const RI zero(0);
  for (int sign : {+1, -1}) {
    const Rational v = sign > 0 ? Rational(0) : mu;
    const Cover& cover = sign > 0 ? claim.cover.at_zero : claim.cover.at_mu;
    auto holds = [&](const RI& x) { return certainly(sign > 0 ? x >= zero : x <= zero); };
    const auto leaf = [&](const CoverNode& node, const std::array<Range, 2>& b) -> std::string {
                                  const CoverNode::Kind kind = node.kind;
                                  RI x;
                                  if (!value(b, x)) return "g is not shown defined on all of it";
                                  if (kind == CoverNode::interval) return holds(x) ? "" : "intervals do not show the sign";
                                  if (kind != CoverNode::gradient) return "not a leaf of an existence cover";
                                  std::vector<Grad<RI>> d;
                                  if (!gradient(b, d)) return "g's derivatives are not defined on all of it";
                                  const RI dz = d[g].partial(1) * RI(sign);
                                  Rational worst;
                                  if (certainly(dz >= zero)) worst = b[1].lo;
                                  else if (certainly(dz <= zero)) worst = b[1].hi;
                                  else return "g is not shown monotone in z";
                                  RI at;
                                  if (!value({Range{v, v}, Range{worst, worst}}, at) || !holds(at))
                                    return "the worst end does not have the sign";
                                  return "";
    };
    const CheckOutcome c = walk_cover(
        cover, std::array<Range, 2>{Range{v, v}, claim.z},
        sign > 0 ? "fundamental diagram, g(0, z) >= 0: " : "fundamental diagram, g(mu, z) <= 0: ", "range",
        [](int var) { return var == 1; }, box2_text, [&] { return leaf; });
    out.leaves += c.leaves, out.splits += c.splits;
    if (!c.valid) {
      out.failure = c.failure;
      return out;
    }
  }
  const auto unique_leaf = [&](const CoverNode& leaf_node, const std::array<Range, 2>& b) -> std::string {
        const CoverNode::Kind kind = leaf_node.kind;
        if (kind == CoverNode::interval) {
          RI x;
          if (!value(b, x)) return "g is not shown defined on all of it";
          return certainly(x > zero) || certainly(x < zero) ? "" : "intervals do not show g != 0";
        }
        if (kind != CoverNode::gradient) return "not a leaf of a uniqueness cover";
        std::vector<Grad<RI>> d;
        if (!gradient(b, d)) return "g is not shown defined on all of it";
        // Where g = 0, a max equals its branches that are not certainly
        // < 0 (a min, those not certainly > 0): while one is left, it is
        // the node that decides g's zeros and their direction.
        int node = g_node;
        for (;;) {
          const sym::Node& n = program.node(node);
          if (n.op != sym::Op::max && n.op != sym::Op::min) break;
          int left = -1, count = 0;
          for (int a : n.args) {
            const RI& y = d[static_cast<std::size_t>(a)].v;
            if (!(n.op == sym::Op::max ? certainly(y < zero) : certainly(y > zero))) left = a, ++count;
          }
          if (count != 1) break;
          node = left;
        }
        const Grad<RI>& h = d[static_cast<std::size_t>(node)];
        if (certainly(h.v > zero) || certainly(h.v < zero) || certainly(h.partial(0) < zero)) return "";
        return "neither g != 0 nor dg/dv < 0 is shown";
  };
  const CheckOutcome c = walk_cover(claim.cover.unique, std::array<Range, 2>{Range{Rational(0), mu}, claim.z},
                                    "fundamental diagram, uniqueness: ", "range", [](int var) { return var <= 1; },
                                    box2_text, [&] { return unique_leaf; });
  out.leaves += c.leaves, out.splits += c.splits;
  out.valid = c.valid;
  out.failure = c.failure;
  return out;
}

}  // namespace cfcert::check
