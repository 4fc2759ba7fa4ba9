#include "cfcert/engine/enclosure.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"

namespace cfcert {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int slot_v = 0, slot_z = 1, slot_leader = 2, slot_leader_next = 3;

// v(t+e) and z(t+e) of the model as one DAG over v, z, v_L(t), v_L(t+e).
struct StepProgram {
  sym::Program program;
  int v_next = -1, z_next = -1;
};

constexpr int first_parameter_slot = 4;

// With ranging parameters, each is one more input (slot 4, 5, ...): the
// step is then enclosed for every value of the box at once.
StepProgram build(ModelId model, const ParameterSet& ps, const Rational& e, const Rational& dawdle,
                  const std::vector<ParameterRange>& ranges) {
  StepProgram s;
  sym::ScopedProgram scope(s.program);
  using sym::Expr;
  Params<Expr> p = lift_params<Expr>(ps);
  for (std::size_t k = 0; k < ranges.size(); ++k)
    if (!set_parameter(p, ranges[k].id, Expr::variable(first_parameter_slot + static_cast<int>(k))))
      throw std::invalid_argument("delta cannot range");
  if (!ranges.empty()) refresh_derived(p);
  const Expr v = Expr::variable(slot_v), z = Expr::variable(slot_z);
  const Expr vl = Expr::variable(slot_leader), vl_next = Expr::variable(slot_leader_next);
  const Expr step = Expr::constant(e);
  const Update<Expr> u = evaluate(model, p, State<Expr>{v, z, vl}, step, Expr::constant(dawdle));
  s.v_next = u.v_next.id;
  s.z_next = (z + step * (vl_next - u.v_next)).id;
  return s;
}

// 2-vectors and 2x2 matrices of intervals, row major (all of this runs
// under one UpwardRounding guard).

using Vec = std::array<FastInterval, 2>;
using Mat = std::array<FastInterval, 4>;

Vec mul(const Mat& a, const Vec& x) { return {a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]}; }
Mat mul(const Mat& a, const Mat& b) {
  return {a[0] * b[0] + a[1] * b[2], a[0] * b[1] + a[1] * b[3], a[2] * b[0] + a[3] * b[2], a[2] * b[1] + a[3] * b[3]};
}
Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1]}; }
double mid(const FastInterval& x) { return num::approx(x); }
double radius(const FastInterval& x) { return 0.5 * (x.sup() - x.inf()); }
FastInterval hull(const FastInterval& a, const FastInterval& b) {
  return FastInterval(std::min(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
}
// a ∩ b, both holding the same value (so never empty in exact arithmetic).
FastInterval meet(const FastInterval& a, const FastInterval& b) {
  const double lo = std::max(a.inf(), b.inf()), hi = std::min(a.sup(), b.sup());
  return lo <= hi ? FastInterval(lo, hi) : a;
}
bool inside(const FastInterval& a, const FastInterval& b) { return b.inf() <= a.inf() && a.sup() <= b.sup(); }
bool finite(const FastInterval& x) { return std::isfinite(x.inf()) && std::isfinite(x.sup()); }

// The orthogonal factor of a QR factorisation of mid(b), the column that
// matters more for the enclosure (norm times the radius of its r) first:
// in 2D, the rotation taking e1 to that column's direction.
Mat rotation_of(const Mat& b, const Vec& r) {
  const double c0 = std::hypot(mid(b[0]), mid(b[2])), c1 = std::hypot(mid(b[1]), mid(b[3]));
  double s0 = c0 * radius(r[0]), s1 = c1 * radius(r[1]);
  if (s0 == 0 && s1 == 0) s0 = c0, s1 = c1;
  const bool first = s0 >= s1;
  const double x = first ? mid(b[0]) : mid(b[1]), y = first ? mid(b[2]) : mid(b[3]), n = first ? c0 : c1;
  if (!(n > 0) || !std::isfinite(n)) return {FastInterval(1), FastInterval(0), FastInterval(0), FastInterval(1)};
  const double c = x / n, s = y / n;
  return {FastInterval(c), FastInterval(-s), FastInterval(s), FastInterval(c)};
}

// An enclosure of the inverse of q = [[c, -s], [s, c]]: [[c, s], [-s, c]] / (c^2 + s^2).
Mat inverse_of_rotation(const Mat& q) {
  const FastInterval det = q[0] * q[0] + q[2] * q[2];
  return {q[0] / det, q[2] / det, -q[2] / det, q[0] / det};
}

}  // namespace

struct QrStepper::Impl {
  StepProgram prog;
  sym::Evaluator<FastInterval> point_eval;
  sym::Evaluator<Grad<FastInterval>> jacobian_eval;
  std::vector<FastInterval> parameters;  // the ranging parameters' hulls, by slot
  std::vector<double> parameter_mid;     // a double inside each
  Impl(StepProgram p, const std::vector<ParameterRange>& ranges)
      : prog(std::move(p)), point_eval(prog.program), jacobian_eval(prog.program) {
    if (ranges.size() > max_ranged_parameters) throw std::invalid_argument("too many ranging parameters");
    for (const ParameterRange& r : ranges) {
      const Interval hull = enclosing_interval(r.range);
      parameters.push_back(to_fast(hull));
      parameter_mid.push_back(std::clamp(0.5 * hull.inf() + 0.5 * hull.sup(), hull.inf(), hull.sup()));
    }
  }
};

QrStepper::QrStepper(ModelId model, const ParameterSet& ps, const Rational& e, const Rational& dawdle,
                     const std::vector<ParameterRange>& ranges)
    : impl_(std::make_unique<Impl>(build(model, ps, e, dawdle, ranges), ranges)) {}
QrStepper::~QrStepper() = default;

QrStepper::Frame QrStepper::frame_of(const FastInterval& v, const FastInterval& z) {
  Frame f;
  f.m = {mid(v), mid(z)};
  f.a = {FastInterval(1), FastInterval(0), FastInterval(0), FastInterval(1)};
  f.r = {v - FastInterval(f.m[0]), z - FastInterval(f.m[1])};
  f.c = {};  // the box holds its states for every parameter value
  return f;
}

bool QrStepper::step(Frame& f, const FastInterval& vl, const FastInterval& vl_next, Vec& enclosure) const {
  // The set is m + A r + C p~, p~ = p - mid(P) over the parameter box P
  // (the C p~ term only with ranging parameters). The mean-value step in
  // (v, z, p) jointly, over H = hull(set, m) x P:
  //   F(x, p) in F(m, mid P) + J_x(H) (A r + C p~) + J_p(H) p~,
  // so C' = mid(J_x C + J_p) carries the parameters' effect along exactly
  // as they are (one p for the whole trajectory), and only the rest of
  // J_x C + J_p, times p~, joins r.
  const std::size_t np = impl_->parameters.size();
  std::array<FastInterval, max_ranged_parameters> pr{};  // p~ of each parameter
  for (std::size_t k = 0; k < np; ++k) pr[k] = impl_->parameters[k] - FastInterval(impl_->parameter_mid[k]);
  Vec mr = add({FastInterval(f.m[0]), FastInterval(f.m[1])}, mul(f.a, f.r));
  for (std::size_t k = 0; k < np; ++k)
    mr = add(mr, {FastInterval(f.c[k][0]) * pr[k], FastInterval(f.c[k][1]) * pr[k]});
  const Vec h{hull(mr[0], FastInterval(f.m[0])), hull(mr[1], FastInterval(f.m[1]))};
  const std::size_t nv = 2 + np;
  std::vector<Grad<FastInterval>> gx = {Grad<FastInterval>::variable(h[0], slot_v, nv),
                                        Grad<FastInterval>::variable(h[1], slot_z, nv), Grad<FastInterval>::constant(vl),
                                        Grad<FastInterval>::constant(vl_next)};
  std::vector<FastInterval> px = {FastInterval(f.m[0]), FastInterval(f.m[1]), vl, vl_next};
  for (std::size_t k = 0; k < np; ++k) {
    gx.push_back(Grad<FastInterval>::variable(impl_->parameters[k], 2 + k, nv));
    px.push_back(FastInterval(impl_->parameter_mid[k]));
  }
  std::vector<Grad<FastInterval>> grad_values;
  std::vector<FastInterval> point_values;
  if (impl_->jacobian_eval.run(gx, grad_values) != sym::EvalStatus::ok ||
      impl_->point_eval.run(px, point_values) != sym::EvalStatus::ok)
    return false;
  const StepProgram& prog = impl_->prog;
  const Grad<FastInterval>& gv = grad_values[static_cast<std::size_t>(prog.v_next)];
  const Grad<FastInterval>& gz = grad_values[static_cast<std::size_t>(prog.z_next)];
  const Mat j{gv.partial(0), gv.partial(1), gz.partial(0), gz.partial(1)};
  const Vec fm{point_values[static_cast<std::size_t>(prog.v_next)], point_values[static_cast<std::size_t>(prog.z_next)]};
  const Mat b = mul(j, f.a);
  const std::array<double, 2> m_next{mid(fm[0]), mid(fm[1])};
  Vec delta{fm[0] - FastInterval(m_next[0]), fm[1] - FastInterval(m_next[1])};
  std::array<std::array<double, 2>, max_ranged_parameters> c_next{};
  for (std::size_t k = 0; k < np; ++k) {
    const Vec col = add(mul(j, Vec{FastInterval(f.c[k][0]), FastInterval(f.c[k][1])}), Vec{gv.partial(2 + k), gz.partial(2 + k)});
    c_next[k] = {mid(col[0]), mid(col[1])};
    delta = add(delta, {(col[0] - FastInterval(c_next[k][0])) * pr[k], (col[1] - FastInterval(c_next[k][1])) * pr[k]});
  }
  const Mat q = rotation_of(b, f.r);
  const Mat q_inv = inverse_of_rotation(q);
  const Vec r_next = add(mul(mul(q_inv, b), f.r), mul(q_inv, delta));
  Vec out = add({FastInterval(m_next[0]), FastInterval(m_next[1])}, mul(q, r_next));
  for (std::size_t k = 0; k < np; ++k)
    out = add(out, {FastInterval(c_next[k][0]) * pr[k], FastInterval(c_next[k][1]) * pr[k]});
  if (!finite(r_next[0]) || !finite(r_next[1]) || !finite(out[0]) || !finite(out[1])) return false;
  for (std::size_t k = 0; k < np; ++k)
    if (!std::isfinite(c_next[k][0]) || !std::isfinite(c_next[k][1])) return false;
  f.m = m_next, f.a = q, f.r = r_next, f.c = c_next;
  enclosure = out;
  return true;
}

namespace {

// Where a set's enclosure stops early: its box inside `target` (v, z).
struct Stop {
  std::optional<std::array<Interval, 2>> target;
  double max_width = 0;  // > 0: lost once the box is wider than this (m/s or m)
};

// The loop of enclose_trajectory() and enclose_equilibrium_segment(): the
// set `frame`, whose box is `start`, stepped up to max_steps times.
EnclosedTrace enclose_from(ModelId model, const ParameterSet& ps, QrStepper::Frame frame, const Vec& start,
                           const Rational& v_leader0, const Rational& e_exact, const LeaderScript& leader,
                           std::uint64_t max_steps, Clock::time_point deadline, const Rational& dawdle,
                           const std::vector<ParameterRange>& ranges, const Stop& stop) {
  EnclosedTrace out;
  const QrStepper stepper(model, ps, e_exact, dawdle, ranges);
  Params<FastInterval> p = lift_params<FastInterval>(ps);
  for (const ParameterRange& r : ranges)
    if (!set_parameter(p, r.id, to_fast(enclosing_interval(r.range)))) throw std::invalid_argument("delta cannot range");
  if (!ranges.empty()) refresh_derived(p);
  const FastInterval e = num::lift<FastInterval>(e_exact), eta = num::lift<FastInterval>(dawdle);

  // The state as m + A r, and its box (which may be tighter).
  std::array<FastInterval, 3> box{start[0], start[1],
                              leader.kind == LeaderKind::stationary ? FastInterval(0) : num::lift<FastInterval>(v_leader0)};
  const bool leader_settles = leader.kind == LeaderKind::stationary || leader.kind == LeaderKind::constant;
  auto reached = [&] {
    if (!stop.target) return false;
    const Interval v = to_protected(box[0]), z = to_protected(box[1]);
    const auto& t = *stop.target;
    return t[0].inf() <= v.inf() && v.sup() <= t[0].sup() && t[1].inf() <= z.inf() && z.sup() <= t[1].sup();
  };

  for (std::uint64_t k = 0; k < max_steps; ++k) {
    out.states.push_back({to_protected(box[0]), to_protected(box[1]), to_protected(box[2])});
    if (reached()) {
      out.end = EnclosureEnd::reached;
      return out;
    }
    if (stop.max_width > 0 && (box[0].sup() - box[0].inf() > stop.max_width || box[1].sup() - box[1].inf() > stop.max_width)) {
      out.end = EnclosureEnd::lost;
      return out;
    }
    if (k % 256 == 0 && Clock::now() > deadline) {
      out.end = EnclosureEnd::lost;
      return out;
    }
    const FastInterval vl = box[2];
    const FastInterval vl_next = scripted_leader_speed<FastInterval>(leader, v_leader0, k, e_exact);
    // The plain image of the box: definedness, and a second enclosure.
    const Update<FastInterval> u = evaluate(model, p, State<FastInterval>{box[0], box[1], vl}, e, eta);
    if (certainly_not(u.defined)) {
      out.end = EnclosureEnd::undefined;
      return out;
    }
    if (!certainly(u.defined)) {
      out.end = EnclosureEnd::lost;
      return out;
    }
    const Vec plain{u.v_next, box[1] + e * (vl_next - u.v_next)};
    out.steps = k + 1;

    Vec next = plain, enclosure;
    if (stepper.step(frame, vl, vl_next, enclosure)) {
      next = {meet(enclosure[0], plain[0]), meet(enclosure[1], plain[1])};
    } else {  // restart the frame from the plain image
      ++out.plain_steps;
      frame = QrStepper::frame_of(plain[0], plain[1]);
    }
    if (next[0].sup() > 1e4 || next[0].inf() < -1e4 || next[1].sup() > 1e7 || next[1].inf() < -1e7 ||
        !finite(next[0]) || !finite(next[1])) {
      out.states.push_back({to_protected(next[0]), to_protected(next[1]), to_protected(vl_next)});
      out.end = EnclosureEnd::diverged;
      return out;
    }
    // At rest for good: the box maps into itself and the leader no longer changes.
    const bool leader_fixed = vl_next.inf() == vl.inf() && vl_next.sup() == vl.sup() &&
                              (leader_settles || (vl.inf() == 0 && vl.sup() == 0));
    if (leader_fixed && inside(plain[0], box[0]) && inside(plain[1], box[1])) {
      out.states.push_back({to_protected(box[0]), to_protected(box[1]), to_protected(box[2])});
      out.end = EnclosureEnd::at_rest;
      return out;
    }
    box = {next[0], next[1], vl_next};
  }
  out.states.push_back({to_protected(box[0]), to_protected(box[1]), to_protected(box[2])});
  out.end = reached() ? EnclosureEnd::reached : EnclosureEnd::horizon;
  return out;
}

}  // namespace

EnclosedTrace enclose_trajectory(ModelId model, const ParameterSet& ps, const Rational& v0, const Rational& z0,
                                 const Rational& v_leader0, const Rational& e_exact, const LeaderScript& leader,
                                 std::uint64_t max_steps, Clock::time_point deadline, const Rational& dawdle,
                                 const std::vector<ParameterRange>& ranges) {
  const UpwardRounding upward;
  const Vec start{num::lift<FastInterval>(v0), num::lift<FastInterval>(z0)};
  return enclose_from(model, ps, QrStepper::frame_of(start[0], start[1]), start, v_leader0, e_exact, leader, max_steps,
                      deadline, dawdle, ranges, {});
}

EnclosedTrace enclose_equilibrium_segment(ModelId model, const ParameterSet& ps, const Range& v, const Rational& e,
                                          const LeaderScript& leader, std::uint64_t max_steps,
                                          const std::array<Interval, 2>& target, double max_width,
                                          Clock::time_point deadline) {
  const UpwardRounding upward;
  // The segment as m + A r with A = [[1, 0], [tau, 1]]: r_0 = v - m_v
  // ranges over the segment and r_1 holds only the rounding of m_z, so
  // the set is the segment itself (up to rounding), not its bounding box.
  const FastInterval tau = num::lift<FastInterval>(ps[ParameterId::tau]), zeta = num::lift<FastInterval>(ps[ParameterId::zeta]);
  const FastInterval vs(to_fast(enclosing_interval(v)));
  const double vm = std::clamp(0.5 * vs.inf() + 0.5 * vs.sup(), vs.inf(), vs.sup());
  const FastInterval zm = zeta + tau * FastInterval(vm);
  QrStepper::Frame frame;
  frame.m = {vm, mid(zm)};
  frame.a = {FastInterval(1), FastInterval(0), tau, FastInterval(1)};
  frame.r = {vs - FastInterval(vm), zm - FastInterval(frame.m[1])};
  const Vec start{vs, zeta + tau * vs};
  Stop stop;
  stop.target = target;
  stop.max_width = max_width;
  return enclose_from(model, ps, frame, start, Rational(0), e, leader, max_steps, deadline, Rational(0), {}, stop);
}

}  // namespace cfcert
