// The grid invariant checker (check/checker.hpp, docs/grid.md): rebuilds
// the cells from the certificate's tree and re-proves every cell of W, the
// initial set's cover and the lead-in trace, without the grid engine.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/enclosure.hpp"
#include "cfcert/engine/problem.hpp"

namespace cfcert::check {

namespace {

using problem::vi;

struct Cell {
  double v_lo, v_hi, z_lo, z_hi;
  bool in_w = false;
  std::uint32_t steps = 0;
};
struct Box2 {
  double v_lo, v_hi, z_lo, z_hi;
};

bool meet(const Box2& a, const Cell& b) {
  return a.v_lo <= b.v_hi && b.v_lo <= a.v_hi && a.z_lo <= b.z_hi && b.z_lo <= a.z_hi;
}

std::string box_text(const Box2& b) {
  std::ostringstream s;
  s.precision(17);
  s << "v in [" << b.v_lo << ", " << b.v_hi << "], z in [" << b.z_lo << ", " << b.z_hi << "]";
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
  GridCheck(const CertifyProblem& pr, const GridProof& g) : pr_(pr), g_(g), p_(lift_params<Interval>(pr.parameters)) {}

  std::string run(const InitialSet& initial) {
    if (std::string why = build(); !why.empty()) return why;
    if (std::string why = leader(initial); !why.empty()) return why;
    for (const Cell& c : cells_)
      if (c.in_w)
        if (std::string why = prove_cell(c); !why.empty()) return why;
    if (g_.lead_in) return lead_in(initial);
    return target(initial);
  }
  std::uint64_t cells() const { return cells_.size(); }
  std::uint64_t in_w() const { return std::count_if(cells_.begin(), cells_.end(), [](const Cell& c) { return c.in_w; }); }

 private:
  // The cells, from the coarsest grid and the tree; the bucket index.
  std::string build() {
    const auto ov = exact_double(g_.origin_v), oz = exact_double(g_.origin_z);
    const auto wv = exact_double(g_.width_v), wz = exact_double(g_.width_z);
    if (!ov || !oz || !wv || !wz) return "the grid's origin and widths must be doubles";
    if (!(Rational(0) < g_.width_v) || !(Rational(0) < g_.width_z) || g_.cells_v == 0 || g_.cells_z == 0)
      return "the grid must have cells of positive width";
    if (!(g_.v.lo < g_.v.hi) || !(g_.z.lo < g_.z.hi)) return "the region must have width in v and z";
    if (g_.v.lo < g_.origin_v || g_.z.lo < g_.origin_z ||
        g_.origin_v + g_.width_v * Rational(static_cast<long>(g_.cells_v)) < g_.v.hi ||
        g_.origin_z + g_.width_z * Rational(static_cast<long>(g_.cells_z)) < g_.z.hi)
      return "the coarsest grid does not cover the region";
    if (static_cast<std::uint64_t>(g_.cells_v) * g_.cells_z > 1u << 20) return "too many coarse cells";
    std::istringstream in(g_.tree);
    std::string token;
    std::vector<std::string> tokens;
    while (in >> token) tokens.push_back(token);
    std::size_t at = 0;
    for (unsigned i = 0; i < g_.cells_v; ++i)
      for (unsigned j = 0; j < g_.cells_z; ++j) {
        // The cells are what the exact numbers say, or the cover of the
        // region could have gaps between rounded edges.
        const Cell root{*ov + i * *wv, *ov + (i + 1) * *wv, *oz + j * *wz, *oz + (j + 1) * *wz};
        if (rational_from_double(root.v_lo) != g_.origin_v + g_.width_v * Rational(static_cast<long>(i)) ||
            rational_from_double(root.v_hi) != g_.origin_v + g_.width_v * Rational(static_cast<long>(i + 1)) ||
            rational_from_double(root.z_lo) != g_.origin_z + g_.width_z * Rational(static_cast<long>(j)) ||
            rational_from_double(root.z_hi) != g_.origin_z + g_.width_z * Rational(static_cast<long>(j + 1)))
          return "the coarse cell " + std::to_string(i) + ", " + std::to_string(j) + " has edges that are not exact doubles";
        if (std::string why = parse(tokens, at, root, 0); !why.empty()) return why;
      }
    if (at != tokens.size()) return "the tree has " + std::to_string(tokens.size() - at) + " entries past its end";
    // Buckets as fine as the finest cell, at most 2^20 of them.
    double fine_v = *wv, fine_z = *wz;
    for (const Cell& c : cells_) fine_v = std::min(fine_v, c.v_hi - c.v_lo), fine_z = std::min(fine_z, c.z_hi - c.z_lo);
    bucket_v_ = fine_v, bucket_z_ = fine_z;
    nv_ = static_cast<long>(std::ceil(g_.cells_v * *wv / bucket_v_)), nz_ = static_cast<long>(std::ceil(g_.cells_z * *wz / bucket_z_));
    while (static_cast<double>(nv_) * nz_ > (1 << 20)) {
      bucket_v_ *= 2, bucket_z_ *= 2;
      nv_ = (nv_ + 1) / 2, nz_ = (nz_ + 1) / 2;
    }
    ov_ = *ov, oz_ = *oz;
    buckets_.assign(static_cast<std::size_t>(nv_ * nz_), {});
    for (std::size_t k = 0; k < cells_.size(); ++k) {
      const Cell& c = cells_[k];
      for (long a = index_v(c.v_lo); a <= index_v(c.v_hi); ++a)
        for (long b = index_z(c.z_lo); b <= index_z(c.z_hi); ++b) buckets_[a * nz_ + b].push_back(k);
    }
    const Interval rv = enclosing_interval(g_.v), rz = enclosing_interval(g_.z);
    outer_ = {rv.inf(), rv.sup(), rz.inf(), rz.sup()};
    inner_ = {enclosing_interval({g_.v.lo, g_.v.lo}).sup(), enclosing_interval({g_.v.hi, g_.v.hi}).inf(),
              enclosing_interval({g_.z.lo, g_.z.lo}).sup(), enclosing_interval({g_.z.hi, g_.z.hi}).inf()};
    return {};
  }
  std::string parse(const std::vector<std::string>& tokens, std::size_t& at, const Cell& c, int depth) {
    if (at >= tokens.size()) return "the tree ends early";
    const std::string& t = tokens[at++];
    if (t == "s") {
      const double mv = (c.v_lo + c.v_hi) / 2, mz = (c.z_lo + c.z_hi) / 2;
      if (depth >= 40 || !(c.v_lo < mv && mv < c.v_hi && c.z_lo < mz && mz < c.z_hi) ||
          rational_from_double(mv) * Rational(2) != rational_from_double(c.v_lo) + rational_from_double(c.v_hi) ||
          rational_from_double(mz) * Rational(2) != rational_from_double(c.z_lo) + rational_from_double(c.z_hi))
        return "the tree splits too deep";
      for (const Cell& k : {Cell{c.v_lo, mv, c.z_lo, mz}, Cell{c.v_lo, mv, mz, c.z_hi}, Cell{mv, c.v_hi, c.z_lo, mz},
                            Cell{mv, c.v_hi, mz, c.z_hi}})
        if (std::string why = parse(tokens, at, k, depth + 1); !why.empty()) return why;
      return {};
    }
    Cell leaf = c;
    if (t != "o") {
      char* end = nullptr;
      const unsigned long k = std::strtoul(t.c_str(), &end, 10);
      if (*end != '\0' || k == 0 || k > 1000000) return "tree entry " + std::to_string(at - 1) + " is \"" + t + "\", not s, o or a step count";
      leaf.in_w = true;
      leaf.steps = static_cast<std::uint32_t>(k);
    }
    // A cell wholly outside the region (touching it at most) is left out.
    if (leaf.v_lo > outer_hi_v() || leaf.v_hi < outer_lo_v() || leaf.z_lo > outer_hi_z() || leaf.z_hi < outer_lo_z()) {
      if (leaf.in_w) return "a cell of W lies outside the region";
    }
    cells_.push_back(leaf);
    return {};
  }
  double outer_lo_v() const { return enclosing_interval({g_.v.lo, g_.v.lo}).inf(); }
  double outer_hi_v() const { return enclosing_interval({g_.v.hi, g_.v.hi}).sup(); }
  double outer_lo_z() const { return enclosing_interval({g_.z.lo, g_.z.lo}).inf(); }
  double outer_hi_z() const { return enclosing_interval({g_.z.hi, g_.z.hi}).sup(); }

  long index_v(double x) const { return std::clamp(static_cast<long>(std::floor((x - ov_) / bucket_v_)), 0L, nv_ - 1); }
  long index_z(double x) const { return std::clamp(static_cast<long>(std::floor((x - oz_) / bucket_z_)), 0L, nz_ - 1); }
  // The cells meeting a box (closed), each once.
  std::vector<std::size_t> meeting(const Box2& b) const {
    std::vector<std::size_t> out;
    for (long a = std::max(0L, index_v(b.v_lo) - 1); a <= std::min(nv_ - 1, index_v(b.v_hi) + 1); ++a)
      for (long c = std::max(0L, index_z(b.z_lo) - 1); c <= std::min(nz_ - 1, index_z(b.z_hi) + 1); ++c)
        for (std::size_t k : buckets_[a * nz_ + c])
          if (meet(b, cells_[k])) out.push_back(k);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  // Any speed of the leader class's range, at every step.
  // The leader's speeds at every step: its class's range, or the grid's
  // narrower range when that holds every speed the initial states' leader
  // can see (a constant leader keeps its speed; a braking one stays in
  // [0, its initial speed]).
  std::string leader(const InitialSet& initial) {
    const Range& l = pr_.domain[vi(Var::v_leader)];
    switch (pr_.leader.kind) {
      case LeaderClass::stationary: leader_ = Interval(0); break;
      case LeaderClass::constant: leader_ = enclosing_interval(l); break;
      case LeaderClass::braking: leader_ = enclosing_interval({Rational(0), l.hi}); break;
      case LeaderClass::bounded: leader_ = enclosing_interval({Rational(0), pr_.leader.max_speed}); break;
    }
    if (g_.leader) {
      const Range& g = *g_.leader;
      const bool moving = pr_.leader.kind == LeaderClass::constant || pr_.leader.kind == LeaderClass::braking;
      if (!moving) return "a leader range narrower than the class's is only for constant and braking leaders";
      if (initial.kind == InitialKind::premises || !initial.v_leader)
        return "a narrower leader range needs the initial set's leader speeds";
      const Range& from = *initial.v_leader;
      const Range seen = pr_.leader.kind == LeaderClass::constant ? from : Range{Rational(0), from.hi};
      if (seen.lo < g.lo || g.hi < seen.hi)
        return "the leader range [" + to_exact_string(g.lo) + ", " + to_exact_string(g.hi) +
               "] does not hold the speeds [" + to_exact_string(seen.lo) + ", " + to_exact_string(seen.hi) +
               "] the initial states' leader can see";
      leader_ = enclosing_interval(g);
    }
    e_ = enclosing_interval(pr_.domain[vi(Var::e)]);
    if (!(e_.inf() > 0)) return "the step e is not bounded away from 0";
    return {};
  }

  // One step's transition keeps the principle: its state form, the model
  // defined, every obligation whose premises may hold.
  template <class N>
  std::string step_kept(const problem::Built<N>& b, const Params<N>& p) const {
    if (auto c = premise_condition(pr_.principle, p, b.t.now))
      if (!certainly(c->holds())) return std::string("the state form ") + principle_info(pr_.principle).premise_form + " is not proved";
    if (!certainly(b.defined)) return "the model is not proved defined";
    for (const auto& o : obligations(pr_.principle, p, b.t, pr_.options)) {
      if (o.definedness) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      for (const auto& c : b.leader_conditions) premises = premises & c.holds();
      if (!certainly_not(premises) && !certainly(o.conclusion.holds())) return std::string(o.name) + " is not proved";
    }
    return {};
  }

  std::string prove_cell(const Cell& c) const {
    const Box2 box{std::max(c.v_lo, outer_.v_lo), std::min(c.v_hi, outer_.v_hi), std::max(c.z_lo, outer_.z_lo),
                   std::min(c.z_hi, outer_.z_hi)};
    std::vector<Interval> x(var_count, Interval(0));
    x[vi(Var::v)] = Interval(box.v_lo, box.v_hi);
    x[vi(Var::z)] = Interval(box.z_lo, box.z_hi);
    x[vi(Var::v_leader)] = x[vi(Var::v_leader_next)] = x[vi(Var::v_leader_next2)] = leader_;
    x[vi(Var::e)] = e_;
    x[vi(Var::dawdle)] = enclosing_interval(pr_.domain[vi(Var::dawdle)]);
    x[vi(Var::dawdle2)] = enclosing_interval(pr_.domain[vi(Var::dawdle2)]);
    for (std::uint32_t k = 0; k < c.steps; ++k) {
      const problem::Built<Interval> b = problem::build(pr_, p_, x);
      if (std::string why = step_kept(b, p_); !why.empty())
        return "the cell " + box_text(box) + ", step " + std::to_string(k + 1) + " of " + std::to_string(c.steps) + ": " + why;
      const State<Interval> next = b.t.next_state();
      x[vi(Var::v)] = next.v;
      x[vi(Var::z)] = next.z;
    }
    const Box2 image{x[vi(Var::v)].inf(), x[vi(Var::v)].sup(), x[vi(Var::z)].inf(), x[vi(Var::z)].sup()};
    if (!(inner_.v_lo <= image.v_lo && image.v_hi <= inner_.v_hi && inner_.z_lo <= image.z_lo && image.z_hi <= inner_.z_hi))
      return "the cell " + box_text(box) + ": after " + std::to_string(c.steps) + " steps the state may leave the region (" +
             box_text(image) + ")";
    for (std::size_t k : meeting(image))
      if (!cells_[k].in_w)
        return "the cell " + box_text(box) + ": after " + std::to_string(c.steps) + " steps the state may enter the cell " +
               box_text({cells_[k].v_lo, cells_[k].v_hi, cells_[k].z_lo, cells_[k].z_hi}) + ", which is not in W";
    return {};
  }

  // Is the box inside the union of W's cells? The cells of W meeting it cut
  // it into pieces on their edges; each piece must lie in one of them.
  bool covered(const Box2& b) const {
    std::vector<std::size_t> w;
    for (std::size_t k : meeting(b))
      if (cells_[k].in_w) w.push_back(k);
    std::vector<double> vs = {b.v_lo, b.v_hi}, zs = {b.z_lo, b.z_hi};
    for (std::size_t k : w) {
      for (double x : {cells_[k].v_lo, cells_[k].v_hi})
        if (b.v_lo < x && x < b.v_hi) vs.push_back(x);
      for (double x : {cells_[k].z_lo, cells_[k].z_hi})
        if (b.z_lo < x && x < b.z_hi) zs.push_back(x);
    }
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    std::sort(zs.begin(), zs.end());
    zs.erase(std::unique(zs.begin(), zs.end()), zs.end());
    auto pieces = [](const std::vector<double>& xs) {
      std::vector<std::pair<double, double>> out;
      if (xs.size() == 1) out.push_back({xs[0], xs[0]});
      for (std::size_t i = 0; i + 1 < xs.size(); ++i) out.push_back({xs[i], xs[i + 1]});
      return out;
    };
    for (const auto& [v0, v1] : pieces(vs))
      for (const auto& [z0, z1] : pieces(zs)) {
        bool in = false;
        for (std::size_t k : w) {
          const Cell& c = cells_[k];
          in = in || (c.v_lo <= v0 && v1 <= c.v_hi && c.z_lo <= z0 && z1 <= c.z_hi);
        }
        if (!in) return false;
      }
    return true;
  }

  std::string target(const InitialSet& initial) const {
    const Range zeta_tau{pr_.parameters[ParameterId::zeta], pr_.parameters[ParameterId::tau]};
    auto within = [](const Range& a, const Range& b) { return !(a.lo < b.lo) && !(b.hi < a.hi); };
    switch (initial.kind) {
      case InitialKind::box:
        if (!within(initial.v, g_.v) || !within(initial.z, g_.z)) return "the initial box does not lie in the region";
        break;
      case InitialKind::equilibrium:
        if (!within(initial.v, g_.v) ||
            !within({zeta_tau.lo + zeta_tau.hi * initial.v.lo, zeta_tau.lo + zeta_tau.hi * initial.v.hi}, g_.z))
          return "the initial equilibrium states do not lie in the region";
        break;
      case InitialKind::premises:
        if (g_.v.lo != pr_.domain[vi(Var::v)].lo || g_.v.hi != pr_.domain[vi(Var::v)].hi ||
            g_.z.lo != pr_.domain[vi(Var::z)].lo || g_.z.hi != pr_.domain[vi(Var::z)].hi)
          return "for an initial set of premises, the region must be the domain";
        break;
    }
    const Interval tv = enclosing_interval(initial.v), tz = enclosing_interval(initial.z);
    for (const Cell& c : cells_) {
      if (c.in_w) continue;
      const Box2 k{std::max(c.v_lo, outer_.v_lo), std::min(c.v_hi, outer_.v_hi), std::max(c.z_lo, outer_.z_lo),
                   std::min(c.z_hi, outer_.z_hi)};
      if (k.v_lo > k.v_hi || k.z_lo > k.z_hi) continue;
      Box2 part = k;
      switch (initial.kind) {
        case InitialKind::box:
          part = {std::max(k.v_lo, tv.inf()), std::min(k.v_hi, tv.sup()), std::max(k.z_lo, tz.inf()), std::min(k.z_hi, tz.sup())};
          break;
        case InitialKind::equilibrium: {
          const double lo = std::max(k.v_lo, tv.inf()), hi = std::min(k.v_hi, tv.sup());
          if (lo > hi) continue;
          const Interval z = p_.zeta + p_.tau * Interval(lo, hi);
          part = {lo, hi, std::max(k.z_lo, z.inf()), std::min(k.z_hi, z.sup())};
          break;
        }
        case InitialKind::premises: {
          const State<Interval> s{Interval(k.v_lo, k.v_hi), Interval(k.z_lo, k.z_hi), leader_};
          bool possible = true;
          for (PrincipleId id : pr_.premises)
            if (auto cond = premise_condition(id, p_, s)) possible = possible && !certainly_not(cond->holds());
          if (possible) return "initial states may lie in the cell " + box_text(k) + ", which is not in W";
          continue;
        }
      }
      if (part.v_lo > part.v_hi || part.z_lo > part.z_hi) continue;
      if (!covered(part)) return "the initial states in " + box_text(part) + " are not in W";
    }
    return {};
  }

  template <class N> N shorten(const N& x) const {
    if constexpr (std::is_same_v<N, RationalInterval>) return x.bounded(trace_max_bits, trace_keep_bits);
    else return x;
  }
  template <class N> std::string trace(const LeadIn& l, Box2& end) const {
    const Params<N> p = lift_params<N>(pr_.parameters);
    std::vector<N> x(var_count, N(0));
    x[vi(Var::v)] = num::lift<N>(l.v0);
    x[vi(Var::z)] = num::lift<N>(l.z0);
    x[vi(Var::v_leader)] = pr_.leader.kind == LeaderClass::stationary ? N(0) : num::lift<N>(l.v_leader0);
    x[vi(Var::e)] = num::lift<N>(l.e);
    for (std::uint64_t k = 0; k < l.steps; ++k) {
      const problem::Built<N> b = problem::build(pr_, p, x);
      if (std::string why = step_kept(b, p); !why.empty())
        return "the lead-in trace, step " + std::to_string(k + 1) + " of " + std::to_string(l.steps) + ": " + why;
      const State<N> next = b.t.next_state();
      x[vi(Var::v)] = shorten(next.v);
      x[vi(Var::z)] = shorten(next.z);
      x[vi(Var::v_leader)] = next.v_leader;
    }
    end = {num::lower(x[vi(Var::v)]), num::upper(x[vi(Var::v)]), num::lower(x[vi(Var::z)]), num::upper(x[vi(Var::z)])};
    return {};
  }
  // A lead-in enclosed by Lohner's QR method: the boxes come from
  // engine/enclosure (the one routine here shared with the engine), and
  // every step from them is proved by this checker's own transitions.
  std::string qr_trace(const LeadIn& l, Box2& end) const {
    LeaderScript script;
    script.kind = pr_.leader.kind == LeaderClass::stationary ? LeaderKind::stationary
                  : pr_.leader.kind == LeaderClass::constant ? LeaderKind::constant
                                                             : LeaderKind::braking;
    script.speed = l.v_leader0;
    script.decel = pr_.leader.decel;
    const EnclosedTrace q = enclose_trajectory(pr_.model, pr_.parameters, l.v0, l.z0, l.v_leader0, l.e, script, l.steps);
    if (q.steps < l.steps && q.end != EnclosureEnd::at_rest)
      return "the lead-in trace could not be enclosed past step " + std::to_string(q.steps) + " of " +
             std::to_string(l.steps);
    // At rest before the end: the last box holds every later state.
    const std::size_t steps = std::min<std::size_t>(l.steps, q.states.size() - 1);
    std::vector<Interval> x(var_count, Interval(0));
    x[vi(Var::e)] = e_;
    for (std::size_t k = 0; k < steps; ++k) {
      const auto& box = q.states[k];
      x[vi(Var::v)] = box[0], x[vi(Var::z)] = box[1], x[vi(Var::v_leader)] = box[2];
      if (std::string why = step_kept(problem::build(pr_, p_, x), p_); !why.empty())
        return "the lead-in trace, step " + std::to_string(k + 1) + " of " + std::to_string(l.steps) + ": " + why;
    }
    const auto& last = q.states[steps];
    end = {last[0].inf(), last[0].sup(), last[1].inf(), last[1].sup()};
    return {};
  }
  std::string lead_in(const InitialSet& initial) const {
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
    Box2 end{};
    const std::string why = l.arithmetic == TraceArithmetic::exact ? trace<RationalInterval>(l, end)
                            : l.arithmetic == TraceArithmetic::qr  ? qr_trace(l, end)
                                                                   : trace<Interval>(l, end);
    if (!why.empty()) return why;
    if (!(outer_.v_lo <= end.v_lo && end.v_hi <= outer_.v_hi && outer_.z_lo <= end.z_lo && end.z_hi <= outer_.z_hi) ||
        !covered(end))
      return "the lead-in trace ends at " + box_text(end) + ", not inside W";
    return {};
  }

  const CertifyProblem& pr_;
  const GridProof& g_;
  Params<Interval> p_;
  std::vector<Cell> cells_;
  std::vector<std::vector<std::size_t>> buckets_;
  double ov_ = 0, oz_ = 0, bucket_v_ = 1, bucket_z_ = 1;
  long nv_ = 1, nz_ = 1;
  Box2 outer_{}, inner_{};
  Interval leader_{0}, e_{0};
};

}  // namespace

CheckOutcome check_grid(const CertifyProblem& problem, const InitialSet& initial, const GridProof& proof) {
  CheckOutcome out;
  if (problem.question != Question::principle || !problem.templates.empty() || problem.equilibrium_line) {
    out.failure = "a grid invariant answers a principle's question over the (v, z) plane";
    return out;
  }
  GridCheck check(problem, proof);
  out.failure = check.run(initial);
  out.valid = out.failure.empty();
  out.leaves = check.in_w();
  return out;
}

}  // namespace cfcert::check
