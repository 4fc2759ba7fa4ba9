#include "cfcert/engine/diagram.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"

namespace cfcert {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int slot_v = 0, slot_z = 1;

// g(v, z) = F(v, z, v_L = v) - v, symbolically.
struct SteadyState {
  sym::Program program;
  int g = -1;
};

SteadyState build(ModelId model, const ParameterSet& ps, const Rational& e) {
  SteadyState s;
  sym::ScopedProgram scope(s.program);
  using sym::Expr;
  const Params<Expr> p = lift_params<Expr>(ps);
  const Expr v = Expr::variable(slot_v), z = Expr::variable(slot_z);
  const Update<Expr> u = evaluate(model, p, State<Expr>{v, z, v}, Expr::constant(e), Expr(0));
  s.g = (u.v_next - v).id;
  return s;
}


class Prover {
 public:
  Prover(const SteadyState& s) : s_(s), iv_(s.program), gv_(s.program), ex_(s.program) {}

  // Each returns nothing unless the evaluation is defined on all of the box:
  // the diagram must exist at every spacing, so "where defined" is not enough.
  std::optional<Interval> value(const Range& v, const Range& z) {
    std::vector<Interval> x = {enclosing_interval(v), enclosing_interval(z)}, out;
    if (iv_.run(x, out) != sym::EvalStatus::ok) return std::nullopt;
    return out[static_cast<std::size_t>(s_.g)];
  }
  std::optional<Grad<Interval>> gradient(const Range& v, const Range& z, bool peeled = false) {
    std::vector<Grad<Interval>> x = {Grad<Interval>::variable(enclosing_interval(v), 0, 2), Grad<Interval>::variable(enclosing_interval(z), 1, 2)}, out;
    if (gv_.run(x, out) != sym::EvalStatus::ok) return std::nullopt;
    return out[static_cast<std::size_t>(peeled ? peel(out) : s_.g)];
  }

  // Where g = 0 on a box, g equals its top max with the branches that are
  // certainly < 0 there removed, or its top min without those certainly
  // > 0 (recursively, while one branch is left): the node that decides how
  // g crosses 0 on the box.
  int peel(const std::vector<Grad<Interval>>& values) const {
    int node = s_.g;
    for (;;) {
      const sym::Node& n = s_.program.node(node);
      if (n.op != sym::Op::max && n.op != sym::Op::min) return node;
      int left = -1, count = 0;
      for (int a : n.args) {
        const Interval& x = values[static_cast<std::size_t>(a)].v;
        const bool away = n.op == sym::Op::max ? x.sup() < 0 : x.inf() > 0;
        if (!away) left = a, ++count;
      }
      if (count != 1) return node;
      node = left;
    }
  }
  std::optional<RationalInterval> exact(const Rational& v, const Rational& z) {
    std::vector<RationalInterval> x = {RationalInterval(v), RationalInterval(z)}, out;
    if (ex_.run(x, out) != sym::EvalStatus::ok) return std::nullopt;
    return out[static_cast<std::size_t>(s_.g)];
  }

 private:
  const SteadyState& s_;
  sym::Evaluator<Interval> iv_;
  sym::Evaluator<Grad<Interval>> gv_;
  sym::Evaluator<RationalInterval> ex_;
};

Rational mid(const Range& r) { return short_rational_near_middle(r.lo, r.hi); }

// A split tree built breadth first, written out in preorder.
class TreeRecorder {
 public:
  std::size_t root() { return add(); }
  void leaf(std::size_t i, CoverNode::Kind k) { nodes_[i].node = {k, -1, Rational(0)}; }
  std::pair<std::size_t, std::size_t> split(std::size_t i, int var, const Rational& cut) {
    nodes_[i].node = {CoverNode::split, var, cut};
    const std::size_t a = add(), b = add();
    nodes_[i].first = a, nodes_[i].second = b;
    return {a, b};
  }
  Cover preorder() const {
    Cover out;
    std::vector<std::size_t> stack = {0};
    while (!stack.empty() && !nodes_.empty()) {
      const Node& n = nodes_[stack.back()];
      stack.pop_back();
      out.push_back(n.node);
      if (n.node.kind == CoverNode::split) stack.push_back(n.second), stack.push_back(n.first);
    }
    return out;
  }

