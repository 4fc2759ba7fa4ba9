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

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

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

// Z3: violated as soon as one obligation is sat; certified if all unsat.
std::string z3_verdict_of(const CertifyProblem& problem, unsigned timeout_ms) {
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
      for (const auto& sc : side) solver.add(sc);
      for (const auto& [node, strict] : o.premises)
        solver.add(strict ? e[static_cast<std::size_t>(node)] > 0 : e[static_cast<std::size_t>(node)] >= 0);
      solver.add(e[static_cast<std::size_t>(o.margin)] < 0);
      const z3::check_result answer = solver.check();
      if (answer == z3::sat) return "violated";
      if (answer == z3::unknown) z3_verdict = "unknown";
    }
  } catch (const std::domain_error&) {
    return "unsupported";
  }
  return z3_verdict;
}

// Z3 4.8's timeout timer can deadlock inside Z3_solver_check (seen on
// idm-stop-grid.json). Z3 therefore runs in a child process that answers
// one question at a time on request (so that it never competes with
// cfcert for the cores) and times Z3 itself; a question that outlives its
// timeouts by far is killed and counted unknown, and a new child takes the
// next. The parent never runs Z3.
class Z3Worker {
 public:
  Z3Worker(const std::vector<CertifyProblem>& questions, unsigned timeout_ms) : questions_(questions), timeout_ms_(timeout_ms) {}
  ~Z3Worker() { stop(); }

  std::string ask(std::size_t k, double* seconds) {
    if (pid_ <= 0 && !start()) return "unknown";
    const double limit = static_cast<double>(symbolic_obligations(questions_[k]).size()) * timeout_ms_ / 1000.0 + 10;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t index = k;
    std::string line;
    bool answered = write(request_, &index, sizeof index) == static_cast<ssize_t>(sizeof index);
    while (answered && line.find('\n') == std::string::npos) {
      const double left = limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      pollfd p{answer_, POLLIN, 0};
      if (left <= 0 || poll(&p, 1, static_cast<int>(left * 1000) + 1) < 0) answered = false;
      else if (p.revents) {
        char buf[64];
        const ssize_t n = read(answer_, buf, sizeof buf);
        if (n <= 0) answered = false;
        else line.append(buf, static_cast<std::size_t>(n));
      }
    }
    char verdict[32] = {0};
    if (!answered || std::sscanf(line.c_str(), "%31s %lf", verdict, seconds) != 2) {
      *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      stop();  // hung (or gone): the next question gets a new child
      return "unknown";
    }
    return verdict;
  }

 private:
  bool start() {
    int req[2], ans[2];
    if (pipe(req) != 0) return false;
    if (pipe(ans) != 0) {
      close(req[0]), close(req[1]);
      return false;
    }
    pid_ = fork();
    if (pid_ == 0) {
      close(req[1]), close(ans[0]);
      std::uint64_t k = 0;
      while (read(req[0], &k, sizeof k) == static_cast<ssize_t>(sizeof k)) {
        const auto t = std::chrono::steady_clock::now();
        const std::string verdict = z3_verdict_of(questions_[k], timeout_ms_);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        char buf[64];
        const int n = std::snprintf(buf, sizeof buf, "%s %.6f\n", verdict.c_str(), s);
        if (n <= 0 || write(ans[1], buf, static_cast<std::size_t>(n)) < 0) break;
      }
      _exit(0);
    }
    close(req[0]), close(ans[1]);
    if (pid_ < 0) {
      close(req[1]), close(ans[0]);
      return false;
    }
    request_ = req[1], answer_ = ans[0];
    return true;
  }
  void stop() {
    if (pid_ <= 0) return;
    close(request_), close(answer_);
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

  const std::vector<CertifyProblem>& questions_;
  unsigned timeout_ms_;
  pid_t pid_ = -1;
  int request_ = -1, answer_ = -1;
};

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
  std::vector<CertifyProblem> asked;
  std::vector<std::string> question_spec;
  for (const auto& path : specs)
    for (const auto& problem : certify_problems(read_spec_file(path)))
      // An open end of the domain is no box Z3 is posed here (its window is).
      if (problem.principle != PrincipleId::well_defined && !problem.unbounded.any())
        asked.push_back(problem), question_spec.push_back(path);
  Z3Worker z3(asked, timeout_ms);
  for (std::size_t k = 0; k < asked.size(); ++k) {
    const CertifyProblem& problem = asked[k];
    const std::string& path = question_spec[k];
    const auto t0 = std::chrono::steady_clock::now();
    const CertifyResult r = certify(problem, budget);
    const double s_cfcert = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double s_z3 = 0;
    const std::string z3_verdict = z3.ask(k, &s_z3);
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
  std::printf("\n%d questions: cfcert %.2f s in all (%d inconclusive), Z3 %.2f s in all (%d unknown or timed out); "
              "%d agree, %d disagree\n",
              questions, t_cfcert, cfcert_undecided, t_z3, z3_undecided, agree, disagree);
  return disagree == 0 ? 0 : 1;
}
