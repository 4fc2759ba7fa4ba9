// The paper's numerical examples, run from the bundled specs.
#include <doctest/doctest.h>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {
SimulationSummary run_spec(const char* name) {
  const Spec spec = read_spec_file(std::string(CFCERT_SPECS_DIR) + "/" + name);
  return simulate(simulation_setup(spec), Arithmetic::double_precision);
}
}  // namespace

TEST_CASE("BA-Newell from (30 m/s, 55 m): deceleration reaches 18.75 m/s^2, spacing and speed stay valid") {
  const auto s = run_spec("ba-newell.json");
  CHECK(s.max_decel == doctest::Approx(18.75).epsilon(1e-9));
  CHECK(s.max_decel_time == doctest::Approx(0.001));  // the very first braking step
  CHECK(s.min_spacing >= 7 - 1e-9);
  CHECK(s.min_speed >= 0);
}

TEST_CASE("BDA-Newell from (30, 400), dt = 1e-4: the paper's figures are those of beta = 1.67") {
  const auto s = run_spec("bda-newell.json");
  // Cruises at 30 m/s to the critical spacing zeta + tau mu = 55 m, then brakes at beta.
  CHECK(*s.braking_onset_spacing == doctest::Approx(55).epsilon(1e-3));
  CHECK(*s.braking_onset_time == doctest::Approx(11.5).epsilon(1e-3));
  CHECK(*s.time_to_stop == doctest::Approx(18.0).epsilon(3e-3));   // 30 / 1.67 = 17.96 s
  CHECK(*s.stop_spacing == doctest::Approx(-214.5).epsilon(1e-3)); // 55 - 30^2 / (2 * 1.67)
  CHECK(*s.comfort_spacing_violation_time < *s.stop_time);
  CHECK(s.min_speed < 0);  // it then travels backward
  // As the text states it (beta = 2): a halt after 15 s at -170 m, not the quoted figures.
  const auto b2 = run_spec("bda-newell-beta2.json");
  CHECK(*b2.time_to_stop == doctest::Approx(15.0).epsilon(3e-3));
  CHECK(*b2.stop_spacing == doctest::Approx(-170).epsilon(1e-3));
  CHECK(std::abs(*b2.stop_spacing - (-214.5)) > 40);
}

TEST_CASE("IDM, Treiber 2000 Figure 2: braking starts beyond 1000 m and the speed goes negative near the end") {
  const auto s = run_spec("idm.json");
  CHECK(s.completed);
  CHECK(*s.braking_onset_spacing > 1000);
  // About 2.7 times the safe stopping distance zeta + B(mu) of the paper (366 m).
  CHECK(*s.braking_onset_spacing > 2.7 * (30 * 1 + 30 * 30 / (2 * 1.67)));
  REQUIRE(s.backward_travel_time);
  CHECK(*s.backward_travel_time > 100);
  CHECK(s.min_speed < 0);
  CHECK(s.min_spacing > 5);  // minimum jam spacing kept
  CHECK(s.min_spacing < 7);  // comfort jam spacing not
  const auto s13 = run_spec("idm-2013.json");
  CHECK(*s13.braking_onset_spacing > 1000);
  CHECK(s13.min_speed < 0);
}

TEST_CASE("simplified Gipps, Figure 7: peaks near 108 km/h, stops in about 301 m, never backward") {
  const auto s = run_spec("gipps-simplified.json");
  CHECK(s.peak_speed * 3.6 == doctest::Approx(108).epsilon(0.01));
  CHECK(*s.stopping_distance == doctest::Approx(301).epsilon(0.01));
  CHECK(s.min_speed >= 0);
  CHECK(s.min_spacing >= 7);
  CHECK(s.max_decel == doctest::Approx(1.6).epsilon(0.02));  // "a minimum value of about -1.6 m/s^2"
  CHECK(s.final_spacing == doctest::Approx(7).epsilon(1e-3));
}
