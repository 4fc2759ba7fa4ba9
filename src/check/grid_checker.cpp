// The grid invariant checker (check/checker.hpp, docs/grid.md): rebuilds
// the cells from the certificate's tree and re-proves every cell of W, the
// initial set's cover and the lead-in trace, without the grid engine.
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <thread>
#include <type_traits>

#include "cfcert/check/checker.hpp"
#include "cfcert/check/mean_value.hpp"
#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert::check {

namespace {

using problem::vi;

// Without a leader dimension, l is the one leader range of every cell
// and box, so the tests below reduce to the (v, z) plane.
struct Box {
  double v_lo, v_hi, z_lo, z_hi, l_lo, l_hi;
};
struct Cell : Box {
  bool in_w = false;
  std::uint32_t steps = 0;
};

bool meet(const Box& a, const Box& b) {
  return a.v_lo <= b.v_hi && b.v_lo <= a.v_hi && a.z_lo <= b.z_hi && b.z_lo <= a.z_hi && a.l_lo <= b.l_hi &&
         b.l_lo <= a.l_hi;
}
bool inside(const Box& inner, const Box& outer) {
  return outer.v_lo <= inner.v_lo && inner.v_hi <= outer.v_hi && outer.z_lo <= inner.z_lo && inner.z_hi <= outer.z_hi &&
         outer.l_lo <= inner.l_lo && inner.l_hi <= outer.l_hi;
}
Box clip(const Box& a, const Box& b) {
  return {std::max(a.v_lo, b.v_lo), std::min(a.v_hi, b.v_hi), std::max(a.z_lo, b.z_lo),
          std::min(a.z_hi, b.z_hi), std::max(a.l_lo, b.l_lo), std::min(a.l_hi, b.l_hi)};
}
// Does the cell touch the image only on a face where the image has width?
// Then every point of the image on that face lies also in a cell on the
// image's side of it (docs/grid.md, "Why it is sound"), and the cell need
// not be in W.
bool face_only(const Box& image, const Box& cell) {
  auto touches = [](double lo, double hi, double a, double b) { return lo < hi && (b == lo || a == hi); };
  return touches(image.v_lo, image.v_hi, cell.v_lo, cell.v_hi) || touches(image.z_lo, image.z_hi, cell.z_lo, cell.z_hi) ||
         touches(image.l_lo, image.l_hi, cell.l_lo, cell.l_hi);
}
// a ∩ b where both hold the same states (never empty in exact arithmetic;
// should rounding make it so, a is kept).
Interval meet(const Interval& a, const Interval& b) {
  const double lo = std::max(a.inf(), b.inf()), hi = std::min(a.sup(), b.sup());
  return lo <= hi ? Interval(lo, hi) : a;
}
// One step of a mean-value set: the plain image `next` met with the set's
// enclosure (both hold every state reached), or, where the set cannot be
// stepped, the set restarted from the plain image.
void tighten(const MeanValueStep& stepper, MeanValueStep::Set& set, const Interval& vl, const Interval& vl_next,
             State<Interval>& next) {
  std::array<Interval, 2> enc;
  if (stepper.step(set, vl, vl_next, enc)) {
    next.v = meet(next.v, enc[0]);
    next.z = meet(next.z, enc[1]);
  } else {
    set = MeanValueStep::of_box(next.v, next.z);
  }
}
bool empty(const Box& b) { return b.v_lo > b.v_hi || b.z_lo > b.z_hi || b.l_lo > b.l_hi; }

std::string box_text(const Box& b, bool with_leader) {
  std::ostringstream s;
  s.precision(17);
  s << "v in [" << b.v_lo << ", " << b.v_hi << "], z in [" << b.z_lo << ", " << b.z_hi << "]";
  if (with_leader) s << ", v_L in [" << b.l_lo << ", " << b.l_hi << "]";
  return s.str();
}

// The double equal to q, if there is one.
std::optional<double> exact_double(const Rational& q) {
  const double d = to_nearest_double(q);
  if (!std::isfinite(d) || rational_from_double(d) != q) return std::nullopt;
  return d;
}

class GridCheck {
 public:
  GridCheck(const CertifyProblem& pr, const GridProof& g) : pr_(pr), g_(g), p_(problem::params_over_box<Interval>(pr)) {}

  std::string run(const InitialSet& initial) {
    if (std::string why = setup(); !why.empty()) return why;
    if (std::string why = build(); !why.empty()) return why;
    // What the leader's speeds start from: the lead-in's end, or the
    // initial set's.
    Box end{};
    std::optional<Range> from;
    std::vector<Box> tube_ends;
    if (g_.lead_in && !g_.lead_ins.empty()) return "a grid has either one lead-in trace or tubes from the line, not both";
    if (g_.lead_in) {
      if (std::string why = lead_in(initial, end); !why.empty()) return why;
      from = Range{rational_from_double(end.l_lo), rational_from_double(end.l_hi)};
      // Without a leader dimension the end is judged in the (v, z) plane.
      if (!axis_) end.l_lo = outer_.l_lo, end.l_hi = outer_.l_hi;
    } else if (!g_.lead_ins.empty()) {
      if (std::string why = tubes(initial, tube_ends); !why.empty()) return why;
      from = Range{Rational(0), Rational(0)};
    } else if (initial.kind != InitialKind::premises && initial.v_leader) {
      from = *initial.v_leader;
    }
    if (std::string why = leader(from); !why.empty()) return why;
    for (const Cell& c : cells_)
      if (c.in_w)
        if (std::string why = prove_cell(c); !why.empty()) return why;
    if (g_.lead_in) {
      if (!inside(end, outer_) || !covered(end)) return "the lead-in trace ends at " + text(end) + ", not inside W";
      return {};
    }
    for (std::size_t k = 0; k < tube_ends.size(); ++k) {
      Box b = tube_ends[k];
      b.l_lo = outer_.l_lo, b.l_hi = outer_.l_hi;
      if (!inside(b, outer_) || !covered(b))
        return "the tube from v in [" + to_exact_string(g_.lead_ins[k].v0) + ", " + to_exact_string(*g_.lead_ins[k].v0_to) +
               "] ends at " + text(b) + ", not inside W";
    }
    if (!tube_ends.empty()) return {};
    return target(initial);
  }
  std::uint64_t cells() const { return cells_.size(); }
  std::uint64_t in_w() const { return std::count_if(cells_.begin(), cells_.end(), [](const Cell& c) { return c.in_w; }); }

