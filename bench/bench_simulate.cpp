// Prints the time of a 1e5-step trajectory of every model in double
// precision, and of shorter runs in interval and exact arithmetic; then
// the same runs of each model written as a formula (cfcert models
// --formula), and the formula's time over the built-in's (goal: at most 2).
// Arguments, when given, restrict the rows to those models and number
// types ("cfcert_bench idm double").
#include <chrono>
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/model/builtin_formulas.hpp"

using namespace cfcert;

namespace {
double seconds_of(const SimulationSetup& s, Arithmetic a) {
  const auto t0 = std::chrono::steady_clock::now();
  simulate(s, a);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// The fastest of `repeats` runs of each, the two alternating (a busy
// machine slows some runs, and both alike).
std::pair<double, double> fastest_of(const SimulationSetup& a, const SimulationSetup& b, Arithmetic numbers,
                                     int repeats) {
  double best_a = 0, best_b = 0;
  for (int i = 0; i < repeats; ++i) {
    const double ta = seconds_of(a, numbers), tb = seconds_of(b, numbers);
    best_a = i == 0 ? ta : std::min(best_a, ta);
    best_b = i == 0 ? tb : std::min(best_b, tb);
  }
  return {best_a, best_b};
}

// The parameter set with the model's formula as a custom model.
ParameterSet with_formula(ModelId id, ParameterSet ps) {
  const ExactJson doc = parse_exact_json(builtin_formula(id), "cfcert models --formula");
  auto m = read_custom_model(doc, doc.value, "");
  use_custom_model(ps, m);
  return ps;
}
}  // namespace

int main(int argc, char** argv) {
  const auto wanted = [&](const char* name) {
    bool any = false;
    for (int i = 1; i < argc; ++i) any = any || std::strcmp(argv[i], name) == 0;
    return any;
  };
  bool filter_models = false, filter_numbers = false;
  for (const auto& m : model_table()) filter_models = filter_models || wanted(m.name);
  for (const Arithmetic a : {Arithmetic::double_precision, Arithmetic::interval, Arithmetic::qr, Arithmetic::exact})
    filter_numbers = filter_numbers || wanted(to_string(a));
  std::printf("%-18s %-9s %10s %12s %14s %16s %8s\n", "model", "numbers", "steps", "seconds", "steps/second",
              "formula steps/s", "ratio");
  double worst = 0;
  for (const auto& m : model_table()) {
    if (filter_models && !wanted(m.name)) continue;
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
    for (const Row& r : {Row{Arithmetic::double_precision, Rational(100), 50},
                         Row{Arithmetic::interval, Rational(100), 5},
                         Row{Arithmetic::qr, Rational(100), 3},
                         Row{Arithmetic::exact, Rational(2), 1}}) {
      if (filter_numbers && !wanted(to_string(r.a))) continue;
      s.duration = f.duration = r.duration;
      const double steps = to_nearest_double(r.duration / s.dt);
      const auto [t, tf] = fastest_of(s, f, r.a, r.repeats);
      worst = std::max(worst, tf / t);
      std::printf("%-18s %-9s %10.0f %12.6f %14.0f %16.0f %8.2f\n", m.name, to_string(r.a), steps, t, steps / t,
                  steps / tf, tf / t);
      std::fflush(stdout);
    }
  }
  std::printf("\nformula over built-in, worst: %.2f (goal: at most 2)\n", worst);
  return 0;
}
