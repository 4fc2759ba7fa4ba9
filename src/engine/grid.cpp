#include "cfcert/engine/grid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "cfcert/engine/problem.hpp"

namespace cfcert {

namespace {

using Clock = std::chrono::steady_clock;
using problem::vi;

// outside: a leaf that does not meet the region (a half of a coarse cell
// on its edge); never evaluated, never in W.
enum class Status : std::uint8_t { unknown, good, uncertain, bad, outside };

struct Node {
  GridCell cell;
  int depth = 0;
  std::int64_t child = -1;  // the first of four children; -1 for a leaf
  Status status = Status::unknown;
  GridCell image{};         // the K-step enclosure (good leaves)
  std::uint32_t steps = 0;  // K
};

bool meets(const GridCell& a, const GridCell& b) {
  return a.v_lo <= b.v_hi && b.v_lo <= a.v_hi && a.z_lo <= b.z_hi && b.z_lo <= a.z_hi;
}
bool contains(const GridCell& outer, const GridCell& inner) {
  return outer.v_lo <= inner.v_lo && inner.v_hi <= outer.v_hi && outer.z_lo <= inner.z_lo && inner.z_hi <= outer.z_hi;
}

// The smallest power of two >= x (x > 0), as a double.
double power_of_two_above(double x) {
  int exp = 0;
  const double m = std::frexp(x, &exp);  // x = m 2^exp, m in [0.5, 1)
  return m == 0.5 ? std::ldexp(1.0, exp - 1) : std::ldexp(1.0, exp);
}

class Grid {
 public:
  Grid(const CertifyProblem& pr, const Range& rv, const Range& rz, const GridTarget& target, const GridOptions& o)
      : pr_(pr), target_(target), options_(o), p_(lift_params<Interval>(pr.parameters)) {
    const Interval v = enclosing_interval(rv), z = enclosing_interval(rz);
    outer_ = {v.inf(), v.sup(), z.inf(), z.sup()};
    const Interval v_lo = enclosing_interval({rv.lo, rv.lo}), v_hi = enclosing_interval({rv.hi, rv.hi});
    const Interval z_lo = enclosing_interval({rz.lo, rz.lo}), z_hi = enclosing_interval({rz.hi, rz.hi});
    inner_ = {v_lo.sup(), v_hi.inf(), z_lo.sup(), z_hi.inf()};
    const unsigned n = std::max(1u, o.cells);
    width_v_ = power_of_two_above(std::max((outer_.v_hi - outer_.v_lo) / n, 1e-300));
    width_z_ = power_of_two_above(std::max((outer_.z_hi - outer_.z_lo) / n, 1e-300));
    origin_v_ = std::floor(outer_.v_lo / width_v_) * width_v_;
    origin_z_ = std::floor(outer_.z_lo / width_z_) * width_z_;
    cells_v_ = std::max(1u, static_cast<unsigned>(std::ceil((outer_.v_hi - origin_v_) / width_v_)));
    cells_z_ = std::max(1u, static_cast<unsigned>(std::ceil((outer_.z_hi - origin_z_) / width_z_)));
    for (unsigned i = 0; i < cells_v_; ++i)
      for (unsigned j = 0; j < cells_z_; ++j) {
        Node n;
        n.cell = {origin_v_ + i * width_v_, origin_v_ + (i + 1) * width_v_, origin_z_ + j * width_z_,
                  origin_z_ + (j + 1) * width_z_};
        nodes_.push_back(n);
      }
    // The leader: any speed of its class's range, at every step.
    const Range& l = pr.domain[vi(Var::v_leader)];
    switch (pr.leader.kind) {
      case LeaderClass::stationary: leader_ = Interval(0); break;
      case LeaderClass::constant: leader_ = enclosing_interval(l); break;
      case LeaderClass::braking: leader_ = enclosing_interval({Rational(0), l.hi}); break;
      case LeaderClass::bounded: leader_ = enclosing_interval({Rational(0), pr.leader.max_speed}); break;
    }
    if (target.leader && pr.leader.kind != LeaderClass::stationary) leader_ = enclosing_interval(*target.leader);
    e_ = enclosing_interval(pr.domain[vi(Var::e)]);
    dawdle_ = enclosing_interval(pr.domain[vi(Var::dawdle)]);
    dawdle2_ = enclosing_interval(pr.domain[vi(Var::dawdle2)]);
  }

