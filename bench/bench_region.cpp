// Parameter regions (docs/regions.md): the time to each map, regions per
// second, and how the time grows as the resolution is halved three times.
//  - the capped model's speed-limit threshold mu = 20.073 m/s (one
//    parameter, bracketed at each resolution);
//  - Lemma 3.1 for every tau, zeta, mu (three parameters, one proof);
//  - the capped model over (mu, alpha): the speed limit holds exactly for
//    mu >= 20 + alpha / 10, alpha in [0.1, 10] (two parameters, a map with a diagonal edge);
//  - IDM's minimum jam spacing one step ahead over (alpha, beta) in
//    [0.3, 3] x [0.5, 4] (two parameters, one proof);
//  - BDA-Newell's beta threshold for all time from the equilibrium line
//    (specs/bda-newell-beta-region.json) at dt = 0.001, 0.01 and 0.1 s, and
//    at dt = 0.001 as the resolution is halved (goal: to 0.01 in under 30 s);
//  - the IDM's minimum jam spacing for all time near its stop over (alpha,
//    beta) in [0.6, 0.9] x [1.5, 2] (specs/idm-stop-grid-range.json widened:
//    a grid invariant per region, over its whole box);
//  - the IDM from Treiber's start over alpha in [0.73, 0.7305], beta in
//    [1.67, 1.6705] (one trace over the box into a grid).
#include <chrono>
#include <cstdio>

#include "cfcert/engine/region.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {

CertifyProblem first_problem(const char* text) {
  return certify_problems(parse_spec(parse_exact_json(text, "bench"))).front();
}

void row(const char* name, const CertifyProblem& p, std::vector<Rational> resolution, const AllTimeRegions* all_time = nullptr) {
  RegionOptions o;
  o.resolution = std::move(resolution);
  o.time_limit = 300;
  const auto t0 = std::chrono::steady_clock::now();
  const RegionResult r = pave(p, o, all_time);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::size_t by[3] = {0, 0, 0};
  for (const Region& x : r.regions) ++by[static_cast<int>(x.verdict)];
  std::string res;
  for (const Rational& w : o.resolution) res += (res.empty() ? "" : "x") + to_exact_string(w);
  std::string bracket = "-";
  if (!r.transitions.empty())
    bracket = "[" + to_exact_string(r.transitions.front().within.lo) + ", " + to_exact_string(r.transitions.front().within.hi) + "]";
  std::printf("%-31s %-14s %8zu %6zu %6zu %6zu %9.3f %10.1f  %s%s\n", name, res.c_str(), r.regions.size(), by[0], by[1], by[2],
              s, static_cast<double>(r.certified_runs) / s, bracket.c_str(), r.budget_spent ? " (budget spent)" : "");
  std::fflush(stdout);
}

// A parameter of a spec as the range [lo, hi] (its value the range's min,
// as parse_spec leaves it).
void set_range(Spec& spec, ParameterId id, const Rational& lo, const Rational& hi) {
  spec.parameter_ranges[id] = {lo, hi};
  spec.parameters.set(id, lo);
}

}  // namespace

