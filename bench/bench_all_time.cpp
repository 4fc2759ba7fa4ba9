// Prints the time to every for-all-time verdict of the stationary-leader
// matrix (every model x principle, from the equilibrium line v in [0, mu]
// with the principles' default premises), the traces and steps simulated,
// the fundamental diagram and stop per model, and the peak memory.
//   cfcert_bench_all_time [HORIZON_S]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/diagram.hpp"
#include "cfcert/engine/equilibria.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

int main(int argc, char** argv) {
  AllTimeOptions options;
  options.horizon = Rational(argc > 1 ? std::atoi(argv[1]) : 60);
  std::printf("stationary leader, dt = 0.001 s, from z = zeta + tau v, v in [0, mu]; horizon %s s\n",
              to_exact_string(options.horizon).c_str());
  std::printf("%-18s %-24s %-13s %-20s %8s %10s %9s\n", "model", "principle", "verdict", "method", "traces", "steps",
              "seconds");
  double total = 0;
  std::uint64_t steps = 0;
  int decided = 0, all = 0;
  for (const auto& m : model_table()) {
    Spec spec = default_spec(m.name);
    if (m.id == ModelId::idm || m.id == ModelId::idm_2013 || m.id == ModelId::gipps_simplified || m.id == ModelId::gipps)
      spec.parameters.set(ParameterId::mu, Rational(100, 3));
    InitialSet initial;
    initial.kind = InitialKind::equilibrium;
    initial.v = {Rational(0), spec.parameters[ParameterId::mu]};
    TraceCache cache;  // shared by the principles of a model, as in cfcert certify
    options.cache = &cache;
    for (const auto& p : certify_problems(spec)) {
      const auto t0 = std::chrono::steady_clock::now();
      const AllTimeResult r = certify_all_time(p, initial, spec.leader, options);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      total += s;
      steps += r.steps;
      ++all;
      if (r.verdict != Verdict::inconclusive) ++decided;
      std::printf("%-18s %-24s %-13s %-20s %8llu %10llu %9.4f\n", m.name, principle_info(p.principle).name,
                  to_string(r.verdict), r.method.empty() ? "-" : r.method.c_str(),
                  static_cast<unsigned long long>(r.traces), static_cast<unsigned long long>(r.steps), s);
      std::fflush(stdout);
    }
  }
  std::printf("\n%d of %d decided; %.2f s in all; %llu trace steps (%.0f steps/s)\n", decided, all, total,
              static_cast<unsigned long long>(steps), total > 0 ? steps / total : 0.0);
  std::printf("\n%-18s %-13s %10s %-40s\n", "model", "diagram", "seconds", "stop");
  for (const auto& m : model_table()) {
    ParameterSet ps;
    if (m.id == ModelId::idm || m.id == ModelId::idm_2013 || m.id == ModelId::gipps_simplified || m.id == ModelId::gipps)
      ps.set(ParameterId::mu, Rational(100, 3));
    const auto t0 = std::chrono::steady_clock::now();
    const DiagramResult d = fundamental_diagram(m.id, ps, Rational(1, 1000), Rational(200));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string stop;
    try {
      stop = stop_equilibrium(m.id, ps, Rational(1, 1000)).classification;
    } catch (const std::domain_error& e) {
      stop = e.what();
    }
    std::printf("%-18s %-13s %10.4f %-40.40s\n", m.name, to_string(d.verdict), s, stop.c_str());
  }
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\npeak memory %.1f MiB\n", usage.ru_maxrss / 1024.0);
}