  GridResult run() {
    const auto t0 = Clock::now();
    GridResult out;
    out.origin_v = origin_v_, out.origin_z = origin_z_, out.width_v = width_v_, out.width_z = width_z_;
    out.cells_v = cells_v_, out.cells_z = cells_z_;
    if (!(e_.inf() > 0)) {
      out.note = "the step e must be bounded away from 0 to grid";
      return out;
    }
    if (target_outside_) return out;
    const unsigned threads =
        std::max(1u, options_.threads ? options_.threads : std::thread::hardware_concurrency());
    for (;;) {
      evaluate_unknown(threads, out);
      fixpoint();
      const std::vector<std::int64_t> missing = uncovered();
      if (missing.empty()) {
        out.verdict = Verdict::certified;
        break;
      }
      if (options_.seconds > 0 && std::chrono::duration<double>(Clock::now() - t0).count() > options_.seconds) {
        out.note = "the time limit was reached";
        break;
      }
      if (!refine(missing, out)) break;
    }
    std::uint64_t leaves = 0;
    for (const Node& n : nodes_)
      if (n.child < 0) {
        ++leaves;
        out.depth = std::max(out.depth, n.depth);
        if (n.status == Status::bad) ++out.bad;
        if (in_w_[&n - nodes_.data()]) {
          out.invariant.push_back(n.cell);
          out.invariant_steps.push_back(n.steps);
        }
      }
    out.leaves = leaves;
    out.uniform_leaves = static_cast<std::uint64_t>(cells_v_) * cells_z_ << (2 * out.depth);
    for (unsigned r = 0; r < cells_v_ * cells_z_; ++r) write_tree(r, out.tree);
    for (std::int64_t i : uncovered()) {
      if (out.uncovered.size() >= 16) break;
      out.uncovered.push_back(nodes_[i].cell);
    }
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }


 private:
  void write_tree(std::int64_t i, std::string& out) const {
    if (!out.empty()) out += ' ';
    const Node& n = nodes_[i];
    if (n.child >= 0) {
      out += 's';
      for (int k = 0; k < 4; ++k) write_tree(n.child + k, out);
    } else {
      out += in_w_[i] ? std::to_string(n.steps) : std::string("o");
    }
  }

  // The cell as evaluated: clipped to the region, rounded outward.
  GridCell clipped(const GridCell& c) const {
    return {std::max(c.v_lo, outer_.v_lo), std::min(c.v_hi, outer_.v_hi), std::max(c.z_lo, outer_.z_lo),
            std::min(c.z_hi, outer_.z_hi)};
  }

  // Status, enclosure and K of one cell (docs/grid.md, "one cell").
  void evaluate(Node& n, std::uint64_t& model_steps) const {
    const GridCell c = clipped(n.cell);
    std::vector<Interval> x(var_count, Interval(0));
    x[vi(Var::v)] = Interval(c.v_lo, c.v_hi);
    x[vi(Var::z)] = Interval(c.z_lo, c.z_hi);
    x[vi(Var::v_leader)] = x[vi(Var::v_leader_next)] = x[vi(Var::v_leader_next2)] = leader_;
    x[vi(Var::e)] = e_;
    x[vi(Var::dawdle)] = dawdle_;
    x[vi(Var::dawdle2)] = dawdle2_;
    const double wv = n.cell.v_hi - n.cell.v_lo, wz = n.cell.z_hi - n.cell.z_lo;
    const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2;
    for (std::uint64_t k = 0; k < options_.max_steps; ++k) {
      const problem::Built<Interval> b = problem::build(pr_, p_, x);
      const Status s = step_status(b, k == 0);
      if (s != Status::good) {
        n.status = s;
        return;
      }
      const State<Interval> next = b.t.next_state();
      x[vi(Var::v)] = next.v;
      x[vi(Var::z)] = next.z;
      ++model_steps;
      n.steps = static_cast<std::uint32_t>(k + 1);
      const double lo_v = next.v.inf(), hi_v = next.v.sup(), lo_z = next.z.inf(), hi_z = next.z.sup();
      if (!std::isfinite(lo_v) || !std::isfinite(hi_v) || !std::isfinite(lo_z) || !std::isfinite(hi_z)) {
        n.status = Status::uncertain;
        return;
      }
      // Enough steps once the enclosure has moved about a cell, or grown to
      // twice its size (more steps would only widen it).
      const double moved = std::max(std::abs((lo_v + hi_v) / 2 - mv) / wv, std::abs((lo_z + hi_z) / 2 - mz) / wz);
      const double grown = std::max((hi_v - lo_v) / wv, (hi_z - lo_z) / wz);
      if (moved >= 1 || grown >= 2) break;
    }
    n.image = {x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup()};
    n.status = contains(inner_, n.image) ? Status::good : Status::uncertain;
  }