int main() {
  std::printf("%-31s %-14s %8s %6s %6s %6s %9s %10s  %s\n", "map", "resolution", "regions", "cert", "viol", "inconc",
              "seconds", "regions/s", "first change of verdict within");
  const CertifyProblem capped = first_problem(R"j({"model": {"name": "capped", "update": "min(v + e * alpha, 30)"},
    "parameters": {"mu": {"min": 20, "max": 40}}, "dt": 0.1, "leader": {"type": "stationary"},
    "domain": {"v": {"min": 0, "max": 20}, "z": {"min": 0, "max": 100}}, "principles": {"speed-limit": {}}})j");
  for (const Rational& w : {Rational(8, 100), Rational(4, 100), Rational(2, 100), Rational(1, 100)})
    row("capped speed limit (mu)", capped, {w});
  const CertifyProblem plane = first_problem(R"j({"model": {"name": "capped", "update": "min(v + e * alpha, 30)"},
    "parameters": {"mu": {"min": 20, "max": 21}, "alpha": {"min": 0.1, "max": 10}}, "dt": 0.1, "leader": {"type": "stationary"},
    "domain": {"v": {"min": 0, "max": 20}, "z": {"min": 0, "max": 100}}, "principles": {"speed-limit": {}}})j");
  for (const int parts : {8, 16, 32, 64})
    row("capped speed limit (mu, alpha)", plane, {Rational(1, parts), Rational(99, 10 * parts)});
  const CertifyProblem lemma = first_problem(R"j({"model": "newell",
    "parameters": {"tau": {"min": 0.5, "max": 3}, "zeta": {"min": 2, "max": 10}, "mu": {"min": 10, "max": 50}},
    "dt": {"min": 0, "max": 0.5}, "leader": {"type": "bounded", "max_speed": 50},
    "domain": {"v": {"min": 0, "max": 50}, "z": {"min": 0, "max": 300}},
    "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing", "forward-travel"]}}})j");
  row("Lemma 3.1 (zeta, tau, mu)", lemma, {Rational(1), Rational(1, 4), Rational(5)});
  const CertifyProblem idm = first_problem(R"j({"model": "idm",
    "parameters": {"alpha": {"min": 0.3, "max": 3}, "beta": {"min": 0.5, "max": 4}}, "dt": 0.1,
    "leader": {"type": "stationary"}, "domain": {"v": {"min": 0, "max": 30}, "z": {"min": 6, "max": 200}},
    "principles": {"minimum-jam-spacing": {"premises": ["minimum-jam-spacing", "forward-travel"]}}})j");
  for (const int parts : {4, 8})
    row("idm jam spacing (alpha, beta)", idm, {Rational(27, 10 * parts), Rational(35, 10 * parts)});
  Spec bda = read_spec_file(CFCERT_SPECS_DIR "/bda-newell-beta-region.json");
  const AllTimeRegions from_line{*bda.initial, bda.leader, all_time_options(bda)};
  for (const Rational& w : {Rational(8, 100), Rational(4, 100), Rational(2, 100), Rational(1, 100)})
    row("bda-newell beta, all time, 0.001", certify_problems(bda).front(), {w}, &from_line);
  for (const char* dt : {"0.01", "0.1"}) {
    Spec at = bda;
    apply_assignment(at, std::string("dt=") + dt);
    validate_spec(at);
    const AllTimeRegions line{*at.initial, at.leader, all_time_options(at)};
    row((std::string("bda-newell beta, all time, ") + dt).c_str(), certify_problems(at).front(), {Rational(1, 100)}, &line);
  }
  Spec stop = read_spec_file(CFCERT_SPECS_DIR "/idm-stop-grid-range.json");
  set_range(stop, ParameterId::alpha, Rational(6, 10), Rational(9, 10));
  set_range(stop, ParameterId::beta, Rational(15, 10), Rational(2));
  const AllTimeRegions near_stop{*stop.initial, stop.leader, all_time_options(stop)};
  for (const CertifyProblem& p : certify_problems(stop))
    if (p.principle == PrincipleId::minimum_jam_spacing)
      row("idm stop band, all time", p, {Rational(3, 40), Rational(1, 8)}, &near_stop);
  Spec treiber = read_spec_file(CFCERT_SPECS_DIR "/idm-all-time.json");
  set_range(treiber, ParameterId::alpha, Rational(73, 100), Rational(7305, 10000));
  set_range(treiber, ParameterId::beta, Rational(167, 100), Rational(16705, 10000));
  const AllTimeRegions from_rest{*treiber.initial, treiber.leader, all_time_options(treiber)};
  for (const CertifyProblem& p : certify_problems(treiber))
    if (p.principle == PrincipleId::minimum_jam_spacing)
      row("idm Treiber start, all time", p, {Rational(1, 2000), Rational(1, 2000)}, &from_rest);
  return 0;
}
