#include "cfcert/check/mean_value.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"
#include "cfcert/number/gradient.hpp"

namespace cfcert::check {

namespace {

// Variables of the step's expression.
enum Slot : int { v_slot, z_slot, leader_slot, leader_next_slot, first_parameter_slot };

using M2 = std::array<Interval, 4>;
using V2 = std::array<Interval, 2>;

M2 product(const M2& a, const M2& b) {
  M2 c;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) c[2 * i + j] = a[2 * i] * b[j] + a[2 * i + 1] * b[2 + j];
  return c;
}
V2 times(const M2& a, const V2& x) { return {a[0] * x[0] + a[1] * x[1], a[2] * x[0] + a[3] * x[1]}; }
double centre(const Interval& x) { return 0.5 * x.inf() + 0.5 * x.sup(); }
double half_width(const Interval& x) { return 0.5 * (x.sup() - x.inf()); }
bool bounded(const Interval& x) { return std::isfinite(x.inf()) && std::isfinite(x.sup()); }

// A rotation whose first column points along the column of mid(b) with
// the larger share of the set's extent (its norm times its r's radius).
M2 frame_for(const M2& b, const V2& r) {
  const double n0 = std::hypot(centre(b[0]), centre(b[2])), n1 = std::hypot(centre(b[1]), centre(b[3]));
  double w0 = n0 * half_width(r[0]), w1 = n1 * half_width(r[1]);
  if (w0 == 0 && w1 == 0) w0 = n0, w1 = n1;
  const int col = w0 >= w1 ? 0 : 1;
  const double x = centre(b[col]), y = centre(b[2 + col]), n = col == 0 ? n0 : n1;
  if (!(n > 0) || !std::isfinite(n)) return {Interval(1), Interval(0), Interval(0), Interval(1)};
  const double c = x / n, s = y / n;
  return {Interval(c), Interval(-s), Interval(s), Interval(c)};
}

// The inverse of a 2x2 matrix by its adjugate, in intervals: sound for any
// matrix whose determinant's enclosure excludes 0.
bool inverse(const M2& a, M2& out) {
  const Interval det = a[0] * a[3] - a[1] * a[2];
  if (!(det.inf() > 0) && !(det.sup() < 0)) return false;
  out = {a[3] / det, -a[1] / det, -a[2] / det, a[0] / det};
  return true;
}

}  // namespace

struct MeanValueStep::Program {
  sym::Program dag;
  int v_next = -1, z_next = -1;
  std::vector<Interval> parameters;  // P_k, variable slot 4 + k
  std::vector<double> mids;          // a double inside each
  std::unique_ptr<sym::Evaluator<Interval>> values;
  std::unique_ptr<sym::Evaluator<Grad<Interval>>> slopes;
};

MeanValueStep::MeanValueStep(ModelId model, const ParameterSet& parameters, const Rational& e, const Rational& dawdle,
                             const std::vector<ParameterRange>& ranges)
    : program_(std::make_unique<Program>()) {
  for (const ParameterRange& r : ranges) {
    const Interval hull = enclosing_interval(r.range);
    program_->parameters.push_back(hull);
    program_->mids.push_back(std::min(std::max(centre(hull), hull.inf()), hull.sup()));
  }
  {
    sym::ScopedProgram scope(program_->dag);
    using sym::Expr;
    Params<Expr> p = lift_params<Expr>(parameters);
    for (std::size_t k = 0; k < ranges.size(); ++k)
      if (!set_parameter(p, ranges[k].id, Expr::variable(first_parameter_slot + static_cast<int>(k))))
        throw std::invalid_argument("delta cannot range");
    if (!ranges.empty()) refresh_derived(p);
    const Expr v = Expr::variable(v_slot), z = Expr::variable(z_slot);
    const Expr vl = Expr::variable(leader_slot), vl_next = Expr::variable(leader_next_slot);
    const Expr step = Expr::constant(e);
    const Update<Expr> u = evaluate(model, p, State<Expr>{v, z, vl}, step, Expr::constant(dawdle));
    program_->v_next = u.v_next.id;
    program_->z_next = (z + step * (vl_next - u.v_next)).id;
  }
  program_->values = std::make_unique<sym::Evaluator<Interval>>(program_->dag);
  program_->slopes = std::make_unique<sym::Evaluator<Grad<Interval>>>(program_->dag);
}

MeanValueStep::~MeanValueStep() = default;

