// Prints the time of a 1e5-step trajectory of every model in double
// precision, and of shorter runs in interval and exact arithmetic; then
// the same runs of each model written as a formula (cfcert models
// --formula), and the formula's time over the built-in's (goal: at most 2).
#include <chrono>
#include <cstdio>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/model/builtin_formulas.hpp"

using namespace cfcert;

namespace {
double seconds_of(const SimulationSetup& s, Arithmetic a, int repeats) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) simulate(s, a);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / repeats;
}

// The parameter set with the model's formula as a custom model.
ParameterSet with_formula(ModelId id, ParameterSet ps) {
  const ExactJson doc = parse_exact_json(builtin_formula(id), "cfcert models --formula");
  auto m = read_custom_model(doc, doc.value, "");
  use_custom_model(ps, m);
  return ps;
}
}  // namespace

int main() {
  std::printf("%-18s %-9s %10s %12s %14s %16s %8s\n", "model", "numbers", "steps", "seconds", "steps/second",
              "formula steps/s", "ratio");
  double worst = 0;
  for (const auto& m : model_table()) {
    SimulationSetup s;
    s.model = m.id;
    s.parameters.set(ParameterId::mu, Rational(100, 3));
    s.dt = Rational(1, 1000);
    s.duration = Rational(100);  // 1e5 steps
    s.z0 = Rational(2500);
    if (m.id == ModelId::krauss) s.dawdle = Rational(1, 2);
    SimulationSetup f = s;
    f.model = ModelId::custom;
    f.parameters = with_formula(m.id, s.parameters);
    struct Row { Arithmetic a; Rational duration; int repeats; };
    for (const Row& r : {Row{Arithmetic::double_precision, Rational(100), 10},
                         Row{Arithmetic::interval, Rational(100), 3},
                         Row{Arithmetic::qr, Rational(100), 3},
                         Row{Arithmetic::exact, Rational(2), 1}}) {
      s.duration = f.duration = r.duration;
      const double steps = to_nearest_double(r.duration / s.dt);
      const double t = seconds_of(s, r.a, r.repeats), tf = seconds_of(f, r.a, r.repeats);
      worst = std::max(worst, tf / t);
      std::printf("%-18s %-9s %10.0f %12.6f %14.0f %16.0f %8.2f\n", m.name, to_string(r.a), steps, t, steps / t,
                  steps / tf, tf / t);
      std::fflush(stdout);
    }
  }
  std::printf("\nformula over built-in, worst: %.2f (goal: at most 2)\n", worst);
  return 0;
}