  // good: the premises, definedness and every obligation certainly hold on
  // the transition; bad (first step only): certainly violated on all of it.
  Status step_status(const problem::Built<Interval>& b, bool first) const {
    Status s = Status::good;
    auto fail = [&](bool certain) {
      if (certain && first) s = Status::bad;
      else if (s == Status::good) s = Status::uncertain;
    };
    // The principle's own state form (the spec's other premises are one-step
    // assumptions, not part of the claim for all time).
    if (auto c = premise_condition(pr_.principle, p_, b.t.now)) {
      const Tri h = c->holds();
      if (!certainly(h)) fail(certainly_not(h));
    }
    if (!certainly(b.defined)) {
      fail(certainly_not(b.defined));
      return s;
    }
    for (const auto& o : obligations(pr_.principle, p_, b.t, pr_.options)) {
      if (o.definedness) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      for (const auto& c : b.leader_conditions) premises = premises & c.holds();
      if (certainly_not(premises)) continue;
      const Tri h = o.conclusion.holds();
      if (!certainly(h)) fail(certainly(premises) && certainly_not(h));
    }
    return s;
  }

  void evaluate_unknown(unsigned threads, GridResult& out) {
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& n = nodes_[i];
      if (n.child >= 0 || n.status != Status::unknown) continue;
      if (!meets(n.cell, outer_)) n.status = Status::outside;
      else todo.push_back(i);
    }
    std::vector<std::uint64_t> steps(threads, 0);
    auto work = [&](unsigned t) {
      for (std::size_t k = t; k < todo.size(); k += threads) evaluate(nodes_[todo[k]], steps[t]);
    };
    if (threads == 1 || todo.size() < 64) {
      work(0);
      for (unsigned t = 1; t < threads; ++t) work(t);
    } else {
      std::vector<std::thread> pool;
      for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    out.images += todo.size();
    for (std::uint64_t s : steps) out.model_steps += s;
  }

  // Leaves that meet a box (closed), appended to out.
  void query(const GridCell& box, std::vector<std::int64_t>& out) const {
    auto index = [](double x, double origin, double w, unsigned n) {
      const double k = std::floor((x - origin) / w);
      return static_cast<long>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
    };
    const long i0 = index(box.v_lo, origin_v_, width_v_, cells_v_), i1 = index(box.v_hi, origin_v_, width_v_, cells_v_);
    const long j0 = index(box.z_lo, origin_z_, width_z_, cells_z_), j1 = index(box.z_hi, origin_z_, width_z_, cells_z_);
    // A box on a coarse edge also meets the cell before it.
    for (long i = std::max(0L, i0 - 1); i <= std::min<long>(cells_v_ - 1, i1 + 1); ++i)
      for (long j = std::max(0L, j0 - 1); j <= std::min<long>(cells_z_ - 1, j1 + 1); ++j) descend(i * cells_z_ + j, box, out);
  }
  void descend(std::int64_t i, const GridCell& box, std::vector<std::int64_t>& out) const {
    const Node& n = nodes_[i];
    if (!meets(n.cell, box)) return;
    if (n.child < 0) {
      out.push_back(i);
      return;
    }
    for (int k = 0; k < 4; ++k) descend(n.child + k, box, out);
  }

