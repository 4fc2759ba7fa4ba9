// Grid invariants (docs/grid.md): for each case, the verdict, the cells
// evaluated per second, the leaves of the adaptive partition against a
// uniform grid as fine as its finest leaf (memory), and the peak memory.
//   cfcert_bench_grid
#include <sys/resource.h>

#include <cstdio>

#include "cfcert/engine/grid.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {

CertifyProblem problem_of(const char* model, PrincipleId principle, const Rational& dt, const Rational& mu) {
  Spec spec = default_spec(model);
  spec.parameters.set(ParameterId::mu, mu);
  for (auto p : certify_problems(spec))
    if (p.principle == principle) {
      p.domain[static_cast<int>(Var::e)] = {dt, dt};
      return p;
    }
  throw std::runtime_error("no such principle");
}

void run(const char* name, const CertifyProblem& p, const Range& v, const Range& z, const GridTarget& t,
         const GridOptions& o) {
  const GridResult r = grid_invariant(p, v, z, t, o);
  std::printf("%-44s %-13s %8llu %9llu %12llu %10.0f %11llu %6.2f%% %8.3f  %s\n", name, to_string(r.verdict),
              static_cast<unsigned long long>(r.leaves), static_cast<unsigned long long>(r.invariant.size()),
              static_cast<unsigned long long>(r.model_steps), r.seconds > 0 ? r.images / r.seconds : 0.0,
              static_cast<unsigned long long>(r.uniform_leaves), 100.0 * r.leaves / std::max<std::uint64_t>(1, r.uniform_leaves),
              r.seconds, r.note.c_str());
  std::fflush(stdout);
}

}  // namespace

int main() {
  std::printf("%-44s %-13s %8s %9s %12s %10s %11s %7s %8s\n", "case", "verdict", "leaves", "in W", "model steps",
              "cells/s", "uniform", "share", "seconds");
  const Rational mu_idm(100, 3);
  GridOptions o;
  {
    GridTarget t;
    t.kind = GridTarget::box;
    t.v = {Rational(-1, 100), Rational(1, 100)};
    t.z = {Rational(699, 100), Rational(701, 100)};
    for (const char* dt : {"1/10", "1/100", "1/1000"}) {
      const CertifyProblem p = problem_of("idm", PrincipleId::minimum_jam_spacing, *parse_rational(dt), mu_idm);
      run((std::string("idm min-jam near the stop, dt ") + dt).c_str(), p, {Rational(-1), Rational(1)},
          {Rational(6), Rational(8)}, t, o);
    }
  }
  std::printf("\n");
  {
    // Larger regions around the stop: W is found at the coarse level, and
    // refinement follows its boundary.
    GridTarget t;
    t.kind = GridTarget::box;
    for (const char* dt : {"1/10", "1/100"})
      for (int r : {1, 2, 4}) {
        t.v = {Rational(-r, 2), Rational(r, 2)};
        t.z = {Rational(7) - Rational(r, 2), Rational(7) + Rational(r)};
        const CertifyProblem p = problem_of("idm", PrincipleId::minimum_jam_spacing, *parse_rational(dt), mu_idm);
        run((std::string("idm min-jam from a box, v +-") + std::to_string(r) + ", z 7 +-" + std::to_string(2 * r) + ", dt " + dt).c_str(), p,
            {Rational(-r), Rational(r)}, {Rational(7 - 2 * r) < Rational(5) ? Rational(5) : Rational(7 - 2 * r), Rational(7 + 2 * r)}, t, o);
      }
  }
  std::printf("\n");
  {
    // The leader's speed as a third dimension: the IDM behind a constant
    // leader of any speed in a range, from the box of
    // specs/idm-follow-range-grid.json.
    GridTarget t;
    t.kind = GridTarget::box;
    t.v = {Rational(19), Rational(21)};
    t.z = {Rational(40), Rational(43)};
    struct Case {
      const char* name;
      const char* dt;
      Rational lo, hi, z_max;
      unsigned depth;
    };
    const Case cases[] = {
        {"idm behind [19.5, 20.5], z <= 64, dt 1/10", "1/10", Rational(39, 2), Rational(41, 2), Rational(64), 6},
        {"idm behind [20, 21], z <= 64, dt 1/10", "1/10", Rational(20), Rational(21), Rational(64), 6},
        {"idm behind [20, 21], z <= 50, dt 1/10", "1/10", Rational(20), Rational(21), Rational(50), 9},
        {"idm behind [20, 20.125], z <= 64, dt 1/100", "1/100", Rational(20), Rational(161, 8), Rational(64), 8},
        {"idm behind [19.5, 20.5], z <= 64, dt 1/100", "1/100", Rational(39, 2), Rational(41, 2), Rational(64), 8},
    };
    for (const Case& c : cases) {
      CertifyProblem p = problem_of("idm", PrincipleId::minimum_jam_spacing, *parse_rational(c.dt), mu_idm);
      p.leader.kind = LeaderClass::constant;
      t.leader = Range{c.lo, c.hi};
      GridOptions g = o;
      g.max_depth = c.depth;
      g.max_leaves = 2000000;
      run(c.name, p, {Rational(16), Rational(24)}, {Rational(32), c.z_max}, t, g);
    }
  }
  std::printf("\n");
  struct rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak memory %.1f MiB\n", usage.ru_maxrss / 1024.0);
}