 private:
  struct Node {
    CoverNode node;
    std::size_t first = 0, second = 0;
  };
  std::size_t add() {
    nodes_.push_back({});
    return nodes_.size() - 1;
  }
  std::vector<Node> nodes_;
};

// sign * g(v_fixed, z) >= 0 for every z in the range; by intervals, or at
// the worst end where g is monotone in z, exactly.
bool edge_holds(Prover& pr, const Rational& v, Range z, int sign, std::uint64_t& boxes, std::uint64_t max_boxes,
                std::string& why, TreeRecorder& tree) {
  std::deque<std::pair<Range, std::size_t>> todo = {{z, tree.root()}};
  while (!todo.empty()) {
    if (++boxes > max_boxes) {
      why = "budget spent";
      return false;
    }
    const auto [r, node] = todo.front();
    todo.pop_front();
    const auto g = pr.value({v, v}, r);
    if (!g) {
      why = "undefined at v = " + to_exact_string(v);
      return false;
    }
    if (sign > 0 ? g->inf() >= 0 : g->sup() <= 0) {
      tree.leaf(node, CoverNode::interval);
      continue;
    }
    if (const auto d = pr.gradient({v, v}, r)) {
      const Interval dz = d->partial(1) * Interval(sign);
      if (dz.inf() >= 0 || dz.sup() <= 0) {  // sign * g monotone in z: its least value at one end
        const Rational worst = dz.inf() >= 0 ? r.lo : r.hi;
        const auto at = pr.exact(v, worst);
        if (at && (sign > 0 ? !(at->lower() < Rational(0)) : !(Rational(0) < at->upper()))) {
          tree.leaf(node, CoverNode::gradient);
          continue;
        }
        if (at && (sign > 0 ? at->upper() < Rational(0) : Rational(0) < at->lower())) {
          why = "no steady speed in [0, mu] at z = " + to_exact_string(worst);
          return false;
        }
      }
    }
    if (!(r.lo < r.hi) || r.hi - r.lo < Rational(1, 1000000000)) {
      why = "undecided near z = " + to_exact_string(r.lo);
      return false;
    }
    const Rational c = mid(r);
    const auto [a, b] = tree.split(node, slot_z, c);
    todo.push_back({{r.lo, c}, a});
    todo.push_back({{c, r.hi}, b});
  }
  return true;
}

// On every piece of the box, g != 0 or dg/dv < 0.
bool unique_holds(Prover& pr, const Range& v0, const Range& z0, std::uint64_t& boxes, std::uint64_t max_boxes,
                  std::string& why, TreeRecorder& tree) {
  struct Todo {
    Range v, z;
    std::size_t node;
  };
  std::deque<Todo> todo = {{v0, z0, tree.root()}};
  const double wv0 = to_nearest_double(v0.hi - v0.lo), wz0 = to_nearest_double(z0.hi - z0.lo);
  while (!todo.empty()) {
    if (++boxes > max_boxes) {
      why = "budget spent";
      return false;
    }
    const auto [v, z, node] = todo.front();
    todo.pop_front();
    const auto g = pr.value(v, z);
    if (g && (g->inf() > 0 || g->sup() < 0)) {
      tree.leaf(node, CoverNode::interval);
      continue;
    }
    const auto d = pr.gradient(v, z, true);
    if (d && (d->v.inf() > 0 || d->v.sup() < 0 || d->partial(0).sup() < 0)) {
      tree.leaf(node, CoverNode::gradient);
      continue;
    }
    // A second root at an exact point? g(v, z) = 0 with dg/dv >= 0 is not
    // a proof of two, so only subdivision decides; give up at a tiny box.
    const double wv = to_nearest_double(v.hi - v.lo) / wv0, wz = to_nearest_double(z.hi - z.lo) / wz0;
    if (std::max(wv, wz) < 1e-9) {
      why = "undecided near v = " + to_exact_string(v.lo) + ", z = " + to_exact_string(z.lo);
      return false;
    }
    // Split where the derivative times the width is largest (smear).
    bool split_v = wv >= wz;
    if (d) {
      const auto mag = [](const Interval& x) { return std::max(std::fabs(x.inf()), std::fabs(x.sup())); };
      split_v = mag(d->partial(0)) * to_nearest_double(v.hi - v.lo) >= mag(d->partial(1)) * to_nearest_double(z.hi - z.lo);
    }
    if (split_v) {
      const Rational c = mid(v);
      const auto [a, b] = tree.split(node, slot_v, c);
      todo.push_back({{v.lo, c}, z, a});
      todo.push_back({{c, v.hi}, z, b});
    } else {
      const Rational c = mid(z);
      const auto [a, b] = tree.split(node, slot_z, c);
      todo.push_back({v, {z.lo, c}, a});
      todo.push_back({v, {c, z.hi}, b});
    }
  }
  return true;
}

// V(z) by bisection on the sign of g (decreasing in v), to a relative 1e-10.
Bounds steady_speed(Prover& pr, const Rational& z, const Rational& mu) {
  Rational lo(0), hi = mu;
  for (int i = 0; i < 200 && *parse_rational("1e-10") * (mu + Rational(1)) < hi - lo; ++i) {
    const Rational c = (lo + hi) / Rational(2);
    const auto g = pr.exact(c, z);
    if (!g) break;
    if (!(g->lower() < Rational(0))) lo = c;       // g(c) >= 0: the root is above
    else if (!(Rational(0) < g->upper())) hi = c;  // g(c) <= 0: below
    else break;                                    // undecided at this precision
  }
  return {enclosing_doubles(lo).first, enclosing_doubles(hi).second};
}

}  // namespace