MeanValueStep::Set MeanValueStep::of_box(const Interval& v, const Interval& z) {
  Set s;
  s.m = {centre(v), centre(z)};
  s.a = {Interval(1), Interval(0), Interval(0), Interval(1)};
  s.r = {v - Interval(s.m[0]), z - Interval(s.m[1])};
  return s;
}

bool MeanValueStep::step(Set& s, const Interval& vl, const Interval& vl_next, std::array<Interval, 2>& enclosure) const {
  const std::size_t np = program_->parameters.size();
  if (s.c.size() != np) s.c.assign(np, {0.0, 0.0});
  std::vector<Interval> offset_p(np);  // p - mid P
  for (std::size_t k = 0; k < np; ++k) offset_p[k] = program_->parameters[k] - Interval(program_->mids[k]);
  const V2 m{Interval(s.m[0]), Interval(s.m[1])};
  V2 spread = times(s.a, s.r);
  for (std::size_t k = 0; k < np; ++k) {
    spread[0] += Interval(s.c[k][0]) * offset_p[k];
    spread[1] += Interval(s.c[k][1]) * offset_p[k];
  }
  const V2 h{m[0] + spread[0], m[1] + spread[1]};
  const Interval hv(std::min(h[0].inf(), s.m[0]), std::max(h[0].sup(), s.m[0]));
  const Interval hz(std::min(h[1].inf(), s.m[1]), std::max(h[1].sup(), s.m[1]));
  const std::size_t n = 2 + np;
  std::vector<Grad<Interval>> over_h = {Grad<Interval>::variable(hv, v_slot, n), Grad<Interval>::variable(hz, z_slot, n),
                                        Grad<Interval>::constant(vl), Grad<Interval>::constant(vl_next)};
  std::vector<Interval> at_m = {m[0], m[1], vl, vl_next};
  for (std::size_t k = 0; k < np; ++k) {
    over_h.push_back(Grad<Interval>::variable(program_->parameters[k], 2 + k, n));
    at_m.push_back(Interval(program_->mids[k]));
  }
  std::vector<Grad<Interval>> g;
  std::vector<Interval> f;
  if (program_->slopes->run(over_h, g) != sym::EvalStatus::ok || program_->values->run(at_m, f) != sym::EvalStatus::ok)
    return false;
  const auto& gv = g[static_cast<std::size_t>(program_->v_next)];
  const auto& gz = g[static_cast<std::size_t>(program_->z_next)];
  const M2 jacobian{gv.partial(v_slot), gv.partial(z_slot), gz.partial(v_slot), gz.partial(z_slot)};
  const V2 fm{f[static_cast<std::size_t>(program_->v_next)], f[static_cast<std::size_t>(program_->z_next)]};
  const M2 b = product(jacobian, s.a);
  const std::array<double, 2> m_next{centre(fm[0]), centre(fm[1])};
  V2 rest{fm[0] - Interval(m_next[0]), fm[1] - Interval(m_next[1])};
  std::vector<std::array<double, 2>> c_next(np);
  for (std::size_t k = 0; k < np; ++k) {
    const V2 moved_c = times(jacobian, {Interval(s.c[k][0]), Interval(s.c[k][1])});
    const V2 column{moved_c[0] + gv.partial(2 + k), moved_c[1] + gz.partial(2 + k)};
    c_next[k] = {centre(column[0]), centre(column[1])};
    if (!std::isfinite(c_next[k][0]) || !std::isfinite(c_next[k][1])) return false;
    rest[0] += (column[0] - Interval(c_next[k][0])) * offset_p[k];
    rest[1] += (column[1] - Interval(c_next[k][1])) * offset_p[k];
  }
  const M2 a_next = frame_for(b, s.r);
  M2 a_inv;
  if (!inverse(a_next, a_inv)) return false;
  const V2 moved = times(product(a_inv, b), s.r);
  const V2 offset = times(a_inv, rest);
  const V2 r_next{moved[0] + offset[0], moved[1] + offset[1]};
  const V2 back = times(a_next, r_next);
  V2 out{Interval(m_next[0]) + back[0], Interval(m_next[1]) + back[1]};
  for (std::size_t k = 0; k < np; ++k) {
    out[0] += Interval(c_next[k][0]) * offset_p[k];
    out[1] += Interval(c_next[k][1]) * offset_p[k];
  }
  for (const Interval& x : {r_next[0], r_next[1], out[0], out[1]})
    if (!bounded(x)) return false;
  s.m = m_next, s.a = a_next, s.r = r_next, s.c = std::move(c_next);
  enclosure = out;
  return true;
}

}  // namespace cfcert::check
