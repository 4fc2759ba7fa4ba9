#pragma once
// Line plots as self-contained SVG (no scripts, no external fonts or
// styles), for reports and figures: axes with units, "nice" ticks, a grid,
// a legend, one <path class="series"> per series (data-label names it).
//
// Edge cases: non-finite points are skipped; a series with no points draws
// nothing but keeps its legend entry; an empty or zero-width range is widened
// to a unit around its value.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cfcert/io/xml.hpp"

namespace cfcert {

struct PlotSeries {
  std::string label;
  std::vector<std::array<double, 2>> points;  // (x, y)
  std::string colour = "#1f77b4";
  bool dashed = false;  // reference lines: bounds such as zeta or mu
};

struct Plot {
  std::string title, x_label, y_label;  // labels carry their units: "t (s)"
  std::vector<PlotSeries> series;
  std::optional<std::pair<double, double>> x_range, y_range;  // default: every series' extent
};

// Round tick values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// A horizontal reference line at y over [x0, x1].
PlotSeries reference_line(const std::string& label, double y, double x0, double x1, const std::string& colour);

// The plot as an <svg> element (xmlns set, so it is also a file on its own).
std::string svg_plot(const Plot& plot, int width = 480, int height = 320);

}  // namespace cfcert
