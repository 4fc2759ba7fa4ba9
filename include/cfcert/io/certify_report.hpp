#pragma once
// Output formats of `cfcert certify` and input of `cfcert replay`
// (docs/certify.md, specs/certify-report.schema.json): the verdict table,
// the JSON report and self-contained counterexamples.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/replay.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert {

// An exact value: {"exact": "p/q", "decimal": "..."} for a point, or
// {"lower": ..., "upper": ..., "decimal": ...} for an enclosure.
nlohmann::json value_to_json(const RationalInterval& x);

// A leader class as {"type": ..., "decel" | "max_speed", ...}, and back
// (throws InputError naming the file and JSON path).
nlohmann::json leader_to_json(const LeaderAssumption& l);
LeaderAssumption leader_from_json(const ExactJson& doc, const nlohmann::json& node, const std::string& path);

// Everything needed to replay a violation without the spec.
nlohmann::json counterexample_to_json(const CertifyProblem& problem, const Counterexample& cx);

// A for-all-time verdict with the figures of its trace, if any.
// The figures a report shows of a trace (its metrics, its plots) come from
// an enclosure no wider than this in speed (m/s) and spacing (m): a sound
// but blown-up box reads as nonsense ("min speed -44.8 m/s" for -0.009375).
inline constexpr double figure_enclosure_width = 1e-3;
// Exact rationals are tried for a trace's figures up to this many steps.
inline constexpr std::uint64_t figure_exact_steps = 20000;

struct AllTimeReport {
  AllTimeResult result;
  // Of the violating trace, run on; only from an enclosure no wider than
  // figure_enclosure_width (boxes, QR, then exact rationals); none when
  // every arithmetic was wider, and metrics_note says why.
  std::optional<SimulationSummary> metrics;
  std::string metrics_note;
  std::string trace_csv;                     // where its trace was written ("" if not)
};

// The full report: tool, spec as read, budget, overall verdict and exit
// code, and one entry per principle with its "one_step" result and, when
// the spec has an initial set, its "all_time" result.
nlohmann::json certify_report(const Spec& spec, const CertifyBudget& budget,
                              const std::vector<CertifyProblem>& problems,
                              const std::vector<CertifyResult>& results,
                              const std::vector<AllTimeReport>& all_time = {});

// Overall verdict: violated if any, else inconclusive if any, else certified
// (over the one-step and the for-all-time verdicts).
Verdict overall_verdict(const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time = {});

// The for-all-time table: principle, verdict, method, and the violation or
// the invariant in one line.
std::string all_time_table(const std::vector<CertifyProblem>& problems, const std::vector<AllTimeReport>& all_time);

// The detail column of the tables: the counterexample, the smallest
// unresolved box, or what the verdict covers; for all time, the violation,
// the invariant, or the last thing tried.
std::string one_step_detail(const CertifyProblem& problem, const CertifyResult& result);
std::string all_time_detail(const AllTimeReport& report);
// A principle's "all_time" entry of the report.
nlohmann::json all_time_json(const CertifyProblem& problem, const AllTimeReport& report);

// The verdict table (one line per principle, counterexample in one line).
std::string verdict_table(const std::vector<CertifyProblem>& problems, const std::vector<CertifyResult>& results);

// "v = 0 m/s, z = 7 m, e = 1/1000 s: z(t+e) >= zeta fails: 6.97 < 7"
// A failed "left <= right" as the true statement "left L > right R (margin M)";
// the margin is the slack, negative where violated ("" leaves it out).
std::string negated_relation(const std::string& relation);
// The slack of "lhs relation rhs" on enclosures (>= 0 where it holds), in
// doubles: for display, not for deciding.
Bounds trace_margin(const Bounds& lhs, const std::string& relation, const Bounds& rhs);
std::string violated_sides(const std::string& left, const std::string& relation, const std::string& right,
                           const std::string& margin);

std::string counterexample_line(const CertifyProblem& problem, const Counterexample& cx);

// A counterexample to replay, as read back from a file.
// What a counterexample or violation says of itself besides its inputs:
// replay recomputes each and confirms only when every one agrees.
struct ReplayClaims {
  std::optional<std::string> formula, relation, obligation;
  std::optional<bool> defined;
  // values: lhs, rhs, margin, v_next, z_next (exact points or enclosures)
  std::vector<std::pair<std::string, RationalInterval>> values;
  // decimals that must be the nearest double of their exact value
  std::vector<std::pair<std::string, std::pair<double, RationalInterval>>> decimals;
  // For all time: the violation object's own step, sides and start.
  std::optional<std::uint64_t> step;
  std::optional<Bounds> lhs, rhs;
  std::optional<Rational> v0, z0, time;
  // Over a parameter range: the values the trace ran at (parameter_point).
  std::vector<std::pair<ParameterId, Rational>> parameter_point;
};

struct ReplayCase {
  std::string where;  // JSON path of the counterexample in its file
  CertifyProblem problem;
  std::string obligation;
  Point point;
  std::optional<TraceReplay> trace;  // instead: a for-all-time trace's violation
  ReplayClaims claims;
};
// Reads a certify report (every counterexample in it) or one
// counterexample object. Throws InputError naming the file and JSON path.
std::vector<ReplayCase> read_replay_file(const std::string& path);

}  // namespace cfcert
