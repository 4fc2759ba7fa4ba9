// The fundamental diagram and the stop's linearisation against the paper's
// closed forms (Lemmas 3.2 and 3.4, Eq. Gipps-triangular-vk, Section 4.1).
#include <doctest/doctest.h>

#include <cmath>

#include "cfcert/engine/diagram.hpp"
#include "cfcert/engine/equilibria.hpp"

using namespace cfcert;

namespace {
Rational q(const char* s) { return *parse_rational(s); }
ParameterSet paper(bool mu_120_kmh) {
  ParameterSet p;
  if (mu_120_kmh) p.set(ParameterId::mu, Rational(100, 3));
  return p;
}
}  // namespace

TEST_CASE("Newell's family has the triangular diagram with tau, the simplified Gipps model with tau'") {
  struct Case {
    ModelId model;
    bool mu_120;
    double time_gap;
  };
  for (const Case c : {Case{ModelId::newell, false, 1.6}, Case{ModelId::ba_newell, false, 1.6},
                       Case{ModelId::bda_newell, false, 1.6}, Case{ModelId::gipps_simplified, true, 1.0},
                       Case{ModelId::gipps, true, 1.0}}) {
    INFO(model_info(c.model).name);
    const ParameterSet p = paper(c.mu_120);
    const DiagramResult r = fundamental_diagram(c.model, p, q("0.001"), Rational(200));
    REQUIRE(r.verdict == Verdict::certified);
    CHECK(r.shape.triangular);
    CHECK(r.shape.time_gap == doctest::Approx(c.time_gap).epsilon(1e-6));
    const double mu = to_nearest_double(p[ParameterId::mu]);
    CHECK(r.shape.free_flow_speed == doctest::Approx(mu).epsilon(1e-8));
    // Closed forms: z_c = zeta + mu T, q_c = mu / z_c, w = -zeta / T.
    CHECK(r.shape.critical_spacing == doctest::Approx(7 + mu * c.time_gap).epsilon(1e-6));
    CHECK(r.shape.capacity == doctest::Approx(mu / (7 + mu * c.time_gap)).epsilon(1e-6));
    CHECK(r.shape.wave_speed == doctest::Approx(-7 / c.time_gap).epsilon(1e-5));
    // Every enclosure holds the closed form V(z) = min(mu, (z - zeta)/T).
    for (const auto& d : r.samples) {
      const double v = std::min(mu, (to_nearest_double(d.z) - 7) / c.time_gap);
      CHECK(d.v.lo <= v + 1e-7);
      CHECK(v - 1e-7 <= d.v.hi);
    }
  }
}

TEST_CASE("The IDM's diagram is well defined but not triangular, with free flow below mu") {
  const DiagramResult r = fundamental_diagram(ModelId::idm, paper(true), q("0.001"), Rational(200));
  REQUIRE(r.verdict == Verdict::certified);
  CHECK_FALSE(r.shape.triangular);
  CHECK(r.shape.free_flow_speed < 100.0 / 3);
  // Hand check at one spacing: a(V, z, V) = 0 with the IDM's formula.
  const auto& d = r.samples[r.samples.size() / 2];
  const double z = to_nearest_double(d.z), v = d.v.mid(), s = 2 + 1.6 * v;
  CHECK(1 - std::pow(v / (100.0 / 3), 4) - (s / (z - 5)) * (s / (z - 5)) == doctest::Approx(0).epsilon(1e-6));
}

TEST_CASE("The stop: the IDM's stable spiral (backward travel), Newell's node") {
  const StopEquilibrium idm = stop_equilibrium(ModelId::idm, paper(true), q("0.001"));
  CHECK(to_nearest_double(idm.z) == doctest::Approx(7));
  CHECK(idm.classification == "stable spiral");
  CHECK(idm.backward_travel);
  // By hand: a_v = -2 alpha tau / (zeta - zeta') = -1.168, a_z = 2 alpha / (zeta - zeta') = 0.73, so
  // lambda = a_v/2 +- sqrt(a_v^2/4 - a_z) = -0.584 +- 0.6237i (the paper's Section 4.1).
  CHECK(idm.eigenvalues[0].real() == doctest::Approx(-0.584).epsilon(1e-6));
  CHECK(std::fabs(idm.eigenvalues[0].imag()) == doctest::Approx(0.62365).epsilon(1e-4));
  const StopEquilibrium newell = stop_equilibrium(ModelId::newell, paper(false), q("0.001"));
  CHECK(newell.classification == "stable node");
  CHECK_FALSE(newell.backward_travel);
  // The 2013 IDM clamps its dynamic gap at 0, which switches branch at v = 0.
  CHECK_FALSE(stop_equilibrium(ModelId::idm_2013, paper(true), q("0.001")).differentiable);
  CHECK_THROWS_AS(stop_equilibrium(ModelId::krauss, paper(false), q("0.001")), std::domain_error);
}