 private:
  std::string text(const Box& b) const { return box_text(b, axis_); }

  // The step, and the leader's speeds at every step without a leader
  // dimension (its class's range, or the certificate's narrower one,
  // checked in leader()), or its region with one.
  std::string setup() {
    e_ = enclosing_interval(pr_.domain[vi(Var::e)]);
    if (!(e_.inf() > 0)) return "the step e is not bounded away from 0";
    axis_ = g_.leader_axis.has_value();
    if (axis_) {
      if (pr_.leader.kind == LeaderClass::stationary) return "a stationary leader has no speed dimension";
      if (g_.leader) return "a grid with a leader dimension has no other leader range";
      leader_ = enclosing_interval(g_.leader_axis->region);
    } else {
      const Range& l = pr_.domain[vi(Var::v_leader)];
      switch (pr_.leader.kind) {
        case LeaderClass::stationary: leader_ = Interval(0); break;
        case LeaderClass::constant: leader_ = enclosing_interval(l); break;
        case LeaderClass::braking: leader_ = enclosing_interval({Rational(0), l.hi}); break;
        case LeaderClass::bounded: leader_ = enclosing_interval({Rational(0), pr_.leader.max_speed}); break;
      }
      if (g_.leader) leader_ = enclosing_interval(*g_.leader);
    }
    // The engine tightens each step's box by a mean-value enclosure
    // wherever the step and the dawdling are single values; so does this
    // check, with its own (check/mean_value), or its enclosures would be
    // the wider ones.
    const Range& e = pr_.domain[vi(Var::e)];
    const Range& d = pr_.domain[vi(Var::dawdle)];
    const bool dawdles = model_info(pr_.model, pr_.parameters).has_disturbance;
    if (e.lo == e.hi && (!dawdles || d.lo == d.hi))
      stepper_ = std::make_unique<MeanValueStep>(pr_.model, pr_.parameters, e.lo, dawdles ? d.lo : Rational(0),
                                                  parameter_ranges(pr_));
    if (pr_.leader.kind == LeaderClass::bounded) {
      max_speed_ = enclosing_interval({pr_.leader.max_speed, pr_.leader.max_speed});
      if (pr_.leader.max_accel) max_accel_ = enclosing_interval({*pr_.leader.max_accel, *pr_.leader.max_accel});
      if (pr_.leader.max_decel) max_decel_ = enclosing_interval({*pr_.leader.max_decel, *pr_.leader.max_decel});
    }
    return {};
  }

  // One axis of the coarsest grid: exact doubles, positive width, covering
  // the region's range.
  struct Axis {
    double origin = 0, width = 0;
    unsigned cells = 1;
  };
  static std::string axis(const char* name, const Range& region, const Rational& origin, const Rational& width,
                          unsigned cells, Axis& out) {
    const auto o = exact_double(origin), w = exact_double(width);
    if (!o || !w) return std::string("the grid's origin and width in ") + name + " must be doubles";
    if (!(Rational(0) < width) || cells == 0) return std::string("the grid must have cells of positive width in ") + name;
    if (!(region.lo < region.hi)) return std::string("the region must have width in ") + name;
    if (region.lo < origin || origin + width * Rational(static_cast<long>(cells)) < region.hi)
      return std::string("the coarsest grid does not cover the region in ") + name;
    out = {*o, *w, cells};
    return {};
  }
  // The edges of coarse cell i along an axis, which must be what the exact
  // numbers say, or the cover of the region could have gaps between
  // rounded edges.
  static bool exact_edges(const Axis& a, const Rational& origin, const Rational& width, unsigned i) {
    return rational_from_double(a.origin + i * a.width) == origin + width * Rational(static_cast<long>(i)) &&
           rational_from_double(a.origin + (i + 1) * a.width) == origin + width * Rational(static_cast<long>(i + 1));
  }

