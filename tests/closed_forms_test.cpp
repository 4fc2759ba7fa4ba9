// The model library against the paper's closed forms.
#include <doctest/doctest.h>

#include <complex>

#include "cfcert/engine/linearize.hpp"
#include "cfcert/engine/simulate.hpp"
#include "cfcert/model/models.hpp"

using namespace cfcert;

namespace {
// Is (v, z) with v_L = v a steady state: v(t+e) = v exactly?
Tri steady(ModelId m, const ParameterSet& set, const Rational& v, const Rational& z) {
  const auto p = lift_params<RationalInterval>(set);
  const auto u = evaluate(m, p, State<RationalInterval>{v, z, v}, RationalInterval(Rational(1, 1000)),
                          RationalInterval(0));
  return u.v_next == RationalInterval(v);
}
}  // namespace

TEST_CASE("Newell family: the triangular fundamental diagram v = min(mu, (1/k - zeta)/tau), exactly") {
  const ParameterSet set;
  for (ModelId m : {ModelId::newell, ModelId::ba_newell, ModelId::bda_newell}) {
    for (int i = 1; i <= 40; ++i) {
      // Densities k = 1/z from jam (z = zeta) to free flow (z = 100 m).
      const Rational z = Rational(7) + Rational(93 * i, 40);
      const Rational k = Rational(1) / z;
      Rational v = (Rational(1) / k - Rational(7)) / Rational(8, 5);
      if (Rational(30) < v) v = Rational(30);
      CHECK_MESSAGE(certainly(steady(m, set, v, z)), model_info(m).name);
      // Any other speed at this spacing is not steady.
      CHECK(certainly_not(steady(m, set, v + Rational(1, 10), z)));
    }
  }
}

TEST_CASE("simplified Gipps: a triangular diagram with tau' in place of tau") {
  const ParameterSet set;
  for (int i = 0; i <= 29; ++i) {
    const Rational v(i);
    // Steady exactly at z = zeta + tau' v, where the root is a rational square.
    CHECK(certainly(steady(ModelId::gipps_simplified, set, v, Rational(7) + v)));
    if (i > 0) {
      // Not at Newell's z = zeta + tau v.
      CHECK(certainly_not(steady(ModelId::gipps_simplified, set, v, Rational(7) + Rational(8, 5) * v)));
    }
  }
  // Free flow: at mu the acceleration term is v itself.
  CHECK(certainly(steady(ModelId::gipps_simplified, set, Rational(30), Rational(200))));
}

TEST_CASE("simplified Gipps behind a stationary leader follows v(z) and a(z) of Section 5.1") {
  SimulationSetup s;
  s.model = ModelId::gipps_simplified;
  s.v0 = Rational(30);
  s.z0 = Rational(7) + Rational(30) + Rational(900) / (Rational(2) * Rational(167, 100));  // zeta + B(30)
  s.dt = Rational(1, 1000);
  s.duration = Rational(60);
  const double beta = 1.67, tau_r = 1.0, zeta = 7;
  int compared = 0;
  double worst_v = 0, worst_a = 0;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& r) {
    if (r.final_row || r.z.lo < zeta + 1) return;
    const double root = std::sqrt(beta * beta * tau_r * tau_r + 2 * beta * (r.z.lo - zeta));
    const double v_z = -beta * tau_r + root, a_z = -beta + beta * beta * tau_r / root;
    worst_v = std::max(worst_v, std::abs(r.v.lo - v_z));
    if (r.step > 0) worst_a = std::max(worst_a, std::abs(r.a.lo - a_z));
    ++compared;
  };
  const auto summary = simulate(s, Arithmetic::double_precision, cb);
  CHECK(compared > 10000);
  CHECK(worst_v < 0.05);   // O(dt) discretisation error
  CHECK(worst_a < 0.05);
  CHECK(summary.min_speed >= 0);
  CHECK(summary.max_decel <= beta);
  CHECK(summary.min_spacing >= zeta);
}

TEST_CASE("IDM linearised at the stop (v, z - zeta) = (0, 0): a stable spiral, -0.584 +- 0.624i") {
  const ParameterSet set;  // zeta 7, zeta' 5, tau 1.6, alpha 0.73
  const Eigen::Matrix2d j = stationary_leader_jacobian(ModelId::idm, set, 0.0, 7.0, 1.0);
  // The paper's Jacobian: [[-2 tau alpha/(zeta - zeta'), 2 alpha/(zeta - zeta')], [-1, 0]].
  CHECK(j(0, 0) == doctest::Approx(-2 * 1.6 * 0.73 / 2).epsilon(1e-6));
  CHECK(j(0, 1) == doctest::Approx(2 * 0.73 / 2).epsilon(1e-6));
  const Eigen::EigenSolver<Eigen::Matrix2d> solver(j);
  auto values = solver.eigenvalues();
  const std::complex<double> a = values(0), b = values(1);
  CHECK(a.real() == doctest::Approx(-0.584).epsilon(1e-3));
  CHECK(b.real() == doctest::Approx(-0.584).epsilon(1e-3));
  CHECK(std::abs(a.imag()) == doctest::Approx(0.624).epsilon(1e-3));
  CHECK(a.imag() == doctest::Approx(-b.imag()));
  // The closed form of the paper.
  const double scale = 0.73 / 2, disc = 1.6 * 1.6 - 2 * 2 / 0.73;
  CHECK(a.real() == doctest::Approx(-scale * 1.6).epsilon(1e-6));
  CHECK(std::abs(a.imag()) == doctest::Approx(scale * std::sqrt(-disc)).epsilon(1e-6));
}
