#pragma once
// Output formats of `cfcert simulate` (docs/simulate.md): the CSV trace,
// the JSON report and the one-line summary.
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert {

// CSV: a header, then one line per TraceRow. Double runs write
// t,v,z,v_leader,a,phase; enclosure runs write lower and upper columns
// (v_lo,v_hi,...). The final state has empty a and phase; a state where
// the model is undefined has phase "undefined".
class CsvTraceWriter {
 public:
  // parameters: where a custom model's phase names come from.
  CsvTraceWriter(std::ostream& out, bool enclosures, const ParameterSet* parameters = nullptr);
  void write(const TraceRow& row);

 private:
  std::ostream& out_;
  bool enclosures_;
  const ParameterSet* parameters_;
};

// {"tool", "command", "arithmetic", "spec", "status", "summary"}.
nlohmann::json simulation_report(const Spec& spec, const SimulationSetup& setup, Arithmetic arithmetic,
                                 const SimulationSummary& summary);

// The summary's figures under their stable snake_case names.
nlohmann::json summary_to_json(const SimulationSummary& summary);

// One human line: "peak_speed=30 m/s min_spacing=7.0 m ...".
std::string summary_line(const SimulationSummary& summary);

// The shortest text that reads back as the same double, in plain notation
// for 1e-5 <= |x| < 1e15.
std::string format_double(double x);

}  // namespace cfcert