  // W: the greatest set of good leaves whose enclosures meet only leaves of W.
  void fixpoint() {
    in_w_.assign(nodes_.size(), 0);
    std::vector<std::vector<std::int64_t>> preds(nodes_.size());
    std::vector<std::int64_t> worklist, succ;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].child < 0 && nodes_[i].status == Status::good) in_w_[i] = 1;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (!in_w_[i]) continue;
      succ.clear();
      query(nodes_[i].image, succ);
      bool ok = true;
      for (std::int64_t j : succ) {
        if (!in_w_[j]) ok = false;
        preds[j].push_back(static_cast<std::int64_t>(i));
      }
      if (!ok) worklist.push_back(static_cast<std::int64_t>(i));
    }
    while (!worklist.empty()) {
      const std::int64_t i = worklist.back();
      worklist.pop_back();
      if (!in_w_[i]) continue;
      in_w_[i] = 0;
      for (std::int64_t p : preds[i])
        if (in_w_[p]) worklist.push_back(p);
    }
  }

  // Does the leaf possibly meet the target?
  bool meets_target(const GridCell& cell) const {
    const GridCell c = clipped(cell);
    switch (target_.kind) {
      case GridTarget::box: {
        const Interval v = enclosing_interval(target_.v), z = enclosing_interval(target_.z);
        return meets(c, {v.inf(), v.sup(), z.inf(), z.sup()});
      }
      case GridTarget::equilibrium: {
        const Interval tv = enclosing_interval(target_.v);
        const double lo = std::max(c.v_lo, tv.inf()), hi = std::min(c.v_hi, tv.sup());
        if (lo > hi) return false;
        const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
        return z.inf() <= c.z_hi && c.z_lo <= z.sup();
      }
      case GridTarget::premises: {
        const State<Interval> s{Interval(c.v_lo, c.v_hi), Interval(c.z_lo, c.z_hi), leader_};
        for (PrincipleId id : pr_.premises)
          if (auto k = premise_condition(id, p_, s))
            if (certainly_not(k->holds())) return false;
        return true;
      }
    }
    return true;
  }
  // The part of the target in a leaf, as a box (an enclosure of it).
  GridCell target_part(const GridCell& cell) const {
    const GridCell c = clipped(cell);
    switch (target_.kind) {
      case GridTarget::box: {
        const Interval v = enclosing_interval(target_.v), z = enclosing_interval(target_.z);
        return {std::max(c.v_lo, v.inf()), std::min(c.v_hi, v.sup()), std::max(c.z_lo, z.inf()),
                std::min(c.z_hi, z.sup())};
      }
      case GridTarget::equilibrium: {
        const Interval tv = enclosing_interval(target_.v);
        const double lo = std::max(c.v_lo, tv.inf()), hi = std::min(c.v_hi, tv.sup());
        const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
        return {lo, hi, std::max(c.z_lo, z.inf()), std::min(c.z_hi, z.sup())};
      }
      case GridTarget::premises: return c;
    }
    return c;
  }
  // Is the box inside the union of W's leaves? Split it at the edges of the
  // leaves that meet it until each piece lies in one leaf.
  bool covered(const GridCell& box, int depth = 0) const {
    std::vector<std::int64_t> near;
    query(box, near);
    const GridCell* cut = nullptr;
    for (std::int64_t i : near) {
      if (!in_w_[i]) continue;
      const GridCell& c = nodes_[i].cell;
      if (contains(c, box)) return true;
      if (!cut) cut = &c;
    }
    if (!cut || depth > 24) return false;
    for (double x : {cut->v_lo, cut->v_hi})
      if (box.v_lo < x && x < box.v_hi)
        return covered({box.v_lo, x, box.z_lo, box.z_hi}, depth + 1) && covered({x, box.v_hi, box.z_lo, box.z_hi}, depth + 1);
    for (double x : {cut->z_lo, cut->z_hi})
      if (box.z_lo < x && x < box.z_hi)
        return covered({box.v_lo, box.v_hi, box.z_lo, x}, depth + 1) && covered({box.v_lo, box.v_hi, x, box.z_hi}, depth + 1);
    // Every W leaf meeting the box contains none of it but touches it at
    // an edge: covered only if the box is that edge.
    for (std::int64_t i : near)
      if (in_w_[i] && contains(nodes_[i].cell, box)) return true;
    return false;
  }
  // The target leaves outside W whose part of the target W does not cover.
  std::vector<std::int64_t> uncovered() const {
    std::vector<std::int64_t> out;
    if (target_outside_) return {-1};
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if (n.child >= 0 || in_w_[i] || n.status == Status::outside || !meets_target(n.cell)) continue;
      if (target_.kind != GridTarget::premises && covered(target_part(n.cell))) continue;
      out.push_back(static_cast<std::int64_t>(i));
    }
    return out;
  }

  // Halve the leaves outside W that could still join it: those the target
  // needs, and those touching W (its boundary). False when nothing is left
  // to refine or the budget is spent.
  bool refine(const std::vector<std::int64_t>& missing, GridResult& out) {
    bool any_w = false;
    for (std::size_t i = 0; i < nodes_.size() && !any_w; ++i) any_w = in_w_[i];
    std::vector<std::int64_t> chosen;
    std::vector<char> pick(nodes_.size(), 0);
    for (std::int64_t i : missing)
      if (nodes_[i].status != Status::bad && nodes_[i].depth < static_cast<int>(options_.max_depth)) pick[i] = 1;
    std::vector<std::int64_t> near;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if (n.child >= 0 || in_w_[i] || pick[i] || n.status == Status::bad || n.status == Status::outside ||
          n.depth >= static_cast<int>(options_.max_depth))
        continue;
      bool touches = !any_w;
      if (!touches) {
        near.clear();
        query(n.cell, near);
        for (std::int64_t j : near) touches = touches || in_w_[j];
      }
      if (touches) pick[i] = 1;
    }
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (pick[i]) chosen.push_back(static_cast<std::int64_t>(i));
    if (chosen.empty()) {
      out.note = "no cell left to refine within depth " + std::to_string(options_.max_depth);
      return false;
    }
    std::uint64_t leaves = 0;
    for (const Node& n : nodes_) leaves += n.child < 0;
    if (leaves + 3 * chosen.size() > options_.max_leaves) {
      out.note = "the budget of " + std::to_string(options_.max_leaves) + " cells was reached";
      return false;
    }
    for (std::int64_t i : chosen) {
      const GridCell c = nodes_[i].cell;
      const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2;  // exact: dyadic
      const std::int64_t first = static_cast<std::int64_t>(nodes_.size());
      const int depth = nodes_[i].depth + 1;
      for (const GridCell& k : {GridCell{c.v_lo, mv, c.z_lo, mz}, GridCell{c.v_lo, mv, mz, c.z_hi},
                                GridCell{mv, c.v_hi, c.z_lo, mz}, GridCell{mv, c.v_hi, mz, c.z_hi}}) {
        Node n;
        n.cell = k;
        n.depth = depth;
        nodes_.push_back(n);
      }
      nodes_[i].child = first;
    }
    return true;
  }

 public:
  bool target_outside_ = false;

 private:
  const CertifyProblem& pr_;
  GridTarget target_;
  GridOptions options_;
  Params<Interval> p_;
  GridCell outer_{}, inner_{};
  double origin_v_ = 0, origin_z_ = 0, width_v_ = 1, width_z_ = 1;
  unsigned cells_v_ = 1, cells_z_ = 1;
  std::vector<Node> nodes_;
  std::vector<char> in_w_;
  Interval leader_{0}, e_{0}, dawdle_{0}, dawdle2_{0};
};

