#include "cfcert/engine/equilibria.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"

namespace cfcert {

StopEquilibrium stop_equilibrium(ModelId model, const ParameterSet& ps, const Rational& e) {
  StopEquilibrium out;
  sym::Program program;
  int accel = -1;
  {
    sym::ScopedProgram scope(program);
    using sym::Expr;
    const Params<Expr> p = lift_params<Expr>(ps);
    const Expr v = Expr::variable(0), z = Expr::variable(1), step = Expr::constant(e);
    const Update<Expr> u = evaluate(model, p, State<Expr>{v, z, Expr(0)}, step, Expr(0));
    accel = ((u.v_next - v) / step).id;
  }
  const auto k = static_cast<std::size_t>(accel);
  sym::Evaluator<RationalInterval> exact(program);
  auto a_at = [&](const Rational& z) {
    std::vector<RationalInterval> x = {RationalInterval(Rational(0)), RationalInterval(z)}, out_values;
    if (exact.run(x, out_values) == sym::EvalStatus::failed) throw std::domain_error("the model is undefined at the stop");
    return out_values[k];
  };
  // a(0, z) rises through 0 at the stop: bisect on its sign.
  // From just below zeta (every model is defined there) up to the equilibrium line at mu.
  Rational lo = ps[ParameterId::zeta] - Rational(1, 1000), hi = ps[ParameterId::zeta] + ps[ParameterId::mu] * ps[ParameterId::tau];
  if (!(a_at(lo).upper() < Rational(0)))
    throw std::domain_error("no isolated stop: a(0, z) is not negative just below zeta (Krauss's max(0, .) stops at every z <= zeta)");
  if (!(Rational(0) <= a_at(hi).lower()))
    throw std::domain_error("no stop with a(0, z) = 0 for z in [zeta - 0.001, zeta + mu tau]");
  for (int i = 0; i < 200 && *parse_rational("1e-12") < hi - lo; ++i) {
    const Rational c = (lo + hi) / Rational(2);
    const RationalInterval a = a_at(c);
    if (!(Rational(0) < a.lower()) && !(a.upper() < Rational(0))) {  // 0 inside: the root's enclosure is c
      lo = hi = c;
      break;
    }
    (a.upper() < Rational(0) ? lo : hi) = c;
  }
  out.z = (lo + hi) / Rational(2);
  sym::Evaluator<Grad<Interval>> grad(program);
  // Over a tiny box about the stop, not at the point: a branch that
  // switches at the stop then shows as a derivative with two values.
  const double zs = to_nearest_double(out.z), r = 1e-9;
  std::vector<Grad<Interval>> x = {Grad<Interval>::variable(Interval(-r, r), 0, 2),
                                   Grad<Interval>::variable(Interval(zs - r, zs + r), 1, 2)},
                              values;
  if (grad.run(x, values) == sym::EvalStatus::failed) throw std::domain_error("no derivative at the stop");
  const Interval av = values[k].partial(0), az = values[k].partial(1);
  out.a_v = {av.inf(), av.sup()};
  out.a_z = {az.inf(), az.sup()};
  auto single = [](const Interval& d) { return d.sup() - d.inf() <= 1e-6 * std::max(1.0, std::fabs(d.inf())); };
  out.differentiable = single(av) && single(az);
  out.jacobian << out.a_v.mid(), out.a_z.mid(), -1, 0;
  const Eigen::EigenSolver<Eigen::Matrix2d> solver(out.jacobian);
  out.eigenvalues[0] = solver.eigenvalues()[0];
  out.eigenvalues[1] = solver.eigenvalues()[1];
  const double re0 = out.eigenvalues[0].real(), re1 = out.eigenvalues[1].real();
  const bool complex = std::fabs(out.eigenvalues[0].imag()) > 0;
  if (!out.differentiable) out.classification = "not differentiable (a branch switches at the stop)";
  else if (complex) out.classification = re0 < 0 ? "stable spiral" : re0 > 0 ? "unstable spiral" : "centre";
  else if (re0 < 0 && re1 < 0) out.classification = "stable node";
  else if (re0 > 0 && re1 > 0) out.classification = "unstable node";
  else out.classification = "saddle";
  out.backward_travel = out.differentiable && complex;
  return out;
}

}  // namespace cfcert
