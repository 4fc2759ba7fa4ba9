// Poses the same one-step questions to Z3 (nonlinear real arithmetic) and
// prints its answer and time beside cfcert's, per principle of every
// bundled spec. The question is the engine's own symbolic form: is there a
// point of the box where the premises hold and the margin is < 0? unsat is
// "certified", sat "violated". Square roots become r >= 0, r^2 = argument
// (with argument >= 0, as the model requires); divisors are required > 0
// (every divisor of the bundled models is a positive quantity where the
// model is defined: the IDM's z - zeta', tau, mu, beta).
//   cfcert_bench_smt [SPECS_DIR] [Z3_TIMEOUT_S] [CFCERT_TIME_LIMIT_S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <z3++.h>

#include "cfcert/engine/certify.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {

std::string numeral(const Rational& q) { return to_exact_string(q); }

// Translates the part of the DAG the roots reach (the program also holds
// the engine's own rewritings of the margin, which are not the question);
// side conditions (roots, divisors) go to `side`.
std::vector<z3::expr> translate(z3::context& c, const sym::Program& p, const std::vector<int>& roots,
                                std::vector<z3::expr>& side) {
  std::vector<char> needed(p.size(), 0);
  for (int r : roots)
    if (r >= 0) needed[static_cast<std::size_t>(r)] = 1;
  for (std::size_t i = p.size(); i-- > 0;)
    if (needed[i])
      for (int a : p.node(static_cast<int>(i)).args) needed[static_cast<std::size_t>(a)] = 1;
  std::vector<z3::expr> e;
  e.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const sym::Node& n = p.node(static_cast<int>(i));
    auto a = [&](std::size_t k) { return e[static_cast<std::size_t>(n.args[k])]; };
    if (!needed[i]) {
      e.push_back(c.bool_val(false));  // a placeholder nothing reads
      continue;
    }
    switch (n.op) {
      case sym::Op::constant: e.push_back(c.real_val(numeral(n.value).c_str())); break;
      case sym::Op::variable: e.push_back(c.real_const(var_name(static_cast<Var>(n.index)))); break;
      case sym::Op::add: e.push_back(a(0) + a(1)); break;
      case sym::Op::sub: e.push_back(a(0) - a(1)); break;
      case sym::Op::mul: e.push_back(a(0) * a(1)); break;
      case sym::Op::div:
        if (p.node(n.args[1]).op != sym::Op::constant) side.push_back(a(1) > 0);
        e.push_back(a(0) / a(1));
        break;
      case sym::Op::neg: e.push_back(-a(0)); break;
      case sym::Op::min:
      case sym::Op::max: {
        z3::expr acc = a(0);
        for (std::size_t k = 1; k < n.args.size(); ++k)
          acc = n.op == sym::Op::min ? z3::ite(acc <= a(k), acc, a(k)) : z3::ite(acc >= a(k), acc, a(k));
        e.push_back(acc);
        break;
      }
      case sym::Op::sqrt: {
        z3::expr r = c.real_const(("root" + std::to_string(i)).c_str());
        side.push_back(r >= 0);
        side.push_back(a(0) >= 0);
        side.push_back(r * r == a(0));
        e.push_back(r);
        break;
      }
      case sym::Op::square: e.push_back(a(0) * a(0)); break;
      case sym::Op::pow_int: {
        z3::expr acc = a(0);
        for (int k = 1; k < n.index; ++k) acc = acc * a(0);
        e.push_back(acc);
        break;
      }
      case sym::Op::less: e.push_back(a(0) < a(1)); break;
      case sym::Op::less_equal: e.push_back(a(0) <= a(1)); break;
      case sym::Op::logical_and: e.push_back(a(0) && a(1)); break;
      case sym::Op::logical_or: e.push_back(a(0) || a(1)); break;
      case sym::Op::logical_not: e.push_back(!a(0)); break;
      case sym::Op::select: e.push_back(z3::ite(a(0), a(1), a(2))); break;
      // Nonlinear real arithmetic has no exponential: such questions are
      // not posed to Z3.
      case sym::Op::exp:
      case sym::Op::log:
      case sym::Op::tanh: throw std::domain_error("exp, log and tanh are outside Z3's nonlinear real arithmetic");
      case sym::Op::floor: throw std::domain_error("floor is outside Z3's nonlinear real arithmetic");
    }
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : CFCERT_SPECS_DIR;
  const unsigned timeout_ms = static_cast<unsigned>(1000 * (argc > 2 ? std::atof(argv[2]) : 10));
  CertifyBudget budget;
  budget.time_limit = argc > 3 ? std::atof(argv[3]) : 5;
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().filename().string().find("schema") == std::string::npos)
      specs.push_back(entry.path().string());
  std::sort(specs.begin(), specs.end());
  std::printf("Z3 %s, timeout %.0f s per principle; cfcert time limit %.0f s\n", Z3_get_full_version(),
              timeout_ms / 1000.0, budget.time_limit);
  std::printf("%-26s %-24s %-13s %10s %-13s %10s\n", "spec", "principle", "cfcert", "seconds", "z3", "seconds");
  double t_cfcert = 0, t_z3 = 0;
  int agree = 0, z3_undecided = 0, cfcert_undecided = 0, disagree = 0, questions = 0;
  for (const auto& path : specs) {
    const Spec spec = read_spec_file(path);
    for (const auto& problem : certify_problems(spec)) {
      if (problem.principle == PrincipleId::well_defined) continue;
      const auto t0 = std::chrono::steady_clock::now();
      const CertifyResult r = certify(problem, budget);
      const double s_cfcert = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      // Z3: violated as soon as one obligation is sat; certified if all unsat.
      const auto t1 = std::chrono::steady_clock::now();
      std::string z3_verdict = "certified";
      try {
      for (const auto& o : symbolic_obligations(problem)) {
        z3::context c;
        z3::solver solver(c);
        z3::params params(c);
        params.set("timeout", timeout_ms);
        solver.set(params);
        std::vector<z3::expr> side;
        std::vector<int> roots = {o.margin};
        for (const auto& premise : o.premises) roots.push_back(premise.first);
        const auto e = translate(c, o.program, roots, side);
        const auto free = free_variables(problem);
        for (int i = 0; i < var_count; ++i) {
          const z3::expr x = c.real_const(var_name(static_cast<Var>(i)));
          const Range& b = o.box[i];
          if (free[static_cast<std::size_t>(i)]) {
            solver.add(x >= c.real_val(numeral(b.lo).c_str()));
            solver.add(x <= c.real_val(numeral(b.hi).c_str()));
          } else {
            solver.add(x == c.real_val(numeral(b.lo).c_str()));
          }
        }
        for (const auto& s : side) solver.add(s);
        for (const auto& [node, strict] : o.premises)
          solver.add(strict ? e[static_cast<std::size_t>(node)] > 0 : e[static_cast<std::size_t>(node)] >= 0);
        solver.add(e[static_cast<std::size_t>(o.margin)] < 0);
        const z3::check_result answer = solver.check();
        if (answer == z3::sat) {
          z3_verdict = "violated";
          break;
        }
        if (answer == z3::unknown) z3_verdict = "unknown";
      }
      } catch (const std::domain_error&) {
        z3_verdict = "unsupported";
      }
      const double s_z3 = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      t_cfcert += s_cfcert;
      t_z3 += s_z3;
      ++questions;
      const std::string ours = to_string(r.verdict);
      if (z3_verdict == "unknown" || z3_verdict == "unsupported") ++z3_undecided;
      if (ours == "inconclusive") ++cfcert_undecided;
      if (z3_verdict == ours) ++agree;
      else if (z3_verdict != "unknown" && z3_verdict != "unsupported" && ours != "inconclusive") ++disagree;
      std::printf("%-26s %-24s %-13s %10.4f %-13s %10.4f%s\n", std::filesystem::path(path).filename().c_str(),
                  principle_info(problem.principle).name, ours.c_str(), s_cfcert, z3_verdict.c_str(), s_z3,
                  z3_verdict != ours && z3_verdict != "unknown" && z3_verdict != "unsupported" && ours != "inconclusive"
                      ? "  DISAGREE"
                      : "");
      std::fflush(stdout);
    }
  }
  std::printf("\n%d questions: cfcert %.2f s in all (%d inconclusive), Z3 %.2f s in all (%d unknown or timed out); "
              "%d agree, %d disagree\n",
              questions, t_cfcert, cfcert_undecided, t_z3, z3_undecided, agree, disagree);
  return disagree == 0 ? 0 : 1;
}