DiagramResult fundamental_diagram(ModelId model, const ParameterSet& ps, const Rational& e, const Rational& z_max,
                                  unsigned samples, std::uint64_t max_boxes, bool record_cover) {
  const auto t0 = Clock::now();
  DiagramResult out;
  const Rational zeta = ps[ParameterId::zeta], mu = ps[ParameterId::mu];
  out.z_range = {zeta, z_max};
  const SteadyState s = build(model, ps, e);
  Prover pr(s);
  std::string why;
  TreeRecorder at_zero, at_mu, unique_tree;
  const bool exists = edge_holds(pr, Rational(0), out.z_range, +1, out.boxes, max_boxes, why, at_zero) &&
                      edge_holds(pr, mu, out.z_range, -1, out.boxes, max_boxes, why, at_mu);
  const bool unique = exists && unique_holds(pr, {Rational(0), mu}, out.z_range, out.boxes, max_boxes, why, unique_tree);
  if (exists && unique) {
    out.verdict = Verdict::certified;
    if (record_cover) out.cover = DiagramCover{at_zero.preorder(), at_mu.preorder(), unique_tree.preorder()};
  } else {
    out.verdict = why.rfind("no steady speed", 0) == 0 ? Verdict::violated : Verdict::inconclusive;
    out.reason = why;
  }
  // Samples: denser at high density, where the congested branch is.
  for (unsigned i = 0; i < samples; ++i) {
    const Rational t(static_cast<int>(i), static_cast<int>(samples - 1));
    const Rational z = zeta + (z_max - zeta) * t * t;
    DiagramSample d;
    d.z = z;
    d.k = 1 / to_nearest_double(z);
    d.v = steady_speed(pr, z, mu);
    d.q = {d.v.lo * d.k, d.v.hi * d.k};
    out.samples.push_back(d);
  }
  // The shape, from the enclosures.
  DiagramShape& sh = out.shape;
  sh.free_flow_speed = out.samples.back().v.mid();
  sh.jam_density = 1 / to_nearest_double(zeta);
  const double zeta_d = to_nearest_double(zeta);
  const DiagramSample& congested = out.samples[1];
  sh.time_gap = (to_nearest_double(congested.z) - zeta_d) / congested.v.mid();
  sh.triangular = true;
  for (const auto& d : out.samples) {
    const double expected = std::min(sh.free_flow_speed, (to_nearest_double(d.z) - zeta_d) / sh.time_gap);
    const double tol = 1e-6 * std::max(1.0, expected);
    if (expected < d.v.lo - tol || d.v.hi + tol < expected) sh.triangular = false;
  }
  if (sh.triangular) {
    sh.critical_spacing = zeta_d + sh.free_flow_speed * sh.time_gap;
    sh.critical_density = 1 / sh.critical_spacing;
    sh.capacity = sh.free_flow_speed * sh.critical_density;
  } else {  // the sample of largest flow
    for (const auto& d : out.samples)
      if (d.q.mid() > sh.capacity) sh.capacity = d.q.mid(), sh.critical_density = d.k;
    sh.critical_spacing = 1 / sh.critical_density;
    sh.time_gap = 0;
  }
  const DiagramSample &a = out.samples[1], &b = out.samples[2];
  sh.wave_speed = (a.q.mid() - b.q.mid()) / (a.k - b.k);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace cfcert