  // The cells, from the coarsest grid and the tree; the bucket index.
  std::string build() {
    if (std::string why = axis("v", g_.v, g_.origin_v, g_.width_v, g_.cells_v, av_); !why.empty()) return why;
    if (std::string why = axis("z", g_.z, g_.origin_z, g_.width_z, g_.cells_z, az_); !why.empty()) return why;
    if (axis_) {
      const auto& l = *g_.leader_axis;
      if (std::string why = axis("v_L", l.region, l.origin, l.width, l.cells, al_); !why.empty()) return why;
    }
    if (static_cast<std::uint64_t>(av_.cells) * az_.cells * al_.cells > 1u << 20) return "too many coarse cells";
    const Interval rv = enclosing_interval(g_.v), rz = enclosing_interval(g_.z);
    outer_ = {rv.inf(), rv.sup(), rz.inf(), rz.sup(), leader_.inf(), leader_.sup()};
    // The leader's speeds stay in the region by its class; v and z must
    // provably stay inside the rational region.
    inner_ = {enclosing_interval({g_.v.lo, g_.v.lo}).sup(), enclosing_interval({g_.v.hi, g_.v.hi}).inf(),
              enclosing_interval({g_.z.lo, g_.z.lo}).sup(), enclosing_interval({g_.z.hi, g_.z.hi}).inf(),
              outer_.l_lo, outer_.l_hi};
    std::istringstream in(g_.tree);
    std::string token;
    std::vector<std::string> tokens;
    while (in >> token) tokens.push_back(token);
    std::size_t at = 0;
    for (unsigned i = 0; i < av_.cells; ++i)
      for (unsigned j = 0; j < az_.cells; ++j)
        for (unsigned m = 0; m < al_.cells; ++m) {
          Cell root;
          static_cast<Box&>(root) = {av_.origin + i * av_.width, av_.origin + (i + 1) * av_.width,
                                     az_.origin + j * az_.width, az_.origin + (j + 1) * az_.width, outer_.l_lo, outer_.l_hi};
          if (axis_) root.l_lo = al_.origin + m * al_.width, root.l_hi = al_.origin + (m + 1) * al_.width;
          if (!exact_edges(av_, g_.origin_v, g_.width_v, i) || !exact_edges(az_, g_.origin_z, g_.width_z, j) ||
              (axis_ && !exact_edges(al_, g_.leader_axis->origin, g_.leader_axis->width, m)))
            return "the coarse cell " + std::to_string(i) + ", " + std::to_string(j) +
                   (axis_ ? ", " + std::to_string(m) : std::string()) + " has edges that are not exact doubles";
          if (std::string why = parse(tokens, at, root, 0); !why.empty()) return why;
        }
    if (at != tokens.size()) return "the tree has " + std::to_string(tokens.size() - at) + " entries past its end";
    // Buckets as fine as the finest cell, at most 2^20 of them.
    double fine_v = av_.width, fine_z = az_.width, fine_l = al_.width;
    for (const Cell& c : cells_)
      fine_v = std::min(fine_v, c.v_hi - c.v_lo), fine_z = std::min(fine_z, c.z_hi - c.z_lo),
      fine_l = std::min(fine_l, c.l_hi - c.l_lo);
    bucket_v_ = fine_v, bucket_z_ = fine_z, bucket_l_ = axis_ ? fine_l : 1;
    // Counted in doubles and halved there, so that no count past a long's
    // range is ever converted (the tree's depth bounds them as well).
    double cv = std::ceil(av_.cells * av_.width / bucket_v_), cz = std::ceil(az_.cells * az_.width / bucket_z_);
    double cl = axis_ ? std::ceil(al_.cells * al_.width / bucket_l_) : 1;
    while (cv * cz * cl > (1 << 20)) {
      bucket_v_ *= 2, bucket_z_ *= 2, cv = std::ceil(cv / 2), cz = std::ceil(cz / 2);
      if (axis_) bucket_l_ *= 2, cl = std::ceil(cl / 2);
    }
    if (!(cv >= 1 && cz >= 1 && cl >= 1)) return "the grid's cells cannot be indexed";
    nv_ = static_cast<long>(cv), nz_ = static_cast<long>(cz), nl_ = static_cast<long>(cl);
    buckets_.assign(static_cast<std::size_t>(nv_ * nz_ * nl_), {});
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      const Cell& c = cells_[k];
      for (long a = index_v(c.v_lo); a <= index_v(c.v_hi); ++a)
        for (long b = index_z(c.z_lo); b <= index_z(c.z_hi); ++b)
          for (long d = index_l(c.l_lo); d <= index_l(c.l_hi); ++d) buckets_[(a * nz_ + b) * nl_ + d].push_back(k);
    }
    return {};
  }
  std::string parse(const std::vector<std::string>& tokens, std::size_t& at, const Cell& c, int depth) {
    if (at >= tokens.size()) return "the tree ends early";
    const std::string& t = tokens[at++];
    // "s" halves every dimension; with a leader dimension, "p" the (v, z)
    // plane only and "l" v_L only.
    if (t == "s" || (axis_ && (t == "p" || t == "l"))) {
      const bool plane = t != "l", halve_l = axis_ && t != "p";
      const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2, ml = (c.l_lo + c.l_hi) / 2;
      auto halves = [](double lo, double mid, double hi) {
        return lo < mid && mid < hi && rational_from_double(mid) * Rational(2) == rational_from_double(lo) + rational_from_double(hi);
      };
      if (depth >= static_cast<int>(max_grid_depth) || (plane && (!halves(c.v_lo, mv, c.v_hi) || !halves(c.z_lo, mz, c.z_hi))) ||
          (halve_l && !halves(c.l_lo, ml, c.l_hi)))
        return "the tree splits too deep";
      // Children in the engine's order: the bits of k, high to low, halve
      // v, z (plane), then v_L; a set bit takes the upper half.
      const int bits_l = halve_l ? 1 : 0, count = (plane ? 4 : 1) << bits_l;
      for (int k = 0; k < count; ++k) {
        Cell child;
        static_cast<Box&>(child) = c;
        if (plane) {
          ((k >> (bits_l + 1)) & 1 ? child.v_lo : child.v_hi) = mv;
          ((k >> bits_l) & 1 ? child.z_lo : child.z_hi) = mz;
        }
        if (halve_l) ((k & 1) ? child.l_lo : child.l_hi) = ml;
        if (std::string why = parse(tokens, at, child, depth + 1); !why.empty()) return why;
      }
      return {};
    }
    Cell leaf = c;
    if (t != "o") {
      char* end = nullptr;
      const unsigned long k = std::strtoul(t.c_str(), &end, 10);
      if (*end != '\0' || k == 0 || k > max_cell_steps)
        return "tree entry " + std::to_string(at - 1) + " is \"" + (t.size() > 20 ? t.substr(0, 17) + "..." : t) +
               "\", not " + (axis_ ? "s, p, l" : "s") + ", o or a step count of at most " + std::to_string(max_cell_steps);
      leaf.in_w = true;
      leaf.steps = static_cast<std::uint32_t>(k);
    }
    // A cell wholly outside the region (touching it at most) may only be outside W.
    if (leaf.in_w && empty(clip(leaf, outer_))) return "a cell of W lies outside the region";
    cells_.push_back(leaf);
    return {};
  }

