#pragma once
// Test helpers: a spec's verdicts with their covers, and its certificate
// written and read back as `cfcert certify --certificate` and `cfcert
// check` do.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cfcert/engine/all_time.hpp"
#include "cfcert/io/certificate.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert::certificates {
inline std::string spec_path(const char* name) { return std::string(CFCERT_SPECS_DIR) + "/" + name; }

struct Made {
  Spec spec;
  std::vector<CertifyProblem> problems;
  std::vector<CertifyResult> results;
  std::vector<AllTimeReport> all_time;
  CertificateFile certificate;
};

inline CertificateFile round_trip(const nlohmann::json& j, const std::string& stem) {
  const auto path = std::filesystem::temp_directory_path() / ("cfcert-" + stem + "-certificate.json");
  std::ofstream(path) << j.dump(1);
  CertificateFile c = read_certificate_file(path.string());
  std::filesystem::remove(path);
  return c;
}

inline Made make(const Spec& spec, const std::string& stem) {
  Made m{spec, certify_problems(spec), {}, {}, {}};
  CertifyBudget budget;
  budget.record_cover = true;
  budget.threads = 1;
  for (const auto& p : m.problems) m.results.push_back(certify(p, budget));
  if (spec.initial)
    for (const auto& p : m.problems) {
      AllTimeReport a;
      a.result = certify_all_time(p, *spec.initial, spec.leader, {}, budget);
      m.all_time.push_back(std::move(a));
    }
  m.certificate = round_trip(certificate_to_json(stem, m.problems, m.results, spec.initial, m.all_time), stem);
  return m;
}
inline Made make(const char* name) { return make(read_spec_file(spec_path(name)), name); }

}  // namespace cfcert::certificates
