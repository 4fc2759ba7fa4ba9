#include "cfcert/engine/grid.hpp"

#include "cfcert/engine/centered.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "cfcert/engine/enclosure.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

namespace {

using Clock = std::chrono::steady_clock;
using problem::vi;

// outside: a leaf that does not meet the region (a half of a coarse cell
// on its edge); never evaluated, never in W.
enum class Status : std::uint8_t { unknown, good, uncertain, bad, outside };

struct Node {
  GridCell cell;
  int depth = 0;             // halvings in v and z
  int depth_l = 0;           // halvings in v_L
  char split = 's';          // how it was split (GridResult::tree)
  std::int64_t child = -1;  // the first of its children; -1 for a leaf
  Status status = Status::unknown;
  GridCell image{};         // the K-step enclosure (leaves whose K steps all passed)
  bool has_image = false;
  std::uint32_t steps = 0;  // K
};

// Without a leader dimension every cell and box has the same l, so these
// reduce to the (v, z) plane.
bool meets(const GridCell& a, const GridCell& b) {
  return a.v_lo <= b.v_hi && b.v_lo <= a.v_hi && a.z_lo <= b.z_hi && b.z_lo <= a.z_hi && a.l_lo <= b.l_hi &&
         b.l_lo <= a.l_hi;
}
bool contains(const GridCell& outer, const GridCell& inner) {
  return outer.v_lo <= inner.v_lo && inner.v_hi <= outer.v_hi && outer.z_lo <= inner.z_lo && inner.z_hi <= outer.z_hi &&
         outer.l_lo <= inner.l_lo && inner.l_hi <= outer.l_hi;
}

// The leader speeds the grid must cover: what the class reaches from the
// target's (docs/grid.md, "The leader").
Range leader_region(const CertifyProblem& pr, const GridTarget& target) {
  const Range from = target.leader ? *target.leader : pr.domain[vi(Var::v_leader)];
  switch (pr.leader.kind) {
    case LeaderClass::stationary: return {Rational(0), Rational(0)};
    case LeaderClass::constant: return from;
    case LeaderClass::braking: return {Rational(0), from.hi};
    case LeaderClass::bounded: return {Rational(0), pr.leader.max_speed};
  }
  return from;
}

// The smallest power of two >= x (x > 0), as a double.
double power_of_two_above(double x) {
  int exp = 0;
  const double m = std::frexp(x, &exp);  // x = m 2^exp, m in [0.5, 1)
  return m == 0.5 ? std::ldexp(1.0, exp - 1) : std::ldexp(1.0, exp);
}

class Grid {
 public:
  Grid(const CertifyProblem& pr, const Range& rv, const Range& rz, const Range& rl, const GridTarget& target,
       const GridOptions& o)
      : pr_(pr), target_(target), options_(o), p_(problem::params_over_box<Interval>(pr)) {
    axis_ = pr.leader.kind != LeaderClass::stationary && rl.lo < rl.hi;
    const Interval v = enclosing_interval(rv), z = enclosing_interval(rz), l = enclosing_interval(rl);
    leader_ = pr.leader.kind == LeaderClass::stationary ? Interval(0) : l;
    outer_ = {v.inf(), v.sup(), z.inf(), z.sup(), leader_.inf(), leader_.sup()};
    const Interval v_lo = enclosing_interval({rv.lo, rv.lo}), v_hi = enclosing_interval({rv.hi, rv.hi});
    const Interval z_lo = enclosing_interval({rz.lo, rz.lo}), z_hi = enclosing_interval({rz.hi, rz.hi});
    // The leader's speeds stay in rl by its class, so its images are held
    // to outer_ only.
    inner_ = {v_lo.sup(), v_hi.inf(), z_lo.sup(), z_hi.inf(), outer_.l_lo, outer_.l_hi};
    const unsigned n = std::max(1u, o.cells);
    width_v_ = power_of_two_above(std::max((outer_.v_hi - outer_.v_lo) / n, 1e-300));
    width_z_ = power_of_two_above(std::max((outer_.z_hi - outer_.z_lo) / n, 1e-300));
    origin_v_ = std::floor(outer_.v_lo / width_v_) * width_v_;
    origin_z_ = std::floor(outer_.z_lo / width_z_) * width_z_;
    cells_v_ = std::max(1u, static_cast<unsigned>(std::ceil((outer_.v_hi - origin_v_) / width_v_)));
    cells_z_ = std::max(1u, static_cast<unsigned>(std::ceil((outer_.z_hi - origin_z_) / width_z_)));
    if (axis_) {
      // One coarse cell along v_L (two where the range straddles a power of
      // two): split_kind() halves v_L only where its spread matters.
      width_l_ = power_of_two_above(std::max(outer_.l_hi - outer_.l_lo, 1e-300));
      origin_l_ = std::floor(outer_.l_lo / width_l_) * width_l_;
      cells_l_ = std::max(1u, static_cast<unsigned>(std::ceil((outer_.l_hi - origin_l_) / width_l_)));
    }
    for (unsigned i = 0; i < cells_v_; ++i)
      for (unsigned j = 0; j < cells_z_; ++j)
        for (unsigned m = 0; m < cells_l_; ++m) {
          Node n;
          n.cell = {origin_v_ + i * width_v_, origin_v_ + (i + 1) * width_v_, origin_z_ + j * width_z_,
                    origin_z_ + (j + 1) * width_z_, outer_.l_lo, outer_.l_hi};
          if (axis_) n.cell.l_lo = origin_l_ + m * width_l_, n.cell.l_hi = origin_l_ + (m + 1) * width_l_;
          nodes_.push_back(n);
        }
    // The target's leader speeds (within the region: a bounded leader has
    // none above its top).
    const Interval tl = enclosing_interval(target.leader ? *target.leader : pr.domain[vi(Var::v_leader)]);
    target_l_ = leader_;
    if (axis_ && tl.inf() <= leader_.sup() && leader_.inf() <= tl.sup())
      target_l_ = Interval(std::max(tl.inf(), leader_.inf()), std::min(tl.sup(), leader_.sup()));
    else if (axis_)
      target_outside_ = true;
    e_ = enclosing_interval(pr.domain[vi(Var::e)]);
    {
      const Range& e = pr.domain[vi(Var::e)];
      const Range& d = pr.domain[vi(Var::dawdle)];
      const bool dawdles = model_info(pr.model, pr.parameters).has_disturbance;
      if (o.mean_value && e.lo == e.hi && Rational(0) < e.lo && (!dawdles || d.lo == d.hi))
        stepper_ = std::make_unique<QrStepper>(pr.model, pr.parameters, e.lo, dawdles ? d.lo : Rational(0),
                                               parameter_ranges(pr));
    }
    dawdle_ = enclosing_interval(pr.domain[vi(Var::dawdle)]);
    dawdle2_ = enclosing_interval(pr.domain[vi(Var::dawdle2)]);
    centered_ = std::make_unique<CenteredMargins>(pr);
    if (pr.leader.kind == LeaderClass::bounded) {
      max_speed_ = enclosing_interval({pr.leader.max_speed, pr.leader.max_speed});
      if (pr.leader.max_accel) max_accel_ = enclosing_interval({*pr.leader.max_accel, *pr.leader.max_accel});
      if (pr.leader.max_decel) max_decel_ = enclosing_interval({*pr.leader.max_decel, *pr.leader.max_decel});
    }
  }

