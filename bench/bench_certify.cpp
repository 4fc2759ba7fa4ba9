// Prints the time to each one-step verdict for every principle of every
// bundled spec, boxes per second, and the catalogue's total.
//   cfcert_bench_certify [SPECS_DIR] [TIME_LIMIT_S] [THREADS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cfcert/engine/certify.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : CFCERT_SPECS_DIR;
  CertifyBudget budget;
  budget.time_limit = argc > 2 ? std::atof(argv[2]) : 5;
  budget.threads = argc > 3 ? static_cast<unsigned>(std::atoi(argv[3])) : 0;
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().filename().string().find("schema") == std::string::npos)
      specs.push_back(entry.path().string());
  std::sort(specs.begin(), specs.end());
  std::printf("time limit %.1f s per principle, %s threads\n", budget.time_limit,
              budget.threads ? std::to_string(budget.threads).c_str() : "all hardware");
  std::printf("%-26s %-24s %-13s %9s %10s %12s\n", "spec", "principle", "verdict", "boxes", "seconds", "boxes/s");
  double decided_seconds = 0, all_seconds = 0;
  std::uint64_t decided = 0, undecided = 0, boxes = 0;
  for (const auto& path : specs) {
    const Spec spec = read_spec_file(path);
    for (const auto& p : certify_problems(spec)) {
      const auto t0 = std::chrono::steady_clock::now();
      const CertifyResult r = certify(p, budget);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      all_seconds += s;
      boxes += r.stats.boxes;
      if (r.verdict == Verdict::inconclusive) ++undecided;
      else ++decided, decided_seconds += s;
      std::printf("%-26s %-24s %-13s %9llu %10.4f %12.0f\n", std::filesystem::path(path).filename().c_str(),
                  principle_info(p.principle).name, to_string(r.verdict),
                  static_cast<unsigned long long>(r.stats.boxes), s, s > 0 ? r.stats.boxes / s : 0.0);
    }
  }
  std::printf("\n%llu verdicts decided in %.3f s; %llu inconclusive; %llu boxes in %.3f s in all (%.0f boxes/s)\n",
              static_cast<unsigned long long>(decided), decided_seconds, static_cast<unsigned long long>(undecided),
              static_cast<unsigned long long>(boxes), all_seconds, all_seconds > 0 ? boxes / all_seconds : 0.0);
}
