#pragma once
// Reports for review (docs/report.md): the six-panel figures of a trace,
// the phase diagram of a model in the (v, z) plane, and the self-contained
// HTML report (with its Markdown summary and trace CSVs) of a certify run.
#include <functional>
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
};
// Runs the setup in interval arithmetic, keeping every step.
TraceData trace_data(const SimulationSetup& setup);

// The paper's six panels: speed vs time, speed vs spacing, acceleration vs
// time, acceleration vs spacing, the (v, z) phase plane, and a zoom on the
// last tenth of the trace; with zeta, zeta', mu, -beta and zeta + B(v)
// drawn in. An HTML fragment: a <div class="panels"> of six <svg>.
std::string six_panels(const TraceData& trace, const ParameterSet& p, const std::string& title);
// The same as one SVG figure (two columns, three rows, a title).
std::string six_panel_figure_svg(const TraceData& trace, const ParameterSet& p, const std::string& title);

struct PhaseDiagramOptions {
  Rational e{1, 1000};
  double v_max = 30, z_max = 120;  // m/s, m
  unsigned columns = 90, rows = 72;  // cells
  std::vector<TraceData> traces;   // overlaid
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
// class="grid-invariant">), rasterised so its size is bounded.
std::string grid_invariant_svg(const GridResult& grid, const std::string& title);

// Writes DIR/index.html (self-contained), DIR/report.md and DIR/*.csv for a
// certify run. Everything is written into a fresh directory beside DIR and
// renamed into place, so a failure never leaves half a report. Throws
// IoError.
void write_html_report(const std::string& dir, const Spec& spec, const std::vector<CertifyProblem>& problems,
                       const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time);

// SHA-256 of a file's bytes, in hex (OpenSSL). Throws IoError.
std::string file_sha256(const std::string& path);

}  // namespace cfcert
