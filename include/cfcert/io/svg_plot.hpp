#pragma once
// Line plots as self-contained SVG (no scripts, no external fonts or
// styles), for reports and figures: axes with units, "nice" ticks, a grid,
// a legend below the plot area (never over the data), one
// <path class="series"> per line and one <g class="markers"> per set of
// marked points (data-label names each, in the legend's order).
//
// Layout, so that everything drawn can be read:
//  - reference lines (horizontal and vertical) are drawn first, curves over
//    them and marked points last; dashed curves before solid ones;
//  - the axes span every series that sets the range (data, reference
//    lines, markers), padded by 5% on each side, so nothing lies on the
//    frame; a near-constant axis is widened to a minimum span, and tick
//    labels carry the digits that tell adjacent ticks apart;
//  - lines are clipped to the frame segment by segment (a line that leaves
//    and comes back is two pieces), and thinned to the minimum and maximum
//    of each group of points so that spikes survive;
//  - marked points carry an SVG <title> (a tooltip with exact values).
//
// Edge cases: non-finite points are skipped; a series with no points draws
// nothing but keeps its legend entry; an empty range is widened to a unit
// around its value.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cfcert/io/xml.hpp"

namespace cfcert {

struct PlotSeries {
  enum class Kind {
    line,        // points joined
    markers,     // points drawn as symbols, not joined
    horizontal,  // a reference line y = at across the frame
    vertical,    // a reference line x = at across the frame
  };
  std::string label;
  std::vector<std::array<double, 2>> points;  // (x, y)
  std::string colour = "#1f77b4";
  bool dashed = false;  // reference lines and curves: bounds such as zeta or mu
  Kind kind = Kind::line;
  double at = 0;                      // horizontal, vertical: the line's value
  bool sets_range = true;             // false: drawn where the axes reach (clipped), not widening them
  std::vector<std::string> tooltips;  // markers: one <title> per point (optional)
  std::string symbol = "circle";      // markers: "circle", "diamond" or "cross"
};

struct Plot {
  std::string title, x_label, y_label;  // labels carry their units: "t (s)"
  std::vector<PlotSeries> series;
  std::optional<std::pair<double, double>> x_range, y_range;  // default: the extent of the series that set it
  // A near-constant axis is widened to at least this span (0: 1e-9 of its
  // magnitude), centred on its data.
  double min_x_span = 0, min_y_span = 0;
  int legend_rows = 0;  // at least this many legend rows (aligns plots side by side)
};

// Round tick values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// The labels of ticks with the given step: as many decimals (or significant
// digits, in scientific notation) as tell adjacent ticks apart, no more.
std::vector<std::string> tick_labels(const std::vector<double>& ticks);

// Reference lines across the frame.
PlotSeries horizontal_line(const std::string& label, double y, const std::string& colour);
PlotSeries vertical_line(const std::string& label, double x, const std::string& colour);
// A horizontal reference line at y (kept for callers that give its extent;
// it is drawn across the frame).
PlotSeries reference_line(const std::string& label, double y, double x0, double x1, const std::string& colour);

// The rows the legend of a plot takes at this width.
int legend_rows(const Plot& plot, int width = 480);

// The plot as an <svg> element (xmlns set, so it is also a file on its own),
// width x height in all, legend included.
std::string svg_plot(const Plot& plot, int width = 480, int height = 360);

// Clips the segment a-b to the rectangle [x0, x1] x [y0, y1] (Liang-Barsky):
// false when no part of it lies inside, else a and b moved to its ends.
bool clip_segment(std::array<double, 2>& a, std::array<double, 2>& b, double x0, double x1, double y0, double y1);

// Text wrapped into lines of at most `width` characters at spaces (a longer
// word stands on its own line).
std::vector<std::string> wrap_text(const std::string& text, std::size_t width);

}  // namespace cfcert