  GridResult run() {
    const auto t0 = Clock::now();
    GridResult out;
    out.origin_v = origin_v_, out.origin_z = origin_z_, out.width_v = width_v_, out.width_z = width_z_;
    out.cells_v = cells_v_, out.cells_z = cells_z_;
    out.leader_axis = axis_;
    out.origin_l = origin_l_, out.width_l = width_l_, out.cells_l = cells_l_;
    if (!(e_.inf() > 0)) {
      out.note = "the step e must be bounded away from 0 to grid";
      return out;
    }
    if (target_outside_) return out;
    const unsigned threads =
        std::max(1u, options_.threads ? options_.threads : std::thread::hardware_concurrency());
    if (options_.seconds > 0)
      deadline_ = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.seconds));
    for (;;) {
      // Cells left unevaluated at the deadline stay unknown, so nothing is
      // certified from a round cut short.
      if (!evaluate_unknown(threads, out)) {
        out.note = "the time limit was reached";
        in_w_.assign(nodes_.size(), 0);  // W is not known for a round cut short
        break;
      }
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
    int depth_l = 0;
    for (const Node& n : nodes_)
      if (n.child < 0) {
        ++leaves;
        out.depth = std::max(out.depth, n.depth);
        depth_l = std::max(depth_l, n.depth_l);
        if (n.status == Status::bad) ++out.bad;
        if (in_w_[&n - nodes_.data()]) {
          out.invariant.push_back(n.cell);
          out.invariant_steps.push_back(n.steps);
        }
      }
    out.leaves = leaves;
    out.uniform_leaves = static_cast<std::uint64_t>(cells_v_) * cells_z_ * cells_l_ << (2 * out.depth + depth_l);
    for (unsigned r = 0; r < cells_v_ * cells_z_ * cells_l_; ++r) write_tree(r, out.tree);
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
      out += n.split;
      for (int k = 0; k < children(n); ++k) write_tree(n.child + k, out);
    } else {
      out += in_w_[i] ? std::to_string(n.steps) : std::string("o");
    }
  }

  // Children of a split: "s" halves every dimension, "p" the (v, z)
  // plane only, "l" v_L only.
  int children(char split) const { return split == 'l' ? 2 : split == 'p' || !axis_ ? 4 : 8; }
  int children(const Node& n) const { return children(n.split); }

  // The cell as evaluated: clipped to the region, rounded outward.
  GridCell clipped(const GridCell& c) const {
    return {std::max(c.v_lo, outer_.v_lo), std::min(c.v_hi, outer_.v_hi), std::max(c.z_lo, outer_.z_lo),
            std::min(c.z_hi, outer_.z_hi), std::max(c.l_lo, outer_.l_lo), std::min(c.l_hi, outer_.l_hi)};
  }

  // Every speed a bounded leader can have one step after any speed of l:
  // its free next speed (problem::build steps constant and braking leaders
  // itself and reads no free speed for them).
  Interval bounded_step(const Interval& l) const {
    const double lo = max_decel_ ? std::max(0.0, (l - e_ * *max_decel_).inf()) : 0.0;
    const double hi = max_accel_ ? std::min(max_speed_.sup(), (l + e_ * *max_accel_).sup()) : max_speed_.sup();
    return Interval(lo, hi);
  }

  // Status, enclosure and K of one cell (docs/grid.md, "one cell").
  void evaluate(Node& n, std::uint64_t& model_steps, std::uint64_t max_steps = 0) const {
    if (max_steps == 0) max_steps = options_.max_steps;
    const GridCell c = clipped(n.cell);
    std::vector<Interval> x(var_count, Interval(0));
    x[vi(Var::v)] = Interval(c.v_lo, c.v_hi);
    x[vi(Var::z)] = Interval(c.z_lo, c.z_hi);
    x[vi(Var::v_leader)] = x[vi(Var::v_leader_next)] = x[vi(Var::v_leader_next2)] = leader_;
    if (axis_) x[vi(Var::v_leader)] = Interval(c.l_lo, c.l_hi);
    x[vi(Var::e)] = e_;
    x[vi(Var::dawdle)] = dawdle_;
    x[vi(Var::dawdle2)] = dawdle2_;
    problem::parameter_box_into(pr_, x);
    const double wv = n.cell.v_hi - n.cell.v_lo, wz = n.cell.z_hi - n.cell.z_lo, wl = n.cell.l_hi - n.cell.l_lo;
    const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2, ml = (c.l_lo + c.l_hi) / 2;
    const bool free_leader = axis_ && pr_.leader.kind == LeaderClass::bounded;
    QrStepper::Frame frame;
    if (stepper_) {
      const UpwardRounding upward;
      frame = QrStepper::frame_of(to_fast(x[vi(Var::v)]), to_fast(x[vi(Var::z)]));
    }
    for (std::uint64_t k = 0; k < max_steps; ++k) {
      if (free_leader) {
        x[vi(Var::v_leader_next)] = bounded_step(x[vi(Var::v_leader)]);
        x[vi(Var::v_leader_next2)] = bounded_step(x[vi(Var::v_leader_next)]);
      }
      const problem::Built<Interval> b = problem::build(pr_, p_, x);
      const Status s = step_status(b, k == 0, x);
      if (s != Status::good) {
        n.status = s;
        return;
      }
      State<Interval> next = b.t.next_state();
      if (stepper_) tighten(frame, b.t, next);
      x[vi(Var::v)] = next.v;
      x[vi(Var::z)] = next.z;
      if (axis_) x[vi(Var::v_leader)] = next.v_leader;
      ++model_steps;
      n.steps = static_cast<std::uint32_t>(k + 1);
      const double lo_v = next.v.inf(), hi_v = next.v.sup(), lo_z = next.z.inf(), hi_z = next.z.sup();
      if (!std::isfinite(lo_v) || !std::isfinite(hi_v) || !std::isfinite(lo_z) || !std::isfinite(hi_z)) {
        n.status = Status::uncertain;
        return;
      }
      // Enough steps once the enclosure has moved about a cell, or grown to
      // twice its size (more steps would only widen it).
      double moved = std::max(std::abs((lo_v + hi_v) / 2 - mv) / wv, std::abs((lo_z + hi_z) / 2 - mz) / wz);
      double grown = std::max((hi_v - lo_v) / wv, (hi_z - lo_z) / wz);
      if (axis_) {
        const Interval& l = x[vi(Var::v_leader)];
        moved = std::max(moved, std::abs(l.inf() / 2 + l.sup() / 2 - ml) / wl);
        grown = std::max(grown, (l.sup() - l.inf()) / wl);
      }
      if (moved >= 1 || grown >= 2) break;
    }
    n.image = {x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup(), outer_.l_lo,
               outer_.l_hi};
    if (axis_) n.image.l_lo = x[vi(Var::v_leader)].inf(), n.image.l_hi = x[vi(Var::v_leader)].sup();
    n.has_image = true;
    n.status = contains(inner_, n.image) ? Status::good : Status::uncertain;
  }

  // The next state's box met with the cell's mean-value enclosure (both
  // hold every state the cell can reach), the frame moved on; where that
  // cannot be enclosed, the frame restarts from the box.
  void tighten(QrStepper::Frame& frame, const Transition<Interval>& t, State<Interval>& next) const {
    const UpwardRounding upward;
    QrStepper::Vec enc;
    if (stepper_->step(frame, to_fast(t.now.v_leader), to_fast(t.v_leader_next), enc)) {
      auto meet = [](const Interval& a, const FastInterval& b) {
        const double lo = std::max(a.inf(), b.inf()), hi = std::min(a.sup(), b.sup());
        return lo <= hi ? Interval(lo, hi) : a;
      };
      next.v = meet(next.v, enc[0]);
      next.z = meet(next.z, enc[1]);
    } else {
      frame = QrStepper::frame_of(to_fast(next.v), to_fast(next.z));
    }
  }

  // good: the premises, definedness and every obligation certainly hold on
  // the transition; bad (first step only): certainly violated on all of it.
  Status step_status(const problem::Built<Interval>& b, bool first, const std::vector<Interval>& x) const {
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
    std::size_t index = 0;
    for (const auto& o : obligations(pr_.principle, p_, b.t, pr_.options)) {
      const std::size_t k = index++;
      if (o.definedness) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      for (const auto& c : b.leader_conditions) premises = premises & c.holds();
      if (certainly_not(premises)) continue;
      const Tri h = o.conclusion.holds();
      // Where plain intervals cannot tell, the margin's mean-value form.
      if (!certainly(h) && !certainly_not(h) && centered_->holds(k, x)) continue;
      if (!certainly(h)) fail(certainly(premises) && certainly_not(h));
    }
    return s;
  }

  // False when the deadline cut the round short.
  bool evaluate_unknown(unsigned threads, GridResult& out) {
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& n = nodes_[i];
      if (n.child >= 0 || n.status != Status::unknown) continue;
      if (!meets(n.cell, outer_)) n.status = Status::outside;
      else todo.push_back(i);
    }
    std::vector<std::uint64_t> steps(threads, 0);
    std::atomic<bool> late{false};
    auto work = [&](unsigned t) {
      for (std::size_t k = t; k < todo.size(); k += threads) {
        if (k % 8 == t % 8 && Clock::now() > deadline_) late = true;
        if (late) return;
        evaluate(nodes_[todo[k]], steps[t]);
        count_progress(&ProgressCounters::cells, options_.progress, 1);
      }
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
    return !late;
  }

  // Leaves that meet a box (closed), appended to out.
  void query(const GridCell& box, std::vector<std::int64_t>& out) const {
    auto index = [](double x, double origin, double w, unsigned n) {
      const double k = std::floor((x - origin) / w);
      return static_cast<long>(std::clamp(k, 0.0, static_cast<double>(n - 1)));
    };
    const long i0 = index(box.v_lo, origin_v_, width_v_, cells_v_), i1 = index(box.v_hi, origin_v_, width_v_, cells_v_);
    const long j0 = index(box.z_lo, origin_z_, width_z_, cells_z_), j1 = index(box.z_hi, origin_z_, width_z_, cells_z_);
    long m0 = 0, m1 = 0;
    if (axis_) m0 = index(box.l_lo, origin_l_, width_l_, cells_l_), m1 = index(box.l_hi, origin_l_, width_l_, cells_l_);
    // A box on a coarse edge also meets the cell before it.
    for (long i = std::max(0L, i0 - 1); i <= std::min<long>(cells_v_ - 1, i1 + 1); ++i)
      for (long j = std::max(0L, j0 - 1); j <= std::min<long>(cells_z_ - 1, j1 + 1); ++j)
        for (long m = std::max(0L, m0 - 1); m <= std::min<long>(cells_l_ - 1, m1 + 1); ++m)
          descend((i * cells_z_ + j) * cells_l_ + m, box, out);
  }
  // The successors of a cell whose enclosure is `image`: the leaves that
  // meet it in more than a face wherever it has width. A point of the image
  // on a face lies also in a leaf on the image's side of that face, so W
  // still holds every point of the image (docs/grid.md, "W"). This keeps
  // the slabs of a constant leader's speeds apart: a cell's v_L edges are
  // its image's.
  void successors(const GridCell& image, std::vector<std::int64_t>& out) const {
    query(image, out);
    auto touches_only = [](double lo, double hi, double a, double b) { return lo < hi && (b == lo || a == hi); };
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](std::int64_t j) {
                               const GridCell& c = nodes_[j].cell;
                               return touches_only(image.v_lo, image.v_hi, c.v_lo, c.v_hi) ||
                                      touches_only(image.z_lo, image.z_hi, c.z_lo, c.z_hi) ||
                                      touches_only(image.l_lo, image.l_hi, c.l_lo, c.l_hi);
                             }),
              out.end());
  }
  void descend(std::int64_t i, const GridCell& box, std::vector<std::int64_t>& out) const {
    const Node& n = nodes_[i];
    if (!meets(n.cell, box)) return;
    if (n.child < 0) {
      out.push_back(i);
      return;
    }
    for (int k = 0; k < children(n); ++k) descend(n.child + k, box, out);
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
      successors(nodes_[i].image, succ);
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
        return meets(c, {v.inf(), v.sup(), z.inf(), z.sup(), target_l_.inf(), target_l_.sup()});
      }
      case GridTarget::equilibrium: {
        const Interval tv = enclosing_interval(target_.v);
        const double lo = std::max(c.v_lo, tv.inf()), hi = std::min(c.v_hi, tv.sup());
        if (lo > hi || c.l_lo > target_l_.sup() || target_l_.inf() > c.l_hi) return false;
        const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
        return z.inf() <= c.z_hi && c.z_lo <= z.sup();
      }
      case GridTarget::premises: {
        const double l_lo = std::max(c.l_lo, target_l_.inf()), l_hi = std::min(c.l_hi, target_l_.sup());
        if (l_lo > l_hi) return false;
        const State<Interval> s{Interval(c.v_lo, c.v_hi), Interval(c.z_lo, c.z_hi), Interval(l_lo, l_hi)};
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
    const double l_lo = std::max(c.l_lo, target_l_.inf()), l_hi = std::min(c.l_hi, target_l_.sup());
    switch (target_.kind) {
      case GridTarget::box: {
        const Interval v = enclosing_interval(target_.v), z = enclosing_interval(target_.z);
        return {std::max(c.v_lo, v.inf()), std::min(c.v_hi, v.sup()), std::max(c.z_lo, z.inf()),
                std::min(c.z_hi, z.sup()), l_lo, l_hi};
      }
      case GridTarget::equilibrium: {
        const Interval tv = enclosing_interval(target_.v);
        const double lo = std::max(c.v_lo, tv.inf()), hi = std::min(c.v_hi, tv.sup());
        const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
        return {lo, hi, std::max(c.z_lo, z.inf()), std::min(c.z_hi, z.sup()), l_lo, l_hi};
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
    if (!cut || depth > 36) return false;
    for (double x : {cut->v_lo, cut->v_hi})
      if (box.v_lo < x && x < box.v_hi) {
        GridCell a = box, b = box;
        a.v_hi = b.v_lo = x;
        return covered(a, depth + 1) && covered(b, depth + 1);
      }
    for (double x : {cut->z_lo, cut->z_hi})
      if (box.z_lo < x && x < box.z_hi) {
        GridCell a = box, b = box;
        a.z_hi = b.z_lo = x;
        return covered(a, depth + 1) && covered(b, depth + 1);
      }
    for (double x : {cut->l_lo, cut->l_hi})
      if (box.l_lo < x && x < box.l_hi) {
        GridCell a = box, b = box;
        a.l_hi = b.l_lo = x;
        return covered(a, depth + 1) && covered(b, depth + 1);
      }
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

  bool can_split(const Node& n) const {
    const int max = static_cast<int>(options_.max_depth);
    return n.depth < max || (axis_ && n.depth_l < max);
  }

  // Which dimensions to halve. Without a leader dimension, v and z. With
  // one, the cell's K steps are enclosed again from its middle leader
  // speed: when that leaves the (v, z) enclosure nearly as wide (95% or
  // more), the leader's spread is not what keeps the cell out of W, and
  // only v and z are halved; when it narrows it to a quarter or less, only
  // v_L; otherwise all.
  char split_kind(const Node& n, GridResult& out) const {
    const int max = static_cast<int>(options_.max_depth);
    if (!axis_) return 's';
    if (n.depth_l >= max) return 'p';
    if (n.depth >= max) return 'l';
    Node point = n;
    point.cell.l_lo = point.cell.l_hi = (n.cell.l_lo + n.cell.l_hi) / 2;
    point.has_image = false;
    std::uint64_t steps = 0;
    evaluate(point, steps, n.has_image ? n.steps : 0);
    out.model_steps += steps;
    if (!n.has_image) return point.has_image ? 's' : 'p';
    if (!point.has_image) return 'p';
    // Halving v and z halves K with them, so a leader's share of the
    // enclosure stays the same at every depth: a cell whose enclosure the
    // middle speed narrows by a tenth stays that much too wide however fine
    // it is cut in the plane. So v_L is halved too unless its share is
    // negligible.
    auto w = [](double lo, double hi) { return std::max(hi - lo, 1e-300); };
    const double r = std::max(w(point.image.v_lo, point.image.v_hi) / w(n.image.v_lo, n.image.v_hi),
                              w(point.image.z_lo, point.image.z_hi) / w(n.image.z_lo, n.image.z_hi));
    return r <= 0.25 ? 'l' : r < 0.95 ? 's' : 'p';
  }

  // The leaves the target can reach through the cells' images (a leaf
  // whose steps failed reaches nothing further): only they decide whether
  // W covers the target, so only they are worth refining.
  std::vector<char> reach() const {
    std::vector<char> out(nodes_.size(), 0);
    std::vector<std::int64_t> stack, near;
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].child < 0 && nodes_[i].status != Status::outside && meets_target(nodes_[i].cell)) {
        out[i] = 1;
        stack.push_back(static_cast<std::int64_t>(i));
      }
    while (!stack.empty()) {
      const Node& n = nodes_[stack.back()];
      stack.pop_back();
      if (!n.has_image) continue;
      near.clear();
      successors(n.image, near);
      for (std::int64_t j : near)
        if (!out[j] && nodes_[j].status != Status::outside) {
          out[j] = 1;
          stack.push_back(j);
        }
    }
    return out;
  }

  // Halve the leaves outside W that could still join it and that the
  // target can reach: those the target needs, and those touching W (its
  // boundary), or all of them while W is empty. False when nothing is
  // left to refine or the budget is spent.
  bool refine(const std::vector<std::int64_t>& missing, GridResult& out) {
    bool any_w = false;
    for (std::size_t i = 0; i < nodes_.size() && !any_w; ++i) any_w = in_w_[i];
    std::vector<std::int64_t> chosen;
    std::vector<char> pick(nodes_.size(), 0);
    for (std::int64_t i : missing)
      if (nodes_[i].status != Status::bad && can_split(nodes_[i])) pick[i] = 1;
    const std::vector<char> reached = reach();
    std::vector<std::int64_t> near;
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const Node& n = nodes_[i];
      if (n.child >= 0 || in_w_[i] || pick[i] || !reached[i] || n.status == Status::bad || n.status == Status::outside ||
          !can_split(n))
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
    std::uint64_t leaves = 0, added = 0;
    for (const Node& n : nodes_) leaves += n.child < 0;
    std::vector<char> how(chosen.size());
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      how[k] = split_kind(nodes_[chosen[k]], out);
      added += children(how[k]) - 1;
    }
    if (leaves + added > options_.max_leaves) {
      out.note = "the budget of " + std::to_string(options_.max_leaves) + " cells was reached";
      return false;
    }
    for (std::size_t m = 0; m < chosen.size(); ++m) {
      const std::int64_t i = chosen[m];
      const char split = how[m];
      const GridCell c = nodes_[i].cell;
      const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2, ml = (c.l_lo + c.l_hi) / 2;  // exact: dyadic
      const std::int64_t first = static_cast<std::int64_t>(nodes_.size());
      const bool plane = split != 'l', halve_l = axis_ && split != 'p';
      for (int k = 0; k < children(split); ++k) {
        Node n;
        n.cell = c;
        n.depth = nodes_[i].depth + plane;
        n.depth_l = nodes_[i].depth_l + halve_l;
        // The bits of k, high to low: v, z (plane), then v_L.
        const int bits_l = halve_l ? 1 : 0;
        if (plane) {
          ((k >> (bits_l + 1)) & 1 ? n.cell.v_lo : n.cell.v_hi) = mv;
          ((k >> bits_l) & 1 ? n.cell.z_lo : n.cell.z_hi) = mz;
        }
        if (halve_l) ((k & 1) ? n.cell.l_lo : n.cell.l_hi) = ml;
        nodes_.push_back(n);
      }
      nodes_[i].child = first;
      nodes_[i].split = split;
    }
    return true;
  }

 public:
  bool target_outside_ = false;
  Clock::time_point deadline_ = Clock::time_point::max();

 private:
  const CertifyProblem& pr_;
  GridTarget target_;
  GridOptions options_;
  Params<Interval> p_;
  GridCell outer_{}, inner_{};
  bool axis_ = false;  // the leader's speed is a dimension
  double origin_v_ = 0, origin_z_ = 0, origin_l_ = 0, width_v_ = 1, width_z_ = 1, width_l_ = 0;
  unsigned cells_v_ = 1, cells_z_ = 1, cells_l_ = 1;
  std::vector<Node> nodes_;
  std::vector<char> in_w_;
  Interval leader_{0}, target_l_{0}, e_{0}, dawdle_{0}, dawdle2_{0};
  Interval max_speed_{0};
  std::unique_ptr<QrStepper> stepper_;  // point e and dawdling: mean-value images
  std::unique_ptr<CenteredMargins> centered_;  // the obligations' margins in mean-value form
  std::optional<Interval> max_accel_, max_decel_;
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
  // Over a parameter box every cell is proved for every value in it; z is
  // the spacing itself (a gap variable would move the cells with zeta).
  if (problem.gap_from) throw std::invalid_argument("a grid over a ranging jam spacing needs z as the spacing");
  const Range region_l = leader_region(problem, target);
  Grid grid(problem, region_v, region_z, region_l, target, options);
  const bool leader_outside = problem.leader.kind != LeaderClass::stationary && target.leader && !within(*target.leader, region_l);
  switch (target.kind) {
    case GridTarget::box:
      grid.target_outside_ = grid.target_outside_ || !within(target.v, region_v) || !within(target.z, region_z);
      break;
    case GridTarget::equilibrium: {
      // Every zeta and tau of the box (tau > 0).
      const Range zeta = parameter_range(problem, ParameterId::zeta), tau = parameter_range(problem, ParameterId::tau);
      const Rational lo = zeta.lo + (Rational(0) <= target.v.lo ? tau.lo : tau.hi) * target.v.lo;
      const Rational hi = zeta.hi + (Rational(0) <= target.v.hi ? tau.hi : tau.lo) * target.v.hi;
      grid.target_outside_ = grid.target_outside_ || !within(target.v, region_v) || !within({lo, hi}, region_z);
      break;
    }
    case GridTarget::premises:
      // Every premise state of the domain is a start: a region short of
      // the domain leaves some out.
      grid.target_outside_ = grid.target_outside_ || !within(problem.domain[static_cast<int>(Var::v)], region_v) ||
                             !within(problem.domain[static_cast<int>(Var::z)], region_z);
      break;
  }
  grid.target_outside_ = grid.target_outside_ || leader_outside;
  GridResult out = grid.run();
  out.v = region_v, out.z = region_z;
  if (problem.leader.kind != LeaderClass::stationary) out.leader = region_l;
  if (grid.target_outside_) out.note = "the target does not lie in the grid's region";
  return out;
}

}  // namespace cfcert