  // Clamped as a double first: a far point must not overflow the long.
  long index(double x, double origin, double bucket, long n) const {
    const double k = std::floor((x - origin) / bucket);
    if (!(k > 0)) return 0;  // NaN too: meeting() looks at every cell then
    return k >= static_cast<double>(n - 1) ? n - 1 : static_cast<long>(k);
  }
  long index_v(double x) const { return index(x, av_.origin, bucket_v_, nv_); }
  long index_z(double x) const { return index(x, az_.origin, bucket_z_, nz_); }
  long index_l(double x) const { return axis_ ? index(x, al_.origin, bucket_l_, nl_) : 0; }
  // The cells meeting a box (closed), each once.
  std::vector<std::size_t> meeting(const Box& b) const {
    std::vector<std::size_t> out;
    // A box with a bound that is not a number meets every cell.
    for (double x : {b.v_lo, b.v_hi, b.z_lo, b.z_hi, b.l_lo, b.l_hi})
      if (std::isnan(x)) {
        for (std::size_t k = 0; k < cells_.size(); ++k) out.push_back(k);
        return out;
      }
    for (long a = std::max(0L, index_v(b.v_lo) - 1); a <= std::min(nv_ - 1, index_v(b.v_hi) + 1); ++a)
      for (long c = std::max(0L, index_z(b.z_lo) - 1); c <= std::min(nz_ - 1, index_z(b.z_hi) + 1); ++c)
        for (long d = std::max(0L, index_l(b.l_lo) - 1); d <= std::min(nl_ - 1, index_l(b.l_hi) + 1); ++d)
          for (std::size_t k : buckets_[(a * nz_ + c) * nl_ + d])
            if (meet(b, cells_[k])) out.push_back(k);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // The leader's speeds from `from` (the initial set's, or the lead-in's
  // end): with a leader dimension they must lie in its region (the cells
  // prove that the class keeps them there); without one, a range narrower
  // than the class's must hold every speed the leader can see from them
  // (a constant leader keeps its speed; a braking one stays in [0, it]).
  std::string leader(const std::optional<Range>& from) const {
    auto text = [](const Range& r) { return "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]"; };
    if (axis_) {
      Range start = from ? *from : pr_.domain[vi(Var::v_leader)];
      if (pr_.leader.kind == LeaderClass::bounded && pr_.leader.max_speed < start.hi) start.hi = pr_.leader.max_speed;
      const Range& region = g_.leader_axis->region;
      if (start.lo < region.lo || region.hi < start.hi)
        return "the leader's initial speeds " + text(start) + " do not lie in the grid's leader region " + text(region);
      return {};
    }
    if (!g_.leader) return {};
    const Range& g = *g_.leader;
    const bool moving = pr_.leader.kind == LeaderClass::constant || pr_.leader.kind == LeaderClass::braking;
    if (!moving) return "a leader range narrower than the class's is only for constant and braking leaders";
    // Without the initial set's speeds, the domain's (the spec's default).
    const Range start = from ? *from : pr_.domain[vi(Var::v_leader)];
    const Range seen = pr_.leader.kind == LeaderClass::constant ? start : Range{Rational(0), start.hi};
    if (seen.lo < g.lo || g.hi < seen.hi)
      return "the leader range " + text(g) + " does not hold the speeds " + text(seen) + " the initial states' leader can see";
    return {};
  }

  // Every speed a bounded leader can have one step after any speed of l.
  Interval bounded_step(const Interval& l) const {
    const double lo = max_decel_ ? std::max(0.0, (l - e_ * *max_decel_).inf()) : 0.0;
    const double hi = max_accel_ ? std::min(max_speed_.sup(), (l + e_ * *max_accel_).sup()) : max_speed_.sup();
    return Interval(lo, hi);
  }

  // One step's transition keeps the principle: its state form, the model
  // defined, every obligation whose premises may hold.
  template <class N>
  std::string step_kept(const problem::Built<N>& b, const Params<N>& p, const std::vector<N>* x = nullptr) const {
    if (auto c = premise_condition(pr_.principle, p, b.t.now))
      if (!certainly(c->holds())) return std::string("the state form ") + principle_info(pr_.principle).premise_form + " is not proved";
    if (!certainly(b.defined)) return "the model is not proved defined";
    std::size_t index = 0;
    for (const auto& o : obligations(pr_.principle, p, b.t, pr_.options)) {
      const std::size_t k = index++;
      if (o.definedness) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      for (const auto& c : b.leader_conditions) premises = premises & c.holds();
      if (!certainly_not(premises) && !certainly(o.conclusion.holds())) {
        if constexpr (std::is_same_v<N, Interval>)
          if (x && !certainly_not(o.conclusion.holds()) && centred_margin_holds(k, *x)) continue;
        return std::string(o.name) + " is not proved";
      }
    }
    return {};
  }

  struct Margins {
    sym::Program program;
    std::vector<int> node;
    std::vector<bool> strict;
    std::unique_ptr<sym::Evaluator<Interval>> values;
    std::unique_ptr<sym::Evaluator<Grad<Interval>>> slopes;
  };
  mutable std::unique_ptr<Margins> margins_;  // built on first use
  // Obligation k's conclusion over the box x by the mean-value form of its
  // margin, m(c) + dm/dv(X) (v - c_v) + dm/dz(X) (z - c_z): plain intervals
  // subtract v(t) from v(t+e) as two unrelated enclosures.
  bool centred_margin_holds(std::size_t k, const std::vector<Interval>& x) const {
    const Margins& m = centred_margins();
    if (k >= m.node.size() || m.node[k] < 0) return false;
    const std::size_t node = static_cast<std::size_t>(m.node[k]);
    std::vector<Grad<Interval>> over(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) over[i] = Grad<Interval>::constant(x[i]);
    over[vi(Var::v)] = Grad<Interval>::variable(x[vi(Var::v)], 0, 2);
    over[vi(Var::z)] = Grad<Interval>::variable(x[vi(Var::z)], 1, 2);
    std::vector<Interval> centre = x;
    const double cv = std::clamp(0.5 * x[vi(Var::v)].inf() + 0.5 * x[vi(Var::v)].sup(), x[vi(Var::v)].inf(), x[vi(Var::v)].sup());
    const double cz = std::clamp(0.5 * x[vi(Var::z)].inf() + 0.5 * x[vi(Var::z)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup());
    centre[vi(Var::v)] = Interval(cv);
    centre[vi(Var::z)] = Interval(cz);
    std::vector<Grad<Interval>> g;
    std::vector<Interval> f;
    if (m.slopes->run(over, g) != sym::EvalStatus::ok || m.values->run(centre, f) != sym::EvalStatus::ok) return false;
    const Interval lower = f[node] + g[node].partial(0) * (x[vi(Var::v)] - Interval(cv)) +
                           g[node].partial(1) * (x[vi(Var::z)] - Interval(cz));
    return m.strict[k] ? lower.inf() > 0 : lower.inf() >= 0;
  }
  // The margins' program, built on first use (before any thread runs).
  const Margins& centred_margins() const {
    if (!margins_) {
      auto m = std::make_unique<Margins>();
      {
        sym::ScopedProgram scope(m->program);
        std::vector<sym::Expr> vars;
        for (int i = 0; i < var_count; ++i) vars.push_back(sym::Expr::variable(i));
        const Params<sym::Expr> pe = problem::params_at(pr_, vars);
        const problem::Built<sym::Expr> be = problem::build(pr_, pe, vars);
        for (const auto& o : obligations(pr_.principle, pe, be.t, pr_.options)) {
          m->node.push_back(o.definedness ? -1 : o.conclusion.margin().id);
          m->strict.push_back(o.conclusion.strict);
        }
      }
      m->values = std::make_unique<sym::Evaluator<Interval>>(m->program);
      m->slopes = std::make_unique<sym::Evaluator<Grad<Interval>>>(m->program);
      margins_ = std::move(m);
    }
    return *margins_;
  }

  std::string prove_cell(const Cell& c) const {
    const Box box = clip(c, outer_);
    std::vector<Interval> x(var_count, Interval(0));
    x[vi(Var::v)] = Interval(box.v_lo, box.v_hi);
    x[vi(Var::z)] = Interval(box.z_lo, box.z_hi);
    x[vi(Var::v_leader)] = x[vi(Var::v_leader_next)] = x[vi(Var::v_leader_next2)] = leader_;
    if (axis_) x[vi(Var::v_leader)] = Interval(box.l_lo, box.l_hi);
    x[vi(Var::e)] = e_;
    x[vi(Var::dawdle)] = enclosing_interval(pr_.domain[vi(Var::dawdle)]);
    x[vi(Var::dawdle2)] = enclosing_interval(pr_.domain[vi(Var::dawdle2)]);
    problem::parameter_box_into(pr_, x);
    const bool free_leader = axis_ && pr_.leader.kind == LeaderClass::bounded;
    MeanValueStep::Set frame;
    if (stepper_) frame = MeanValueStep::of_box(x[vi(Var::v)], x[vi(Var::z)]);
    for (std::uint32_t k = 0; k < c.steps; ++k) {
      if (free_leader) {
        x[vi(Var::v_leader_next)] = bounded_step(x[vi(Var::v_leader)]);
        x[vi(Var::v_leader_next2)] = bounded_step(x[vi(Var::v_leader_next)]);
      }
      const problem::Built<Interval> b = problem::build(pr_, p_, x);
      if (std::string why = step_kept(b, p_, &x); !why.empty())
        return "the cell " + text(box) + ", step " + std::to_string(k + 1) + " of " + std::to_string(c.steps) + ": " + why;
      State<Interval> next = b.t.next_state();
      if (stepper_) {
        // Both the box and the mean-value enclosure hold every state the
        // cell reaches, so their meet does.
        tighten(*stepper_, frame, b.t.now.v_leader, b.t.v_leader_next, next);
      }
      x[vi(Var::v)] = next.v;
      x[vi(Var::z)] = next.z;
      if (axis_) x[vi(Var::v_leader)] = next.v_leader;
    }
    Box image{x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup(), outer_.l_lo, outer_.l_hi};
    if (axis_) image.l_lo = x[vi(Var::v_leader)].inf(), image.l_hi = x[vi(Var::v_leader)].sup();
    if (!inside(image, inner_))
      return "the cell " + text(box) + ": after " + std::to_string(c.steps) + " steps the state may leave the region (" +
             text(image) + ")";
    for (std::size_t k : meeting(image))
      if (!cells_[k].in_w && !face_only(image, cells_[k]))
        return "the cell " + text(box) + ": after " + std::to_string(c.steps) + " steps the state may enter the cell " +
               text(cells_[k]) + ", which is not in W";
    return {};
  }

  // Is the box inside the union of W's cells? The cells of W meeting it cut
  // it into pieces on their edges; each piece must lie in one of them.
  bool covered(const Box& b) const {
    std::vector<std::size_t> w;
    for (std::size_t k : meeting(b))
      if (cells_[k].in_w) w.push_back(k);
    std::vector<double> vs = {b.v_lo, b.v_hi}, zs = {b.z_lo, b.z_hi}, ls = {b.l_lo, b.l_hi};
    auto cut = [](std::vector<double>& xs, double lo, double hi, std::initializer_list<double> edges) {
      for (double x : edges)
        if (lo < x && x < hi) xs.push_back(x);
    };
    for (std::size_t k : w) {
      const Cell& c = cells_[k];
      cut(vs, b.v_lo, b.v_hi, {c.v_lo, c.v_hi});
      cut(zs, b.z_lo, b.z_hi, {c.z_lo, c.z_hi});
      cut(ls, b.l_lo, b.l_hi, {c.l_lo, c.l_hi});
    }
    auto pieces = [](std::vector<double>& xs) {
      std::sort(xs.begin(), xs.end());
      xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
      std::vector<std::pair<double, double>> out;
      if (xs.size() == 1) out.push_back({xs[0], xs[0]});
      for (std::size_t i = 0; i + 1 < xs.size(); ++i) out.push_back({xs[i], xs[i + 1]});
      return out;
    };
    const auto pv = pieces(vs), pz = pieces(zs), pl = pieces(ls);
    for (const auto& [v0, v1] : pv)
      for (const auto& [z0, z1] : pz)
        for (const auto& [l0, l1] : pl) {
          const Box piece{v0, v1, z0, z1, l0, l1};
          bool in = false;
          for (std::size_t k : w) in = in || inside(piece, cells_[k]);
          if (!in) return false;
        }
    return true;
  }

  std::string target(const InitialSet& initial) const {
    // Every zeta and tau of the parameter box (tau > 0): the line's lowest
    // and highest z over the initial speeds.
    const Range zeta = parameter_range(pr_, ParameterId::zeta), tau = parameter_range(pr_, ParameterId::tau);
    const Range line{zeta.lo + (Rational(0) <= initial.v.lo ? tau.lo : tau.hi) * initial.v.lo,
                     zeta.hi + (Rational(0) <= initial.v.hi ? tau.hi : tau.lo) * initial.v.hi};
    auto within = [](const Range& a, const Range& b) { return !(a.lo < b.lo) && !(b.hi < a.hi); };
    switch (initial.kind) {
      case InitialKind::box:
        if (!within(initial.v, g_.v) || !within(initial.z, g_.z)) return "the initial box does not lie in the region";
        break;
      case InitialKind::equilibrium:
        if (!within(initial.v, g_.v) || !within(line, g_.z))
          return "the initial equilibrium states do not lie in the region";
        break;
      case InitialKind::premises:
        if (g_.v.lo != pr_.domain[vi(Var::v)].lo || g_.v.hi != pr_.domain[vi(Var::v)].hi ||
            g_.z.lo != pr_.domain[vi(Var::z)].lo || g_.z.hi != pr_.domain[vi(Var::z)].hi)
          return "for an initial set of premises, the region must be the domain";
        break;
    }
    const Interval tv = enclosing_interval(initial.v), tz = enclosing_interval(initial.z);
    // The initial leader speeds (in the region, by leader()).
    Interval tl = leader_;
    if (axis_) {
      const Interval l = enclosing_interval(initial.kind != InitialKind::premises && initial.v_leader
                                                ? *initial.v_leader
                                                : pr_.domain[vi(Var::v_leader)]);
      tl = Interval(std::max(l.inf(), leader_.inf()), std::min(l.sup(), leader_.sup()));
    }
    for (const Cell& c : cells_) {
      if (c.in_w) continue;
      const Box k = clip(c, outer_);
      if (empty(k)) continue;
      Box part = k;
      part.l_lo = std::max(k.l_lo, tl.inf()), part.l_hi = std::min(k.l_hi, tl.sup());
      switch (initial.kind) {
        case InitialKind::box:
          part.v_lo = std::max(k.v_lo, tv.inf()), part.v_hi = std::min(k.v_hi, tv.sup());
          part.z_lo = std::max(k.z_lo, tz.inf()), part.z_hi = std::min(k.z_hi, tz.sup());
          break;
        case InitialKind::equilibrium: {
          const double lo = std::max(k.v_lo, tv.inf()), hi = std::min(k.v_hi, tv.sup());
          if (lo > hi) continue;
          const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
          part.v_lo = lo, part.v_hi = hi;
          part.z_lo = std::max(k.z_lo, z.inf()), part.z_hi = std::min(k.z_hi, z.sup());
          break;
        }
        case InitialKind::premises: {
          if (empty(part)) continue;
          const State<Interval> s{Interval(k.v_lo, k.v_hi), Interval(k.z_lo, k.z_hi), Interval(part.l_lo, part.l_hi)};
          bool possible = true;
          for (PrincipleId id : pr_.premises)
            if (auto cond = premise_condition(id, p_, s)) possible = possible && !certainly_not(cond->holds());
          if (possible) return "initial states may lie in the cell " + text(k) + ", which is not in W";
          continue;
        }
      }
      if (empty(part)) continue;
      if (!covered(part)) return "the initial states in " + text(part) + " are not in W";
    }
    return {};
  }

  template <class N> N shorten(const N& x) const {
    if constexpr (std::is_same_v<N, RationalInterval>) return x.bounded(trace_max_bits, trace_keep_bits);
    else return x;
  }
  template <class N> std::string trace(const LeadIn& l, Box& end) const {
    const Params<N> p = problem::params_over_box<N>(pr_);
    std::vector<N> x(var_count, N(0));
    problem::parameter_box_into(pr_, x);
    x[vi(Var::v)] = num::lift<N>(l.v0);
    x[vi(Var::z)] = num::lift<N>(l.z0);
    x[vi(Var::v_leader)] = pr_.leader.kind == LeaderClass::stationary ? N(0) : num::lift<N>(l.v_leader0);
    x[vi(Var::e)] = num::lift<N>(l.e);
    // Every dawdling the spec admits, at every step.
    for (Var d : {Var::dawdle, Var::dawdle2}) {
      const Range& r = pr_.domain[vi(d)];
      if constexpr (std::is_same_v<N, RationalInterval>) x[vi(d)] = RationalInterval(r.lo, r.hi);
      else x[vi(d)] = enclosing_interval(r);
    }
    for (std::uint64_t k = 0; k < l.steps; ++k) {
      const problem::Built<N> b = problem::build(pr_, p, x);
      if (std::string why = step_kept(b, p, &x); !why.empty())
        return "the lead-in trace, step " + std::to_string(k + 1) + " of " + std::to_string(l.steps) + ": " + why;
      const State<N> next = b.t.next_state();
      x[vi(Var::v)] = shorten(next.v);
      x[vi(Var::z)] = shorten(next.z);
      x[vi(Var::v_leader)] = next.v_leader;
    }
    end = {num::lower(x[vi(Var::v)]), num::upper(x[vi(Var::v)]), num::lower(x[vi(Var::z)]), num::upper(x[vi(Var::z)]),
           num::lower(x[vi(Var::v_leader)]), num::upper(x[vi(Var::v_leader)])};
    return {};
  }
  // A lead-in the engine enclosed by Lohner's QR method: enclosed again
  // here, each step's box the plain image met with this checker's own
  // mean-value set, and every step from the box proved.
  std::string qr_trace(const LeadIn& l, Box& end) const {
    const Range& d = pr_.domain[vi(Var::dawdle)];
    const MeanValueStep stepper(pr_.model, pr_.parameters, l.e,
                                model_info(pr_.model, pr_.parameters).has_disturbance ? d.lo : Rational(0),
                                parameter_ranges(pr_));
    std::vector<Interval> x(var_count, Interval(0));
    problem::parameter_box_into(pr_, x);
    x[vi(Var::v)] = num::lift<Interval>(l.v0);
    x[vi(Var::z)] = num::lift<Interval>(l.z0);
    x[vi(Var::v_leader)] = pr_.leader.kind == LeaderClass::stationary ? Interval(0) : num::lift<Interval>(l.v_leader0);
    x[vi(Var::e)] = e_;
    x[vi(Var::dawdle)] = x[vi(Var::dawdle2)] = enclosing_interval(d);
    MeanValueStep::Set set = MeanValueStep::of_box(x[vi(Var::v)], x[vi(Var::z)]);
    for (std::uint64_t k = 0; k < l.steps; ++k) {
      const problem::Built<Interval> b = problem::build(pr_, p_, x);
      if (std::string why = step_kept(b, p_, &x); !why.empty())
        return "the lead-in trace, step " + std::to_string(k + 1) + " of " + std::to_string(l.steps) + ": " + why;
      State<Interval> next = b.t.next_state();
      // At rest for good: the box maps into itself behind a leader whose
      // speed no longer changes, so it holds every later state.
      const Interval& vl = b.t.now.v_leader;
      const Interval& vl_next = b.t.v_leader_next;
      const bool leader_fixed = vl.inf() == vl_next.inf() && vl.sup() == vl_next.sup() &&
                                (pr_.leader.kind != LeaderClass::braking || (vl.inf() == 0 && vl.sup() == 0));
      if (leader_fixed && x[vi(Var::v)].inf() <= next.v.inf() && next.v.sup() <= x[vi(Var::v)].sup() &&
          x[vi(Var::z)].inf() <= next.z.inf() && next.z.sup() <= x[vi(Var::z)].sup())
        break;
      tighten(stepper, set, vl, vl_next, next);
      x[vi(Var::v)] = next.v;
      x[vi(Var::z)] = next.z;
      x[vi(Var::v_leader)] = next.v_leader;
    }
    end = {x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup(),
           x[vi(Var::v_leader)].inf(), x[vi(Var::v_leader)].sup()};
    return {};
  }
  // Tubes from the equilibrium line: consecutive segments that together
  // are the initial set, each enclosed again here from the whole segment
  // (the set m + A r with A = [[1, 0], [tau, 1]], r_0 over the segment),
  // every step from its box proved; their end boxes, in order.
  std::string tubes(const InitialSet& initial, std::vector<Box>& ends) const {
    const Range& e = pr_.domain[vi(Var::e)];
    if (initial.kind != InitialKind::equilibrium) return "tubes from the line need an equilibrium initial set";
    if (pr_.leader.kind != LeaderClass::stationary) return "tubes from the line need a stationary leader";
    if (!pr_.ranged.empty()) return "tubes from the line are not taken over ranging parameters";
    if (e.lo != e.hi) return "tubes from the line need the domain's one step";
    const Range& d = pr_.domain[vi(Var::dawdle)];
    if (model_info(pr_.model, pr_.parameters).has_disturbance && d.lo != d.hi)
      return "tubes from the line cannot stand for a range of dawdling";
    const std::vector<LeadIn>& list = g_.lead_ins;
    for (std::size_t k = 0; k < list.size(); ++k) {
      const LeadIn& l = list[k];
      const std::string name = "tube " + std::to_string(k);
      if (!l.v0_to) return name + " has no segment end";
      if (*l.v0_to < l.v0) return name + " has an empty segment";
      if (k == 0 ? l.v0 != initial.v.lo : l.v0 != *list[k - 1].v0_to)
        return name + " starts at v = " + to_exact_string(l.v0) + ", not where " +
               (k == 0 ? "the initial set starts" : "the tube before it ends");
      if (l.z0 != pr_.parameters[ParameterId::zeta] + pr_.parameters[ParameterId::tau] * l.v0)
        return name + " does not start on the equilibrium line";
      if (l.v_leader0 != Rational(0)) return name + " starts behind a moving leader";
      if (l.e != e.lo) return name + "'s step must be the domain's one step";
      if (l.arithmetic != TraceArithmetic::qr) return name + " must be enclosed by the QR method";
      if (l.steps > max_trace_steps)
        return name + " has " + std::to_string(l.steps) + " steps, more than the " + std::to_string(max_trace_steps) +
               " a trace may have";
    }
    if (list.empty() || *list.back().v0_to != initial.v.hi) return "the tubes do not reach the end of the initial set";
    const MeanValueStep stepper(pr_.model, pr_.parameters, e.lo,
                                model_info(pr_.model, pr_.parameters).has_disturbance ? d.lo : Rational(0));
    const Interval tau = num::lift<Interval>(pr_.parameters[ParameterId::tau]);
    const Interval zeta = num::lift<Interval>(pr_.parameters[ParameterId::zeta]);
    // Each tube alone (two at a time on the two cores), its failure or its
    // end box; reported in order.
    centred_margins();
    std::vector<std::string> why(list.size());
    ends.assign(list.size(), Box{});
    auto one = [&](std::size_t k) -> std::string {
      const LeadIn& l = list[k];
      std::vector<Interval> x(var_count, Interval(0));
      const Interval v = enclosing_interval(Range{l.v0, *l.v0_to});
      x[vi(Var::v)] = v;
      x[vi(Var::z)] = zeta + tau * v;
      x[vi(Var::e)] = e_;
      x[vi(Var::dawdle)] = x[vi(Var::dawdle2)] = enclosing_interval(d);
      MeanValueStep::Set set;
      const double vm = std::clamp(0.5 * v.inf() + 0.5 * v.sup(), v.inf(), v.sup());
      const Interval zm = zeta + tau * Interval(vm);
      set.m = {vm, 0.5 * zm.inf() + 0.5 * zm.sup()};
      set.a = {Interval(1), Interval(0), tau, Interval(1)};
      set.r = {v - Interval(vm), zm - Interval(set.m[1])};
      // The first step from the segment's box in outward-rounded intervals,
      // or else in exact rational ones: its ends may be the principle's own
      // bounds (v = mu), which a double enclosure would overstep.
      if (l.steps > 0 && !step_kept(problem::build(pr_, p_, x), p_, &x).empty()) {
        const Params<RationalInterval> exact = problem::params_over_box<RationalInterval>(pr_);
        std::vector<RationalInterval> q(var_count, RationalInterval(Rational(0)));
        q[vi(Var::v)] = RationalInterval(l.v0, *l.v0_to);
        q[vi(Var::z)] = num::lift<RationalInterval>(pr_.parameters[ParameterId::zeta]) +
                        num::lift<RationalInterval>(pr_.parameters[ParameterId::tau]) * q[vi(Var::v)];
        q[vi(Var::e)] = RationalInterval(e.lo);
        q[vi(Var::dawdle)] = q[vi(Var::dawdle2)] = RationalInterval(d.lo, d.hi);
        if (std::string why = step_kept(problem::build(pr_, exact, q), exact); !why.empty())
          return "tube " + std::to_string(k) + ", step 1 of " + std::to_string(l.steps) + ": " + why;
      }
      for (std::uint64_t s = 0; s < l.steps; ++s) {
        const problem::Built<Interval> b = problem::build(pr_, p_, x);
        if (std::string why = s == 0 ? std::string() : step_kept(b, p_, &x); !why.empty())
          return "tube " + std::to_string(k) + ", step " + std::to_string(s + 1) + " of " + std::to_string(l.steps) + ": " + why;
        if (s == 0 && !certainly(b.defined)) return "tube " + std::to_string(k) + ", step 1: the model is not proved defined";
        State<Interval> next = b.t.next_state();
        tighten(stepper, set, b.t.now.v_leader, b.t.v_leader_next, next);
        x[vi(Var::v)] = next.v;
        x[vi(Var::z)] = next.z;
      }
      ends[k] = {x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup(), 0.0, 0.0};
      return {};
    };
    auto work = [&](std::size_t first) {
      for (std::size_t k = first; k < list.size(); k += 2) why[k] = one(k);
    };
    {
      std::thread second(work, 1);
      work(0);
      second.join();
    }
    for (const std::string& w : why)
      if (!w.empty()) return w;
    return {};
  }

  // The lead-in's every step, and its end box (v_L included).
  std::string lead_in(const InitialSet& initial, Box& end) const {
    const LeadIn& l = *g_.lead_in;
    const Range& e = pr_.domain[vi(Var::e)];
    if (initial.kind != InitialKind::box || initial.v.lo != initial.v.hi || initial.z.lo != initial.z.hi ||
        initial.v.lo != l.v0 || initial.z.lo != l.z0)
      return "the lead-in trace must start at the initial set's one state";
    if (pr_.leader.kind != LeaderClass::stationary &&
        (!initial.v_leader || initial.v_leader->lo != initial.v_leader->hi || initial.v_leader->lo != l.v_leader0))
      return "the lead-in trace must start at the initial set's one leader speed";
    if (pr_.leader.kind == LeaderClass::bounded) return "a lead-in trace cannot stand for a bounded leader class";
    if (e.lo != e.hi || e.lo != l.e) return "the lead-in trace's step must be the domain's one step";
    if (l.steps > max_trace_steps)
      return "the lead-in trace has " + std::to_string(l.steps) + " steps, more than the " + std::to_string(max_trace_steps) +
             " a trace may have";
    const Range& d = pr_.domain[vi(Var::dawdle)];
    if (model_info(pr_.model, pr_.parameters).has_disturbance && d.lo != d.hi && l.arithmetic == TraceArithmetic::qr)
      return "a lead-in trace under a range of dawdling must enclose every sequence (interval or exact arithmetic)";
    const std::string why = l.arithmetic == TraceArithmetic::exact ? trace<RationalInterval>(l, end)
                            : l.arithmetic == TraceArithmetic::qr  ? qr_trace(l, end)
                                                                   : trace<Interval>(l, end);
    return why;
  }

  const CertifyProblem& pr_;
  const GridProof& g_;
  Params<Interval> p_;
  bool axis_ = false;  // the leader's speed is a dimension
  Axis av_, az_, al_;
  std::vector<Cell> cells_;
  std::vector<std::vector<std::size_t>> buckets_;
  double bucket_v_ = 1, bucket_z_ = 1, bucket_l_ = 1;
  long nv_ = 1, nz_ = 1, nl_ = 1;
  Box outer_{}, inner_{};
  Interval leader_{0}, e_{0}, max_speed_{0};
  std::optional<Interval> max_accel_, max_decel_;
  std::unique_ptr<MeanValueStep> stepper_;  // a single step and dawdling
};

}  // namespace

CheckOutcome check_grid(const CertifyProblem& problem, const InitialSet& initial, const GridProof& proof) {
  CheckOutcome out;
  if (problem.question != Question::principle || !problem.templates.empty() || problem.equilibrium_line) {
    out.failure = "a grid invariant answers a principle's question over the (v, z) plane";
    return out;
  }
  if (problem.gap_from) {
    out.failure = "a grid invariant over a parameter range needs z as the spacing, not a gap";
    return out;
  }
  GridCheck check(problem, proof);
  out.failure = check.run(initial);
  out.valid = out.failure.empty();
  out.leaves = check.in_w();
  return out;
}

}  // namespace cfcert::check
