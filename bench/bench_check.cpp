// Certificates: for every certified one-step verdict of the bundled specs
// and every fundamental diagram, the time to find the proof, the time to
// check it, and its size in bytes per box.
//   cfcert_bench_check [SPECS_DIR] [TIME_LIMIT_S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cfcert/check/checker.hpp"
#include "cfcert/engine/diagram.hpp"
#include "cfcert/io/certificate.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::size_t cover_bytes(const Cover& c) { return cover_to_text(c).size(); }
std::size_t leaves(const Cover& c) {
  return static_cast<std::size_t>(std::count_if(c.begin(), c.end(), [](const CoverNode& n) { return n.kind != CoverNode::split; }));
}

struct Totals {
  double find = 0, check = 0;
  std::size_t boxes = 0, bytes = 0, proofs = 0;
  void print(const char* what) const {
    std::printf("%s: %zu proofs, %zu boxes, found in %.3f s, checked in %.3f s (%.1f%% of the search), "
                "%.1f bytes per box\n",
                what, proofs, boxes, find, check, find > 0 ? 100 * check / find : 0.0,
                boxes ? static_cast<double>(bytes) / static_cast<double>(boxes) : 0.0);
  }
};
}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : CFCERT_SPECS_DIR;
  CertifyBudget budget;
  budget.time_limit = argc > 2 ? std::atof(argv[2]) : 5;
  budget.record_cover = true;
  std::vector<std::string> specs;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json" && entry.path().filename().string().find("schema") == std::string::npos)
      specs.push_back(entry.path().string());
  std::sort(specs.begin(), specs.end());
  std::printf("%-26s %-24s %9s %9s %11s %11s %7s\n", "spec", "principle", "boxes", "bytes", "find s", "check s", "ratio");
  Totals one;
  for (const auto& path : specs) {
    const Spec spec = read_spec_file(path);
    for (const auto& p : certify_problems(spec)) {
      auto t0 = Clock::now();
      const CertifyResult r = certify(p, budget);
      const double find = since(t0);
      if (r.verdict != Verdict::certified) continue;
      check::QuestionProof proof{"one_step", {}};
      std::size_t boxes = 0, bytes = 0;
      for (const auto& o : r.obligations) {
        proof.obligations.push_back({o.name, *o.cover});
        boxes += leaves(*o.cover), bytes += cover_bytes(*o.cover);
      }
      t0 = Clock::now();
      const check::CheckOutcome c = check::check_question(p, proof);
      const double checked = since(t0);
      std::printf("%-26s %-24s %9zu %9zu %11.5f %11.5f %6.2f%s\n", std::filesystem::path(path).filename().c_str(),
                  principle_info(p.principle).name, boxes, bytes, find, checked, find > 0 ? checked / find : 0.0,
                  c.valid ? "" : "  REJECTED");
      one.find += find, one.check += checked, one.boxes += boxes, one.bytes += bytes, ++one.proofs;
    }
  }
  Totals fd;
  std::printf("\n%-26s %9s %9s %11s %11s %7s\n", "fundamental diagram", "boxes", "bytes", "find s", "check s", "ratio");
  for (const auto& info : model_table()) {
    const Spec spec = default_spec(info.name);
    const Rational e = single_step(spec);
    auto t0 = Clock::now();
    const DiagramResult r = fundamental_diagram(info.id, spec.parameters, e, Rational(200), 8, 200000, true);
    const double find = since(t0);
    if (!r.cover) continue;
    const check::DiagramClaim claim{info.id, spec.parameters, e, r.z_range, *r.cover};
    t0 = Clock::now();
    const check::CheckOutcome c = check::check_diagram(claim);
    const double checked = since(t0);
    const std::size_t boxes = leaves(r.cover->at_zero) + leaves(r.cover->at_mu) + leaves(r.cover->unique);
    const std::size_t bytes = cover_bytes(r.cover->at_zero) + cover_bytes(r.cover->at_mu) + cover_bytes(r.cover->unique);
    std::printf("%-26s %9zu %9zu %11.5f %11.5f %6.2f%s\n", info.name, boxes, bytes, find, checked,
                find > 0 ? checked / find : 0.0, c.valid ? "" : "  REJECTED");
    fd.find += find, fd.check += checked, fd.boxes += boxes, fd.bytes += bytes, ++fd.proofs;
  }
  std::printf("\n");
  one.print("one step");
  fd.print("fundamental diagrams");
}