bool within(const Range& inner, const Range& outer) { return !(inner.lo < outer.lo) && !(outer.hi < inner.hi); }

}  // namespace

GridResult grid_invariant(const CertifyProblem& problem, const GridTarget& target, const GridOptions& options) {
  return grid_invariant(problem, problem.domain[vi(Var::v)], problem.domain[vi(Var::z)], target, options);
}

GridResult grid_invariant(const CertifyProblem& problem, const Range& region_v, const Range& region_z,
                          const GridTarget& target, const GridOptions& options) {
  if (problem.question != Question::principle || !problem.templates.empty() || problem.equilibrium_line)
    throw std::invalid_argument("grid invariants answer principle questions over the (v, z) plane");
  if (!(region_v.lo < region_v.hi) || !(region_z.lo < region_z.hi))
    throw std::invalid_argument("the grid's region must have width in v and in z");
  Grid grid(problem, region_v, region_z, target, options);
  switch (target.kind) {
    case GridTarget::box:
      grid.target_outside_ = !within(target.v, region_v) || !within(target.z, region_z);
      break;
    case GridTarget::equilibrium: {
      const Rational zeta = problem.parameters[ParameterId::zeta], tau = problem.parameters[ParameterId::tau];
      grid.target_outside_ = !within(target.v, region_v) || !within({zeta + tau * target.v.lo, zeta + tau * target.v.hi}, region_z);
      break;
    }
    case GridTarget::premises: break;
  }
  GridResult out = grid.run();
  out.v = region_v, out.z = region_z;
  if (problem.leader.kind != LeaderClass::stationary) out.leader = target.leader;
  if (grid.target_outside_) out.note = "the target does not lie in the grid's region";
  return out;
}

}  // namespace cfcert
