#pragma once
// Reports for review (docs/report.md): the six-panel figures of a trace,
// the phase diagram of a model in the (v, z) plane, and the self-contained
// HTML report (with its Markdown summary and trace CSVs) of a certify run.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/certify_report.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert {

// A trace as plotted: representative values (midpoints of enclosures).
struct TracePoint {
  double t, v, z, a;  // s, m/s, m, m/s^2 (a: chosen at t; 0 on the last row)
};
struct TraceData {
  std::vector<TracePoint> points;
  std::string csv;  // the trace as `cfcert simulate --csv` writes it (enclosures)
  SimulationSummary summary;
  Arithmetic arithmetic = Arithmetic::double_precision;  // of the enclosure kept
  // False when no arithmetic kept the enclosure narrow: points and csv are
  // then empty and note says what was tried (the report says so instead of
  // plotting midpoints of wide enclosures).
  bool narrow = true;
  std::string note;
};

struct TraceOptions {
  double max_width = 1e-3;            // widest enclosure of v (m/s) or z (m) accepted
  std::uint64_t exact_steps = 20000;  // exact rationals are tried up to this many steps
};
// Runs the setup keeping every step: in interval arithmetic, else by
// Lohner's QR method, else (at most exact_steps steps) in exact rationals,
// accepting the first whose enclosures stay within max_width and that
// runs to its end or to a state where the model is certainly undefined
// (else the first that stays narrow).
TraceData trace_data(const SimulationSetup& setup, const TraceOptions& options = {});

// A point marked on every panel where it lies (a violation, the first
// z < 0), with exact values in its tooltip.
struct PanelMark {
  std::string label;                  // legend entry
  double t = 0, v = 0, z = 0, a = 0;  // s, m/s, m, m/s^2 (a: NaN when there is none)
  std::string detail;                 // the tooltip: exact values
  std::string colour = "#d62728";
  std::string symbol = "circle";
};
// The first state of a trace with z < 0 (a collision), if any.
std::optional<PanelMark> collision_mark(const TraceData& trace);

// The paper's six panels: speed vs time, speed vs spacing, acceleration vs
// time, acceleration vs spacing, the (v, z) phase plane, and a zoom on the
// last tenth of the trace; with zeta, zeta', mu, -beta and zeta + B(v)
// drawn in, the marks and the first z < 0 marked. An HTML fragment: a <div
// class="panels"> of six <svg>, or a <p class="no-plot"> when the trace is
// not narrow.
std::string six_panels(const TraceData& trace, const ParameterSet& p, const std::string& title,
                       const std::vector<PanelMark>& marks = {});
// The same as one SVG figure (two columns, three rows, the title wrapped).
std::string six_panel_figure_svg(const TraceData& trace, const ParameterSet& p, const std::string& title,
                                 const std::vector<PanelMark>& marks = {});

struct PhaseDiagramOptions {
  Rational e{1, 1000};
  double v_max = 30, z_max = 120;    // m/s, m
  unsigned columns = 90, rows = 72;  // cells
  std::vector<TraceData> traces;     // overlaid
  // When set, the cells where it holds are shaded as "the invariant set"
  // (v, z in m/s, m) instead of colouring the phases.
  std::function<bool(double v, double z)> region;
  std::string region_label;
};
// The phase diagram behind a stationary leader: each cell coloured by the
// branch of the update active at its centre (<rect class="cell"
// data-v data-z data-phase>), z < zeta grey and z < zeta' black, the
// vector field (dv/dt, dz/dt) = (a, -v), a legend and the traces.
std::string phase_diagram_svg(ModelId model, const ParameterSet& p, const PhaseDiagramOptions& options,
                              const std::string& title);

// The cells of a grid invariant W over its region (<svg
// class="grid-invariant">), rasterised so its size is bounded, with the
// initial set drawn over it (a box outlined, an equilibrium line, or a
// lead-in's start and end) and a legend.
struct GridPicture {
  std::optional<InitialSet> initial;         // drawn when a box or an equilibrium line
  const ParameterSet* parameters = nullptr;  // for an equilibrium line
  std::optional<LeadIn> lead_in;             // the trace into W: its last state is marked
};
std::string grid_invariant_svg(const GridResult& grid, const std::string& title, const GridPicture& extra = {});

// Writes DIR/index.html (self-contained), DIR/report.md and DIR/*.csv for a
// certify run. Everything is written into a fresh directory beside DIR and
// renamed into place, so a failure never leaves half a report. Throws
// IoError.
// How the run was asked for: the spec (or "--model NAME") and every option
// that changes what is computed, as given (--set, --principle, budgets);
// output options left out. Without it the report infers the options from
// how the spec differs from its file.
struct ReportInvocation {
  bool given = false;
  std::string source;                // the spec path, or "--model NAME"
  std::vector<std::string> options;  // shell words
};
void write_html_report(const std::string& dir, const Spec& spec, const std::vector<CertifyProblem>& problems,
                       const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time,
                       const ReportInvocation& invocation = {});

// SHA-256 of a file's bytes, in hex (OpenSSL). Throws IoError.
std::string file_sha256(const std::string& path);
// Writes the files (name, contents) into the directory `dir`, whole or not
// at all: a fresh directory beside it swapped into place, an earlier report
// replaced, anything else refused (IoError).
void write_report_directory(const std::string& dir, std::vector<std::pair<std::string, std::string>> files);
// The paving of `cfcert region` as a report: index.html with the map, the
// changes of verdict and each violated region's counterexample.
struct PrincipleRegions;
void write_region_report(const std::string& dir, const Spec& spec, const std::vector<PrincipleRegions>& principles);
// `cfcert audit --report DIR` (docs/sumo.md): index.html with the
// principles' table and, per violated principle, the six panels of its
// worst pair's recorded trajectory with the worst step marked; audit.json.
struct AuditFigure {
  PrincipleId principle;
  std::string follower, leader;
  TraceData trace;      // the follower's recorded trajectory behind that leader
  PanelMark worst;      // the worst violation
};
void write_audit_report(const std::string& dir, const std::string& recording, const std::string& parameters_from,
                        const ParameterSet& parameters, const std::vector<std::pair<PrincipleId, std::string>>& verdicts,
                        const std::vector<AuditFigure>& figures, const std::string& json_report);

// SHA-256 of a string's bytes, in hex.
std::string text_sha256(const std::string& text);

}  // namespace cfcert
