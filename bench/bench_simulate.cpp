// Prints the time of a 1e5-step trajectory of every model in double
// precision, and of shorter runs in interval and exact arithmetic.
#include <chrono>
#include <cstdio>

#include "cfcert/engine/simulate.hpp"

using namespace cfcert;

namespace {
double seconds_of(const SimulationSetup& s, Arithmetic a, int repeats) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) simulate(s, a);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count() / repeats;
}
}  // namespace

int main() {
  std::printf("%-18s %-9s %10s %12s %14s\n", "model", "numbers", "steps", "seconds", "steps/second");
  for (const auto& m : model_table()) {
    SimulationSetup s;
    s.model = m.id;
    s.parameters.set(ParameterId::mu, Rational(100, 3));
    s.dt = Rational(1, 1000);
    s.duration = Rational(100);  // 1e5 steps
    s.z0 = Rational(2500);
    if (m.id == ModelId::krauss) s.dawdle = Rational(1, 2);
    struct Row { Arithmetic a; Rational duration; int repeats; };
    for (const Row& r : {Row{Arithmetic::double_precision, Rational(100), 10},
                         Row{Arithmetic::interval, Rational(100), 3},
                         Row{Arithmetic::qr, Rational(100), 3},
                         Row{Arithmetic::exact, Rational(2), 1}}) {
      s.duration = r.duration;
      const double steps = to_nearest_double(r.duration / s.dt);
      const double t = seconds_of(s, r.a, r.repeats);
      std::printf("%-18s %-9s %10.0f %12.6f %14.0f\n", m.name, to_string(r.a), steps, t, steps / t);
      std::fflush(stdout);
    }
  }
  return 0;
}
