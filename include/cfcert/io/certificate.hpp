#pragma once
// Certificate files (docs/certificate.md, specs/certificate.schema.json):
// what proves each certified verdict of a spec, every number exact, read
// back for `cfcert check`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfcert/check/checker.hpp"
#include "cfcert/io/certify_report.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert {

struct CertificateFile {
  std::string source;  // the certificate's file name
  std::string spec;    // the spec it was made from, as named when made
  std::vector<check::PrincipleClaim> claims;
  std::optional<check::DiagramClaim> diagram;  // a `cfcert diagram` certificate
};

// The certificate of a certify run: one entry per principle with a
// certified verdict (one step, for all time, or both) whose covers were
// recorded (CertifyBudget::record_cover); other verdicts are left out.
nlohmann::json certificate_to_json(const std::string& spec_name, const std::vector<CertifyProblem>& problems,
                                   const std::vector<CertifyResult>& results,
                                   const std::optional<InitialSet>& initial,
                                   const std::vector<AllTimeReport>& all_time);

// The certificate of a certified fundamental diagram (DiagramResult::cover).
nlohmann::json diagram_certificate_to_json(const std::string& spec_name, const check::DiagramClaim& claim);

// Reads a certificate. Throws InputError naming the file, the JSON path and
// what was expected.
CertificateFile read_certificate_file(const std::string& path);
CertificateFile parse_certificate(const ExactJson& doc);

// Where a certificate and a spec disagree on what is claimed (model,
// parameters, domain, leader, premises, initial set): the first
// difference, as "JSON path: what differs"; empty if they agree.
std::string certificate_drift(const CertificateFile& certificate, const Spec& spec);

// The first principle the spec selects that the certificate does not
// prove: for all time when the spec has an initial set, else one step
// ahead; empty if it proves them all.
std::string certificate_missing(const CertificateFile& certificate, const Spec& spec);

// Replaces the statement of every claim (problem, initial set; the
// diagram's model, parameters and step) by the spec's, so that the checker
// proves what the spec says, not the certificate's copy of it. Throws
// std::invalid_argument where the spec lacks a claimed principle or the
// initial set (certificate_drift reports these first).
void restate_from_spec(CertificateFile& certificate, const Spec& spec);

// The cover as text: splits "VAR:CUT", leaves one letter (i g b d u).
std::string cover_to_text(const Cover& cover);

}  // namespace cfcert
