#include "cfcert/io/html_report.hpp"

#include "cfcert/engine/audit.hpp"
#include "cfcert/io/region_report.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <deque>
#include <sstream>

#include "cfcert/io/atomic_file.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/readable.hpp"
#include "cfcert/io/simulation_report.hpp"
#include "cfcert/io/svg_plot.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

namespace {

constexpr const char* blue = "#1f77b4";
constexpr const char* red = "#d62728";
constexpr const char* green = "#2ca02c";
constexpr const char* grey = "#7f7f7f";
constexpr const char* black = "#111111";
constexpr const char* orange = "#ff7f0e";
constexpr const char* magenta = "#c2185b";

double d(const Rational& q) { return to_nearest_double(q); }

PlotSeries make_series(const std::string& label, const std::string& colour, bool dashed,
                       std::vector<std::array<double, 2>> points = {}) {
  PlotSeries s;
  s.label = label, s.colour = colour, s.dashed = dashed, s.points = std::move(points);
  return s;
}

// Text for the page: valid UTF-8 (xml_escape makes it so), escaped.
std::string esc(const std::string& s) { return xml_escape(s); }

std::pair<double, double> extent(const std::vector<TracePoint>& pts, double TracePoint::*field,
                                 bool drop_last = false) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (drop_last && i + 1 == pts.size()) break;
    const double x = pts[i].*field;
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  if (!(lo <= hi)) return {0, 1};
  return {lo, hi};
}

// zeta + B(v) = zeta + v tau' + v^2/(2 beta) as (x = spacing, y = speed) or
// swapped; drawn where the axes reach, not widening them.
PlotSeries braking_curve(const ParameterSet& p, double v_max, bool spacing_on_x) {
  PlotSeries s = make_series("zeta + B(v)", orange, true);
  s.sets_range = false;
  const double zeta = d(p[ParameterId::zeta]), tr = d(p[ParameterId::tau_reaction]), beta = d(p[ParameterId::beta]);
  for (int i = 0; i <= 120; ++i) {
    const double v = v_max * i / 120.0, z = zeta + v * tr + v * v / (2 * beta);
    s.points.push_back(spacing_on_x ? std::array<double, 2>{z, v} : std::array<double, 2>{v, z});
  }
  return s;
}

PlotSeries series_of(const std::vector<TracePoint>& pts, double TracePoint::*x, double TracePoint::*y,
                     const std::string& label, bool drop_last = false) {
  PlotSeries s = make_series(label, blue, false);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (drop_last && i + 1 == pts.size()) break;  // the last row has no acceleration
    s.points.push_back({pts[i].*x, pts[i].*y});
  }
  return s;
}

// A mark as a series of one point on the panel (x, y) = (m.*x, m.*y).
std::optional<PlotSeries> mark_series(const PanelMark& m, double PanelMark::*x, double PanelMark::*y) {
  if (!std::isfinite(m.*x) || !std::isfinite(m.*y)) return std::nullopt;
  PlotSeries s = make_series(m.label, m.colour, false, {{m.*x, m.*y}});
  s.kind = PlotSeries::Kind::markers;
  s.symbol = m.symbol;
  s.tooltips = {m.label + ": " + m.detail};
  return s;
}

std::string widths_text(const SimulationSummary& s) {
  return "v " + readable(s.max_width_speed, 3) + " m/s, z " + readable(s.max_width_spacing, 3) + " m wide";
}

}  // namespace

TraceData trace_data(const SimulationSetup& setup, const TraceOptions& options) {
  // Boxes first; the QR method when they grow (a spiral into the stop) or
  // the model becomes only possibly defined; exact rationals for short runs.
  const Rational steps_q = setup.duration / setup.dt;
  const double steps = d(steps_q);
  std::optional<TraceData> fallback;  // the first narrow one that stopped early
  std::string tried;
  auto add = [&](const std::string& what) { tried += (tried.empty() ? "" : "; ") + what; };
  SimulationSummary last;
  for (Arithmetic arithmetic : {Arithmetic::interval, Arithmetic::qr, Arithmetic::exact}) {
    if (arithmetic == Arithmetic::qr && !setup.dawdle_changes.empty()) {
      add("QR not tried (it takes one dawdling value, the run has a sequence)");
      continue;
    }
    if (arithmetic == Arithmetic::exact && steps > static_cast<double>(options.exact_steps)) {
      add("exact rationals not tried (" + readable(steps, 9) + " steps, more than " +
          std::to_string(options.exact_steps) + ")");
      continue;
    }
    TraceData out;
    std::ostringstream csv;
    CsvTraceWriter writer(csv, true, &setup.parameters);
    SimulationCallbacks callbacks;
    callbacks.row = [&](const TraceRow& r) {
      writer.write(r);
      out.points.push_back({r.t, r.v.mid(), r.z.mid(), r.final_row ? 0.0 : r.a.mid()});
    };
    out.summary = simulate(setup, arithmetic, callbacks);
    out.csv = csv.str();
    out.arithmetic = arithmetic;
    last = out.summary;
    const double width = std::max(out.summary.max_width_speed, out.summary.max_width_spacing);
    const bool narrow = width <= options.max_width;  // false for NaN
    const bool whole = out.summary.completed || out.summary.undefined_certain;
    if (narrow && whole) return out;
    const std::string name = arithmetic == Arithmetic::interval ? "intervals"
                             : arithmetic == Arithmetic::qr     ? "QR"
                                                                : "exact rationals";
    if (!narrow)
      add(name + ": enclosures " + widths_text(out.summary) +
          (out.summary.wide_time ? " (wider than 1e-6 from t = " + readable(*out.summary.wide_time) + " s)" : ""));
    else
      add(name + ": possibly undefined at t = " + readable(out.summary.undefined_time) + " s");
    if (narrow && !fallback) fallback = std::move(out);
  }
  if (fallback) {
    fallback->note = tried;
    return *fallback;
  }
  TraceData none;
  none.narrow = false;
  none.summary = last;
  none.note = "no arithmetic kept the enclosure within " + readable(options.max_width) + " (m/s and m): " + tried;
  return none;
}

std::optional<PanelMark> collision_mark(const TraceData& trace) {
  for (std::size_t i = 0; i < trace.points.size(); ++i) {
    const TracePoint& q = trace.points[i];
    if (q.z < 0) {
      PanelMark m{"first z < 0", q.t, q.v, q.z, i + 1 == trace.points.size() ? NAN : q.a, "", black, "diamond"};
      m.detail = "row " + std::to_string(i) + ", t = " + readable(q.t) + " s, v = " + readable(q.v) +
                 " m/s, z = " + readable(q.z) + " m (midpoints of the enclosure)";
      return m;
    }
  }
  return std::nullopt;
}

namespace {

std::vector<std::string> panel_svgs(const TraceData& trace, const ParameterSet& p, std::vector<PanelMark> marks) {
  constexpr int width = 480, height = 360;
  const auto& pts = trace.points;
  if (const auto c = collision_mark(trace))
    if (std::none_of(marks.begin(), marks.end(), [&](const PanelMark& m) { return m.label == c->label; }))
      marks.push_back(*c);
  const double zeta = d(p[ParameterId::zeta]), zeta_min = d(p[ParameterId::zeta_min]), mu = d(p[ParameterId::mu]);
  const double alpha = d(p[ParameterId::alpha]), beta = d(p[ParameterId::beta]);
  const auto [t0, t1] = extent(pts, &TracePoint::t);
  const auto [v0, v1] = extent(pts, &TracePoint::v);
  const auto [z0, z1] = extent(pts, &TracePoint::z);
  const auto [a0, a1] = extent(pts, &TracePoint::a, true);
  // A near-constant axis spans at least 1e-4 of the trace's scale on it.
  const double tspan = 1e-4 * std::max({std::fabs(t0), std::fabs(t1), 1e-3});
  const double vspan = 1e-4 * std::max({std::fabs(v0), std::fabs(v1), mu});
  const double zspan = 1e-4 * std::max({std::fabs(z0), std::fabs(z1), zeta});
  const double aspan = 1e-4 * std::max({std::fabs(a0), std::fabs(a1), alpha, beta});
  const double v_curve = std::max(v1, 0.0);
  auto with_marks = [&](Plot& pl, double PanelMark::*x, double PanelMark::*y, bool tail_only, double from) {
    for (const auto& m : marks) {
      if (tail_only && m.t < from) continue;
      if (auto s = mark_series(m, x, y)) pl.series.push_back(*s);
    }
  };
  std::vector<Plot> plots;
  {
    Plot pl{"(a) speed vs time", "t (s)", "v (m/s)", {series_of(pts, &TracePoint::t, &TracePoint::v, "v(t)")}, {}, {}};
    pl.series.push_back(horizontal_line("mu", mu, red));
    pl.series.push_back(horizontal_line("v = 0", 0, grey));
    pl.min_x_span = tspan, pl.min_y_span = vspan;
    with_marks(pl, &PanelMark::t, &PanelMark::v, false, 0);
    plots.push_back(pl);
  }
  {
    Plot pl{
        "(b) speed vs spacing", "z (m)", "v (m/s)", {series_of(pts, &TracePoint::z, &TracePoint::v, "v(z)")}, {}, {}};
    pl.series.push_back(vertical_line("zeta", zeta, grey));
    pl.series.push_back(vertical_line("zeta'", zeta_min, black));
    pl.series.push_back(horizontal_line("mu", mu, red));
    pl.series.push_back(braking_curve(p, v_curve, true));
    pl.min_x_span = zspan, pl.min_y_span = vspan;
    with_marks(pl, &PanelMark::z, &PanelMark::v, false, 0);
    plots.push_back(pl);
  }
  {
    Plot pl{"(c) acceleration vs time",
            "t (s)",
            "a (m/s^2)",
            {series_of(pts, &TracePoint::t, &TracePoint::a, "a(t)", true)},
            {},
            {}};
    pl.series.push_back(horizontal_line("-beta", -beta, red));
    pl.series.push_back(horizontal_line("alpha", alpha, green));
    pl.min_x_span = tspan, pl.min_y_span = aspan;
    with_marks(pl, &PanelMark::t, &PanelMark::a, false, 0);
    plots.push_back(pl);
  }
  {
    Plot pl{"(d) acceleration vs spacing",
            "z (m)",
            "a (m/s^2)",
            {series_of(pts, &TracePoint::z, &TracePoint::a, "a(z)", true)},
            {},
            {}};
    pl.series.push_back(horizontal_line("-beta", -beta, red));
    pl.series.push_back(horizontal_line("alpha", alpha, green));
    pl.series.push_back(vertical_line("zeta", zeta, grey));
    pl.min_x_span = zspan, pl.min_y_span = aspan;
    with_marks(pl, &PanelMark::z, &PanelMark::a, false, 0);
    plots.push_back(pl);
  }
  {
    Plot pl{"(e) phase plane", "v (m/s)", "z (m)", {series_of(pts, &TracePoint::v, &TracePoint::z, "(v, z)")}, {}, {}};
    pl.series.push_back(horizontal_line("zeta", zeta, grey));
    pl.series.push_back(horizontal_line("zeta'", zeta_min, black));
    pl.series.push_back(braking_curve(p, std::max(v_curve, mu), false));
    if (!pts.empty()) {
      PlotSeries start = make_series("start", green, false, {{pts.front().v, pts.front().z}});
      start.kind = PlotSeries::Kind::markers;
      start.tooltips = {"start: t = " + readable(pts.front().t) + " s, v = " + readable(pts.front().v) +
                        " m/s, z = " + readable(pts.front().z) + " m"};
      pl.series.push_back(start);
    }
    pl.min_x_span = vspan, pl.min_y_span = zspan;
    with_marks(pl, &PanelMark::v, &PanelMark::z, false, 0);
    plots.push_back(pl);
  }
  {
    // The end: the last tenth of the time, where violations happen.
    const double from = t1 - 0.1 * (t1 - t0);
    std::vector<TracePoint> tail;
    for (const auto& q : pts)
      if (q.t >= from) tail.push_back(q);
    Plot pl{"(f) the end, speed vs spacing",
            "z (m)",
            "v (m/s)",
            {series_of(tail, &TracePoint::z, &TracePoint::v, "v(z), last tenth")},
            {},
            {}};
    const auto [tz0, tz1] = extent(tail, &TracePoint::z);
    const auto [tv0, tv1] = extent(tail, &TracePoint::v);
    // Bounds near the data only, so that the zoom stays a zoom.
    const double zs = std::max(tz1 - tz0, zspan), vs = std::max(tv1 - tv0, vspan);
    if (zeta >= tz0 - zs && zeta <= tz1 + zs) pl.series.push_back(vertical_line("zeta", zeta, grey));
    if (zeta_min >= tz0 - zs && zeta_min <= tz1 + zs) pl.series.push_back(vertical_line("zeta'", zeta_min, black));
    if (0 >= tv0 - vs && 0 <= tv1 + vs) pl.series.push_back(horizontal_line("v = 0", 0, grey));
    if (!tail.empty()) {
      // The last state: visible even when the end is a standstill (a point).
      PlotSeries end = make_series("end", blue, false, {{tail.back().z, tail.back().v}});
      end.kind = PlotSeries::Kind::markers;
      end.symbol = "cross";
      end.tooltips = {"end: t = " + readable(tail.back().t) + " s, v = " + readable(tail.back().v) +
                      " m/s, z = " + readable(tail.back().z) + " m"};
      pl.series.push_back(end);
    }
    pl.min_x_span = zspan, pl.min_y_span = vspan;
    with_marks(pl, &PanelMark::z, &PanelMark::v, true, from);
    plots.push_back(pl);
  }
  // One legend height for all six, so that the frames line up.
  int rows = 0;
  for (const auto& pl : plots) rows = std::max(rows, legend_rows(pl, width));
  std::vector<std::string> o;
  for (auto& pl : plots) {
    pl.legend_rows = rows;
    o.push_back(svg_plot(pl, width, height));
  }
  return o;
}

}  // namespace

std::string six_panels(const TraceData& trace, const ParameterSet& p, const std::string& title,
                       const std::vector<PanelMark>& marks) {
  if (!trace.narrow)
    return "<p class=\"no-plot\">The trace is not plotted: " + esc(trace.note) +
           ". Its midpoints would not show the exact trajectory; the facts above come from the rigorous "
           "computation, not from a plot.</p>\n";
  std::string out = "<div class=\"panels\" title=\"" + esc(title) + "\">\n";
  for (const auto& svg : panel_svgs(trace, p, marks)) out += svg;
  return out + "</div>\n";
}

std::string six_panel_figure_svg(const TraceData& trace, const ParameterSet& p, const std::string& title,
                                 const std::vector<PanelMark>& marks) {
  const int w = 480, h = 360;
  const auto lines = wrap_text(valid_utf8(title), 100);
  const int top = 16 + 20 * static_cast<int>(lines.size());
  std::ostringstream o;
  const int height = trace.narrow ? top + 3 * h : top + 40;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\" viewBox=\"0 0 " << 2 * w << " " << height
    << "\" width=\"" << 2 * w << "\" height=\"" << height << "\" font-family=\"sans-serif\">\n<title>" << esc(title)
    << "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (std::size_t i = 0; i < lines.size(); ++i)
    o << "<text class=\"figure-title\" x=\"" << w << "\" y=\"" << 24 + 20 * static_cast<int>(i)
      << "\" text-anchor=\"middle\" font-size=\"16\">" << xml_escape(lines[i]) << "</text>\n";
  if (!trace.narrow) {
    o << "<text class=\"no-plot\" x=\"" << w << "\" y=\"" << top + 20 << "\" text-anchor=\"middle\" font-size=\"13\">"
      << esc("Not plotted: " + trace.note) << "</text>\n</svg>\n";
    return o.str();
  }
  const auto panels = panel_svgs(trace, p, marks);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    // Each panel is an <svg> of its own: placed by x and y on the grid.
    std::string svg = panels[i];
    const std::string at = "<svg x=\"" + std::to_string(static_cast<int>(i % 2) * w) + "\" y=\"" +
                           std::to_string(top + static_cast<int>(i / 2) * h) + "\" ";
    svg.replace(0, 5, at);
    o << svg;
  }
  o << "</svg>\n";
  return o.str();
}

namespace {
// The ticks, title and axis labels of a (v, z) picture, closing the <g
// class="ticks"> the caller opened: range {v0, v1, z0, z1} drawn in the
// plot area {left, top, width, height}.
void plane_axes(std::ostream& o, std::array<double, 4> range, std::array<double, 4> area, double height,
                const std::vector<std::string>& title_lines, double width) {
  // Plain variables, not structured bindings: the lambdas below capture them.
  const double v0 = range[0], v1 = range[1], z0 = range[2], z1 = range[3];
  const double left = area[0], top = area[1], pw = area[2], ph = area[3];
  auto sx = [&](double v) { return left + (v - v0) / (v1 - v0) * pw; };
  auto sy = [&](double z) { return top + (z1 - z) / (z1 - z0) * ph; };
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", x);
    return std::string(b);
  };
  const auto vt = nice_ticks(v0, v1), zt = nice_ticks(z0, z1);
  const auto vl = tick_labels(vt), zl = tick_labels(zt);
  for (std::size_t i = 0; i < vt.size(); ++i)
    o << "<line x1=\"" << num(sx(vt[i])) << "\" y1=\"" << num(top + ph) << "\" x2=\"" << num(sx(vt[i])) << "\" y2=\""
      << num(top + ph + 4) << "\" stroke=\"#333333\"/><text class=\"tick x\" x=\"" << num(sx(vt[i])) << "\" y=\""
      << num(top + ph + 16) << "\" text-anchor=\"middle\">" << vl[i] << "</text>\n";
  for (std::size_t i = 0; i < zt.size(); ++i)
    o << "<line x1=\"" << num(left - 4) << "\" y1=\"" << num(sy(zt[i])) << "\" x2=\"" << num(left) << "\" y2=\""
      << num(sy(zt[i])) << "\" stroke=\"#333333\"/><text class=\"tick y\" x=\"" << num(left - 6) << "\" y=\""
      << num(sy(zt[i]) + 4) << "\" text-anchor=\"end\">" << zl[i] << "</text>\n";
  o << "</g>\n";
  for (std::size_t i = 0; i < title_lines.size(); ++i)
    o << "<text class=\"title\" x=\"" << num(width / 2) << "\" y=\"" << num(20 + 16.0 * static_cast<double>(i))
      << "\" text-anchor=\"middle\" font-size=\"13\">" << xml_escape(title_lines[i]) << "</text>\n";
  o << "<text class=\"label x\" x=\"" << num(left + pw / 2) << "\" y=\"" << num(height - 10.0)
    << "\" text-anchor=\"middle\">v (m/s)</text>\n<text class=\"label y\" transform=\"translate(16,"
    << num(top + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n";
}

// A title in lines that fit a picture `width` pixels wide (13 px text).
std::vector<std::string> title_lines(const std::string& title, int width) {
  return wrap_text(valid_utf8(title), static_cast<std::size_t>(std::max(30, (width - 24) / 7)));
}
}  // namespace

std::string phase_diagram_svg(ModelId model, const ParameterSet& ps, const PhaseDiagramOptions& opt,
                              const std::string& title) {
  const Params<double> p = lift_params<double>(ps);
  const double e = d(opt.e), zeta = d(ps[ParameterId::zeta]), zeta_min = d(ps[ParameterId::zeta_min]);
  const int width = 760;
  const auto lines = title_lines(title, width);
  const double left = 64, right = 200, top = 18 + 16.0 * static_cast<double>(lines.size()), bottom = 46;
  const double height = top + 480 + bottom;
  const double pw = width - left - right, ph = height - top - bottom;
  auto sx = [&](double v) { return left + v / opt.v_max * pw; };
  auto sy = [&](double z) { return top + (opt.z_max - z) / opt.z_max * ph; };
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", x);
    return std::string(b);
  };
  struct Style {
    const char* name;
    const char* colour;
  };
  std::deque<std::string> custom_names;  // storage for the Style names of custom phases
  auto style_of = [&](const Update<double>& u, double z) -> Style {
    if (z < zeta_min) return {"below minimum jam spacing", "#000000"};
    if (z < zeta) return {"below comfort jam spacing", "#9e9e9e"};
    if (!certainly(u.defined)) return {"undefined", "#f4c2c2"};
    const unsigned bit = static_cast<unsigned>(u.phases.first());
    if (bit >= phase_count) {  // a custom model's branch: its own name, a colour of a fixed palette
      static const char* palette[] = {"#8fd18f", "#4f7fdc", "#d9a66b", "#f2e25c", "#8fe3e3", "#c58fd1", "#e38f8f",
                                      "#a6a6a6", "#5cb85c", "#f0ad4e"};
      custom_names.push_back(phase_name(bit, ps));
      return {custom_names.back().c_str(), palette[(bit - phase_count) % 10]};
    }
    switch (u.phases.first()) {
      case Phase::bounded_acceleration:
        return {"bounded acceleration", "#8fd18f"};
      case Phase::equilibrium_cruising:
        return {"equilibrium cruising", "#4f7fdc"};
      case Phase::equilibrium_acceleration:
        return {"equilibrium acceleration", "#8fe3e3"};
      case Phase::equilibrium_deceleration:
        return {"equilibrium deceleration", "#d9a66b"};
      case Phase::bounded_deceleration:
        return {"bounded deceleration", "#f2e25c"};
      case Phase::accelerating:
        return {"accelerating", "#8fd18f"};
      case Phase::cruising:
        return {"cruising", "#4f7fdc"};
      case Phase::decelerating:
        return {"decelerating", "#d9a66b"};
      case Phase::safe_stopping:
        return {"safe stopping", "#d9a66b"};
      case Phase::speed_limit:
        return {"speed limit", "#4f7fdc"};
      case Phase::safe_speed:
        return {"safe speed", "#d9a66b"};
    }
    return {"?", "#ffffff"};
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"phase-diagram\" viewBox=\"0 0 " << width << " " << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<title>" << esc(title) << "</title>\n<rect width=\"" << width << "\" height=\"" << height
    << "\" fill=\"#ffffff\"/>\n"
    << "<defs><marker id=\"arrow\" viewBox=\"0 0 6 6\" refX=\"5\" refY=\"3\" markerWidth=\"5\" markerHeight=\"5\" "
       "orient=\"auto\"><path d=\"M0 0 L6 3 L0 6 z\" fill=\"#333333\"/></marker>\n<clipPath id=\"plot-area\"><rect x=\""
    << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\"/></clipPath></defs>\n";
  std::vector<std::pair<std::string, std::string>> legend;
  auto note = [&](const std::string& name, const std::string& colour) {
    if (std::none_of(legend.begin(), legend.end(), [&](const auto& l) { return l.first == name; }))
      legend.push_back({name, colour});
  };
  const double cw = pw / opt.columns, chh = ph / opt.rows;
  // One <rect> per run of equal cells along v: data-v0 and data-v1 are the
  // centres of its first and last cell, data-z the row's centre.
  o << "<g class=\"cells\" shape-rendering=\"crispEdges\">\n";
  for (unsigned j = 0; j < opt.rows; ++j) {
    const double z = (j + 0.5) * opt.z_max / opt.rows;
    std::vector<std::pair<std::string, std::string>> row(opt.columns);
    for (unsigned i = 0; i < opt.columns; ++i) {
      const double v = (i + 0.5) * opt.v_max / opt.columns;
      if (opt.region) {
        const bool in = opt.region(v, z);
        row[i] = {in ? opt.region_label : "outside", in ? "#9fd59f" : "#ffffff"};
        if (!in && z < zeta)
          row[i] = z < zeta_min ? std::make_pair(std::string("below minimum jam spacing"), std::string("#000000"))
                                : std::make_pair(std::string("below comfort jam spacing"), std::string("#9e9e9e"));
      } else {
        const Style st = style_of(evaluate(model, p, State<double>{v, z, 0}, e, 0.0), z);
        row[i] = {st.name, st.colour};
      }
      note(row[i].first, row[i].second);
    }
    for (unsigned i = 0; i < opt.columns;) {
      unsigned k = i;
      while (k + 1 < opt.columns && row[k + 1] == row[i]) ++k;
      o << "<rect class=\"cell\" data-v0=\"" << (i + 0.5) * opt.v_max / opt.columns << "\" data-v1=\""
        << (k + 0.5) * opt.v_max / opt.columns << "\" data-z=\"" << z << "\" data-phase=\"" << xml_escape(row[i].first)
        << "\" x=\"" << num(left + i * cw) << "\" y=\"" << num(top + ph - (j + 1) * chh) << "\" width=\""
        << num((k - i + 1) * cw + 0.3) << "\" height=\"" << num(chh + 0.3) << "\" fill=\"" << row[i].second << "\"/>\n";
      i = k + 1;
    }
  }
  o << "</g>\n";
  // Vector field (dv/dt, dz/dt) = (a, -v(t+e)), drawn in the plot's own scale.
  if (!opt.region) {
    o << "<g class=\"vector-field\" stroke=\"#333333\" stroke-width=\"1\" marker-end=\"url(#arrow)\">\n";
    for (int j = 1; j <= 10; ++j)
      for (int i = 1; i <= 14; ++i) {
        const double v = i * opt.v_max / 15, z = j * opt.z_max / 11;
        if (z < zeta) continue;
        const Update<double> u = evaluate(model, p, State<double>{v, z, 0}, e, 0.0);
        if (!certainly(u.defined)) continue;
        const double dx = (u.v_next - v) / e * pw / opt.v_max, dy = u.v_next * ph / opt.z_max;  // screen y grows down
        const double len = std::hypot(dx, dy);
        if (!(len > 0)) continue;
        const double k = 14 / len;
        o << "<line x1=\"" << num(sx(v)) << "\" y1=\"" << num(sy(z)) << "\" x2=\"" << num(sx(v) + dx * k) << "\" y2=\""
          << num(sy(z) + dy * k) << "\"/>\n";
      }
    o << "</g>\n";
  }
  // Traces, clipped to the frame segment by segment (a trace that leaves
  // and comes back is drawn as two pieces), each start marked.
  for (std::size_t k = 0; k < opt.traces.size(); ++k) {
    std::string dpath;
    const auto& pts = opt.traces[k].points;
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / 1500);
    std::vector<std::array<double, 2>> kept;
    for (std::size_t i = 0; i < pts.size(); i += stride) kept.push_back({pts[i].v, pts[i].z});
    if (!pts.empty() && (pts.size() - 1) % stride != 0) kept.push_back({pts.back().v, pts.back().z});
    bool pen = false;
    std::array<double, 2> last{0, 0};
    for (std::size_t i = 1; i < kept.size(); ++i) {
      std::array<double, 2> a = kept[i - 1], b = kept[i];
      if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(b[0]) || !std::isfinite(b[1]) ||
          !clip_segment(a, b, 0, opt.v_max, 0, opt.z_max)) {
        pen = false;
        continue;
      }
      if (!pen || a != last) dpath += "M" + num(sx(a[0])) + " " + num(sy(a[1])) + " ";
      dpath += "L" + num(sx(b[0])) + " " + num(sy(b[1])) + " ";
      last = b;
      pen = b == kept[i];
    }
    o << "<path class=\"trace\" fill=\"none\" stroke=\"#c2185b\" stroke-width=\"2\" d=\"" << dpath << "\"/>\n";
    if (!pts.empty() && pts[0].v >= 0 && pts[0].v <= opt.v_max && pts[0].z >= 0 && pts[0].z <= opt.z_max)
      o << "<circle class=\"trace-start\" cx=\"" << num(sx(pts[0].v)) << "\" cy=\"" << num(sy(pts[0].z))
        << "\" r=\"5\" fill=\"#c2185b\" stroke=\"#ffffff\" stroke-width=\"1.5\"><title>start: v = "
        << readable(pts[0].v) << " m/s, z = " << readable(pts[0].z) << " m</title></circle>\n";
  }
  // Axes.
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#333333\"/>\n<g class=\"ticks\">\n";
  plane_axes(o, {0, opt.v_max, 0, opt.z_max}, {left, top, pw, ph}, height, lines, width);
  o << "<g class=\"legend\">\n";
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const double y = top + 8 + 18 * static_cast<double>(k);
    o << "<rect x=\"" << num(left + pw + 14) << "\" y=\"" << num(y) << "\" width=\"14\" height=\"12\" fill=\""
      << legend[k].second << "\" stroke=\"#666666\"/><text x=\"" << num(left + pw + 34) << "\" y=\"" << num(y + 10)
      << "\">" << xml_escape(legend[k].first) << "</text>\n";
  }
  if (!opt.traces.empty()) {
    const double y = top + 14 + 18 * static_cast<double>(legend.size());
    o << "<line x1=\"" << num(left + pw + 14) << "\" y1=\"" << num(y) << "\" x2=\"" << num(left + pw + 28) << "\" y2=\""
      << num(y) << "\" stroke=\"#c2185b\" stroke-width=\"2\"/><text x=\"" << num(left + pw + 34) << "\" y=\""
      << num(y + 4) << "\">trace</text>\n<circle cx=\"" << num(left + pw + 21) << "\" cy=\"" << num(y + 18)
      << "\" r=\"5\" fill=\"#c2185b\" stroke=\"#ffffff\" stroke-width=\"1.5\"/><text x=\"" << num(left + pw + 34)
      << "\" y=\"" << num(y + 22) << "\">trace start</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

std::string grid_invariant_svg(const GridResult& g, const std::string& title, const GridPicture& extra) {
  const int width = 780;
  const auto lines = title_lines(title, width);
  const double left = 64, right = 240, top = 18 + 16.0 * static_cast<double>(lines.size()), bottom = 46;
  const double height = top + 400 + bottom;
  const double pw = width - left - right, ph = height - top - bottom;
  const double v0 = d(g.v.lo), v1 = d(g.v.hi), z0 = d(g.z.lo), z1 = d(g.z.hi);
  auto sx = [&](double v) { return left + (v - v0) / (v1 - v0) * pw; };
  auto sy = [&](double z) { return top + (z1 - z) / (z1 - z0) * ph; };
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", x);
    return std::string(b);
  };
  // W rasterised (a pixel is drawn when its centre lies in a cell of W),
  // as runs per row, so the picture's size does not grow with the cells.
  constexpr int columns = 160, rows = 120;
  std::vector<char> in(columns * rows, 0);
  for (const GridCell& c : g.invariant) {
    const int i0 = std::max(0, static_cast<int>(std::ceil((c.v_lo - v0) / (v1 - v0) * columns - 0.5)));
    const int i1 = std::min(columns - 1, static_cast<int>(std::floor((c.v_hi - v0) / (v1 - v0) * columns - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil((c.z_lo - z0) / (z1 - z0) * rows - 0.5)));
    const int j1 = std::min(rows - 1, static_cast<int>(std::floor((c.z_hi - z0) / (z1 - z0) * rows - 0.5)));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) in[j * columns + i] = 1;
  }
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"grid-invariant\" width=\"" << width << "\" height=\""
    << height << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<title>" << esc(title) << "</title>\n<rect width=\"" << width << "\" height=\"" << height
    << "\" fill=\"#ffffff\"/>\n<defs><clipPath id=\"grid-area\"><rect x=\"" << num(left) << "\" y=\"" << num(top)
    << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\"/></clipPath></defs>\n<g class=\"cells\" fill=\"#9ccc65\" shape-rendering=\"crispEdges\">\n";
  const double cw = pw / columns, chh = ph / rows;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      if (!in[j * columns + i]) continue;
      int k = i;
      while (k + 1 < columns && in[j * columns + k + 1]) ++k;
      o << "<rect x=\"" << num(left + i * cw) << "\" y=\"" << num(top + ph - (j + 1) * chh) << "\" width=\""
        << num((k - i + 1) * cw) << "\" height=\"" << num(chh) << "\"/>\n";
      i = k;
    }
  o << "</g>\n";
  // The initial set over W: it must lie in W (a box outlined, an
  // equilibrium line drawn), or the lead-in's last state must.
  std::vector<std::string> legend;  // extra entries, as SVG symbol + text at a y offset
  const char* initial_colour = "#1a237e";
  std::string initial_legend;
  const bool box_outside = extra.initial && extra.initial->kind == InitialKind::box &&
                           (d(extra.initial->v.hi) < v0 || d(extra.initial->v.lo) > v1 || d(extra.initial->z.hi) < z0 ||
                            d(extra.initial->z.lo) > z1);
  if (box_outside) {
    initial_legend = "initial set: outside this region";
  } else if (extra.initial && extra.initial->kind == InitialKind::box) {
    std::array<double, 2> a{d(extra.initial->v.lo), d(extra.initial->z.lo)},
        b{d(extra.initial->v.hi), d(extra.initial->z.hi)};
    o << "<rect class=\"initial-set\" data-v0=\"" << a[0] << "\" data-v1=\"" << b[0] << "\" data-z0=\"" << a[1]
      << "\" data-z1=\"" << b[1] << "\" x=\"" << num(sx(a[0])) << "\" y=\"" << num(sy(b[1])) << "\" width=\""
      << num(sx(b[0]) - sx(a[0])) << "\" height=\"" << num(sy(a[1]) - sy(b[1])) << "\" fill=\"" << initial_colour
      << "\" fill-opacity=\"0.12\" stroke=\"" << initial_colour
      << "\" stroke-width=\"2\" clip-path=\"url(#grid-area)\">"
      << "<title>initial set: v in " << esc(readable(extra.initial->v.lo)) << " to "
      << esc(readable(extra.initial->v.hi)) << " m/s, z in " << esc(readable(extra.initial->z.lo)) << " to "
      << esc(readable(extra.initial->z.hi)) << " m</title></rect>\n";
    initial_legend = "initial set (box)";
  } else if (extra.initial && extra.initial->kind == InitialKind::equilibrium && extra.parameters) {
    const double zeta = d((*extra.parameters)[ParameterId::zeta]), tau = d((*extra.parameters)[ParameterId::tau]);
    std::array<double, 2> a{d(extra.initial->v.lo), 0}, b{d(extra.initial->v.hi), 0};
    a[1] = zeta + tau * a[0], b[1] = zeta + tau * b[0];
    if (clip_segment(a, b, v0, v1, z0, z1))
      o << "<path class=\"initial-set\" d=\"M" << num(sx(a[0])) << " " << num(sy(a[1])) << " L" << num(sx(b[0])) << " "
        << num(sy(b[1])) << "\" stroke=\"" << initial_colour
        << "\" stroke-width=\"3\" fill=\"none\"><title>initial set: "
        << "the equilibrium line z = zeta + tau v</title></path>\n";
    initial_legend = "initial set (z = zeta + tau v)";
  } else if (extra.initial) {
    initial_legend = "initial set: the premises' states (not drawn)";
  }
  std::string lead_legend;
  if (extra.lead_in) {
    const LeadIn& l = *extra.lead_in;
    const double vm = 0.5 * (l.v_end.lo + l.v_end.hi), zm = 0.5 * (l.z_end.lo + l.z_end.hi);
    if (vm >= v0 && vm <= v1 && zm >= z0 && zm <= z1)
      o << "<circle class=\"lead-in-end\" cx=\"" << num(sx(vm)) << "\" cy=\"" << num(sy(zm))
        << "\" r=\"5\" fill=\"#c2185b\" stroke=\"#ffffff\" stroke-width=\"1.5\"><title>the lead-in's last state (step "
        << l.steps << "): v in " << esc(readable(l.v_end)) << " m/s, z in " << esc(readable(l.z_end))
        << " m</title></circle>\n";
    lead_legend = "the lead-in's last state";
  }
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#333333\"/>\n<g class=\"ticks\">\n";
  plane_axes(o, {v0, v1, z0, z1}, {left, top, pw, ph}, height, lines, width);
  // Legend, right of the frame.
  const double lx = left + pw + 14;
  double ly = top + 8;
  o << "<g class=\"legend\">\n<rect x=\"" << num(lx) << "\" y=\"" << num(ly)
    << "\" width=\"14\" height=\"12\" fill=\"#9ccc65\" "
    << "stroke=\"#666666\"/><text x=\"" << num(lx + 20) << "\" y=\"" << num(ly + 10)
    << "\">W: " << esc(count_of(g.invariant.size(), "cell", "cells")) << " of " << g.leaves << "</text>\n";
  ly += 18;
  o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"14\" height=\"12\" fill=\"#ffffff\" "
    << "stroke=\"#666666\"/><text x=\"" << num(lx + 20) << "\" y=\"" << num(ly + 10) << "\">outside W</text>\n";
  ly += 18;
  if (!initial_legend.empty()) {
    if (initial_legend.find(':') == std::string::npos)  // drawn: its symbol
      o << "<rect x=\"" << num(lx) << "\" y=\"" << num(ly) << "\" width=\"14\" height=\"12\" fill=\"" << initial_colour
        << "\" fill-opacity=\"0.12\" stroke=\"" << initial_colour << "\" stroke-width=\"2\"/>";
    o << "<text x=\"" << num(lx + 20) << "\" y=\"" << num(ly + 10) << "\">" << esc(initial_legend) << "</text>\n";
    ly += 18;
  }
  if (!lead_legend.empty())
    o << "<circle cx=\"" << num(lx + 7) << "\" cy=\"" << num(ly + 6) << "\" r=\"5\" fill=\"#c2185b\"/><text x=\""
      << num(lx + 20) << "\" y=\"" << num(ly + 10) << "\">" << esc(lead_legend) << "</text>\n";
  o << "</g>\n</svg>\n";
  return o.str();
}

std::string text_sha256(const std::string& text) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(text.data(), text.size(), md, &n, EVP_sha256(), nullptr);
  std::ostringstream hex;
  for (unsigned i = 0; i < n; ++i) hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(md[i]);
  return hex.str();
}

std::string file_sha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot be read");
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) EVP_DigestUpdate(ctx, buf, static_cast<std::size_t>(in.gcount()));
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx, md, &n);
  EVP_MD_CTX_free(ctx);
  std::ostringstream hex;
  for (unsigned i = 0; i < n; ++i) hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(md[i]);
  return hex.str();
}

namespace {

const char* style_sheet() {
  return "body{font-family:sans-serif;max-width:1360px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.4}"
         "h1{font-size:1.7em;margin-bottom:0.3em}"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em;max-width:100%}"
         "table.facts,table.verdicts,table.marks{table-layout:fixed;width:100%}"
         "table.facts th:first-child{width:17em}"
         "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top;overflow-wrap:anywhere}"
         "th{background:#f3f3f3}"
         ".certified{color:#1b7f1b;font-weight:bold}.violated{color:#b71c1c;font-weight:bold}"
         ".inconclusive{color:#a66300;font-weight:bold}"
         ".headline{font-size:1.25em;margin:0.2em 0 0.6em}"
         ".headline .certified,.headline .violated,.headline .inconclusive{text-transform:uppercase}"
         "ul.summary li{margin:0.25em 0}"
         "nav.contents{font-size:0.95em;margin:0.5em 0 1em}"
         ".approx{border-bottom:1px dotted #888}"
         "details{display:inline-block;margin-left:0.5em;max-width:100%}"
         "details summary{cursor:pointer;color:#555;font-size:0.85em}"
         "code.exact{display:block;overflow-wrap:anywhere;word-break:break-all;font-size:0.85em;white-space:normal}"
         "pre{white-space:pre-wrap;overflow-wrap:anywhere;background:#f5f5f5;padding:6px 10px;border:1px solid #ddd}"
         ".panels{display:grid;grid-template-columns:repeat(auto-fill,minmax(420px,1fr));gap:8px;margin-bottom:0.5em}"
         ".no-plot{background:#fff3e0;border:1px solid #ffb74d;padding:6px 10px}"
         "svg{max-width:100%;height:auto}code{background:#f5f5f5;padding:0 3px}";
}

std::string range_text(const Range& r) {
  return r.lo == r.hi ? to_exact_string(r.lo) : "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]";
}

std::string verdict_span(Verdict v) {
  const std::string word = to_string(v);
  return "<span class=\"" + word + "\">" + word + "</span>";
}

std::string verdict_cell(Verdict v, const std::string& link) {
  const std::string text = verdict_span(v);
  return link.empty() ? text : "<a href=\"#" + link + "\">" + text + "</a>";
}

int exit_code_of(Verdict v) { return v == Verdict::certified ? 0 : v == Verdict::violated ? 1 : 3; }

// A value for a person to read, with its exact form a tooltip and a
// <details> away when the two differ.
// `label` says what the long form is: "exact" for an exact value, "all
// digits" for a double (an enclosure's ends or midpoint, a plotted value).
std::string value_cell(const std::string& shown, const std::string& exact, const std::string& unit = "",
                       const char* label = "exact") {
  const std::string u = unit.empty() ? "" : " " + unit;
  if (shown == exact) return "<span class=\"value\">" + esc(shown + u) + "</span>";
  return "<span class=\"value approx\" title=\"" + esc(exact + u) + "\">" + esc(shown + u) + "</span><details><summary>" +
         label + "</summary><code class=\"exact\">" + esc(exact + u) + "</code></details>";
}
// A double the report computed for display (a midpoint, a plotted value).
std::string double_cell(double x, const std::string& unit = "") {
  return value_cell(readable(x), format_double(x), unit, "all digits");
}
std::string exact_text(const RationalInterval& x) {
  if (x.is_point()) return to_exact_string(x.lower());
  return "[" + to_exact_string(x.lower()) + ", " + to_exact_string(x.upper()) + "]";
}
std::string exact_text(const Bounds& b) {
  if (b.lo == b.hi) return format_double(b.lo);
  return "[" + format_double(b.lo) + ", " + format_double(b.hi) + "]";
}
std::string value_cell(const RationalInterval& x, const std::string& unit = "") {
  return value_cell(readable(x), exact_text(x), unit);
}
std::string value_cell(const Rational& q, const std::string& unit = "") {
  return value_cell(readable(q), to_exact_string(q), unit);
}
std::string value_cell(const Bounds& b, const std::string& unit = "") {
  return value_cell(readable(b), exact_text(b), unit, "all digits");
}

// The formula's sides as written: "z(t+e) >= zeta" -> {"z(t+e)", "zeta"}.
std::pair<std::string, std::string> formula_sides(const std::string& formula, const std::string& relation) {
  const std::string sep = " " + relation + " ";
  const auto at = formula.rfind(sep);
  if (relation.empty() || at == std::string::npos) return {"", ""};
  std::string left = formula.substr(0, at);
  const auto implies = left.rfind("=>");  // a premise before the conclusion
  if (implies != std::string::npos) left = left.substr(implies + 2);
  while (!left.empty() && left.front() == ' ') left.erase(0, 1);
  return {left, formula.substr(at + sep.size())};
}

// The rows of a failed inequality: the formula, its left side, the relation
// it asks, its right side, the margin and the sentence that reads it.
void inequality_rows(std::ostream& h, const std::string& obligation, const std::string& formula,
                     const std::string& relation, const std::string& lhs_cell, const std::string& rhs_cell,
                     const std::string& lhs_text, const std::string& rhs_text, const std::string& margin_cell,
                     const std::string& margin_text) {
  const auto [left, right] = formula_sides(formula, relation);
  h << "<tr><th>formula violated</th><td><code>" << esc(formula) << "</code> (" << esc(obligation) << ")</td></tr>\n"
    << "<tr><th>formula's left side" << (left.empty() ? "" : ", " + esc(left)) << "</th><td>" << lhs_cell
    << "</td></tr>\n"
    << "<tr><th>relation asked</th><td>left " << esc(relation) << " right</td></tr>\n"
    << "<tr><th>formula's right side" << (right.empty() ? "" : ", " + esc(right)) << "</th><td>" << rhs_cell
    << "</td></tr>\n";
  if (!margin_cell.empty())
    h << "<tr><th>margin (the slack; &lt; 0: violated)</th><td>" << margin_cell << "</td></tr>\n";
  h << "<tr><th>what holds instead</th><td>" << esc(violated_sides(lhs_text, relation, rhs_text, margin_text))
    << "</td></tr>\n";
}

SimulationSetup counterexample_setup(const CertifyProblem& p, const Counterexample& cx) {
  SimulationSetup s;
  s.model = p.model;
  s.parameters = p.parameters;
  s.dt = cx.point[static_cast<int>(Var::e)];
  if (!(Rational(0) < s.dt)) s.dt = Rational(1, 1000);
  const Rational cap = s.dt * Rational(10000);  // steps: keeps the CSV beside the report small
  s.duration = cap < Rational(30) ? cap : Rational(30);
  s.v0 = cx.point[static_cast<int>(Var::v)];
  s.z0 = cx.point[static_cast<int>(Var::z)];
  // The leader as its class moves it: a braking leader brakes (a bounded
  // one, whose next speeds range, is held at its speed, as the text says).
  if (p.leader.kind != LeaderClass::stationary) {
    s.leader.kind = p.leader.kind == LeaderClass::braking ? LeaderKind::braking : LeaderKind::constant;
    s.leader.speed = cx.point[static_cast<int>(Var::v_leader)];
    if (p.leader.kind == LeaderClass::braking) s.leader.decel = p.leader.decel;
  }
  s.dawdle = cx.point[static_cast<int>(Var::dawdle)];
  return s;
}

// Written into every report, so that a later one may replace it.
constexpr const char* report_marker = ".cfcert-report";

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw IoError(path.string() + ": cannot be written");
}

// Text for a Markdown table cell: valid UTF-8, its bars escaped.
std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : valid_utf8(s)) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// A word for a shell: quoted unless it is plain.
std::string shell_word(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string("_./-=,:+@%").find(c) != std::string::npos;
  });
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The command-line options that turn the spec file (or --model NAME) into
// the spec certified: --set for each parameter and setting that differs,
// --principle when the selection differs; `exact` when applying them to the
// file again gives the same spec.
struct Rerun {
  std::string source;   // "SPEC" or "--model NAME", for a shell
  std::string options;  // " --set beta=9.375 --principle forward-travel"
  bool from_file = true;
  bool exact = false;
  bool selection_changed = false;
  bool settings_changed = false;  // --set: `check --spec` would rebuild another statement
};
Rerun rerun_of(const Spec& spec, const std::vector<CertifyProblem>& problems) {
  Rerun r;
  const bool from_model = spec.source == "command line";
  r.from_file = !from_model;
  r.source = from_model ? std::string("--model ") + model_info(spec.model, spec.parameters).name : shell_word(spec.source);
  Spec base;
  try {
    base = from_model ? default_spec(model_info(spec.model, spec.parameters).name) : read_spec_file(spec.source);
  } catch (const std::exception&) {
    return r;  // the file is gone or changed beyond reading: no command can be promised
  }
  std::vector<std::string> assignments;
  for (const auto& info : parameter_table())
    if (!(base.parameters[info.id] == spec.parameters[info.id]))
      assignments.push_back(std::string(info.name) + "=" + to_exact_string(spec.parameters[info.id]));
  auto setting = [&](const char* name, const std::optional<Rational>& was, const std::optional<Rational>& is) {
    if (is && (!was || !(*was == *is))) assignments.push_back(std::string(name) + "=" + to_exact_string(*is));
  };
  if (spec.dt && spec.dt->is_value() && (!base.dt || !(base.dt->lo == spec.dt->lo) || !(base.dt->hi == spec.dt->hi)))
    assignments.push_back("dt=" + to_exact_string(spec.dt->lo));
  setting("T", base.duration, spec.duration);
  setting("v0", base.v0, spec.v0);
  setting("z0", base.z0, spec.z0);
  setting("dawdle", base.dawdle, spec.dawdle);
  setting("stop_speed", base.stop_speed, spec.stop_speed);
  if (spec.leader.speed_given && (!base.leader.speed_given || !(base.leader.speed == spec.leader.speed)))
    assignments.push_back("leader_speed=" + to_exact_string(spec.leader.speed));
  if (!(base.leader.decel == spec.leader.decel))
    assignments.push_back("leader_decel=" + to_exact_string(spec.leader.decel));
  Spec rebuilt = base;
  try {
    for (const auto& a : assignments) apply_assignment(rebuilt, a);
  } catch (const std::exception&) {
    return r;
  }
  for (const auto& a : assignments) r.options += " --set " + shell_word(a);
  r.settings_changed = !assignments.empty();
  // The principles: --principle NAME, each with its default premises.
  std::vector<PrincipleId> asked, base_ids;
  for (const auto& p : problems) asked.push_back(p.principle);
  for (const auto& s : selected_principles(base)) base_ids.push_back(s.id);
  if (asked != base_ids) {
    r.selection_changed = true;
    rebuilt.principles.clear();
    for (PrincipleId id : asked) {
      rebuilt.principles.push_back({id, default_premises(id), {}});
      r.options += std::string(" --principle ") + principle_info(id).name;
    }
  }
  r.exact = spec_to_json(rebuilt).dump() == spec_to_json(spec).dump();
  return r;
}

// The sentence of one principle's verdicts, for the headline.
std::string one_step_phrase(const CertifyProblem& p, const CertifyResult& r) {
  if (r.counterexample) {
    const Counterexample& cx = *r.counterexample;
    std::string at;
    const auto free = free_variables(p);
    for (int k = 0; k < var_count; ++k)
      if (free[static_cast<std::size_t>(k)]) {
        const std::string unit = variable_unit(p, k);  // "1": a pure number, no unit written
        const bool spacing = k == static_cast<int>(Var::z);  // a gap's spacing, as z
        at += std::string(at.empty() ? "" : ", ") + (spacing ? std::string("z") : variable_name(p, k)) + " = " +
              readable(spacing ? spacing_at(p, cx.point) : cx.point[k]) +
              (unit == "1" ? "" : " " + unit);
      }
    std::string s = "violated one step ahead at " + at;
    if (certainly(cx.check.defined))
      s += " (" + violated_sides(readable(cx.check.lhs), cx.check.relation, readable(cx.check.rhs), "") + ")";
    else
      s += " (" + std::string(to_string(cx.check.issue)) + ")";
    return s;
  }
  if (r.verdict == Verdict::inconclusive)
    return "inconclusive one step ahead (" + count_of(r.unresolved_total, "box", "boxes") + " unresolved)";
  if (r.vacuous) return "certified one step ahead, vacuously (the premises leave no state of the domain)";
  return std::string("certified one step ahead on every state of the domain") +
         (p.premises.empty() ? "" : " where its premises hold") + " (" + count_of(r.stats.boxes, "box", "boxes") +
         (r.stats.undefined || r.stats.partly_undefined ? ", where the model is defined" : "") + ")";
}

std::string all_time_phrase(const AllTimeReport& report) {
  const AllTimeResult& a = report.result;
  if (a.violation) {
    const TraceViolation& v = *a.violation;
    return "violated for all time: the trace from v = " + readable(v.v0) + " m/s, z = " + readable(v.z0) +
           " m fails it at t = " + readable(v.time) + " s (step " + std::to_string(v.step) + ")";
  }
  if (a.verdict == Verdict::certified) {
    if (a.method == "defined everywhere") return "certified for all time (the update is defined at every state)";
    if (a.grid)
      return std::string("certified for all time by ") +
             (a.lead_in ? "a proved trace into " : !a.tubes.empty() ? "proved tubes from the line into " : "") +
             "a grid invariant of " + count_of(a.grid->invariant.size(), "cell", "cells");
    return "certified for all time by an inductive invariant";
  }
  return "inconclusive for all time" + (a.notes.empty() ? std::string() : " (" + a.notes.back() + ")");
}

Verdict combined(Verdict a, std::optional<Verdict> b) {
  if (!b) return a;
  if (a == Verdict::violated || *b == Verdict::violated) return Verdict::violated;
  if (a == Verdict::inconclusive || *b == Verdict::inconclusive) return Verdict::inconclusive;
  return Verdict::certified;
}

// The marked points beside the panels, with exact values on hover.
struct MarkRow {
  std::string label, step, t, v, z, a;  // cells (HTML)
};
std::string marks_table(const std::vector<MarkRow>& rows) {
  if (rows.empty()) return "";
  std::ostringstream h;
  h << "<table class=\"marks\">\n<tr><th>marked on the panels</th><th>step</th><th>t (s)</th><th>v (m/s)</th>"
       "<th>z (m)</th><th>a (m/s^2)</th></tr>\n";
  for (const auto& r : rows)
    h << "<tr><td>" << r.label << "</td><td>" << r.step << "</td><td>" << r.t << "</td><td>" << r.v << "</td><td>"
      << r.z << "</td><td>" << r.a << "</td></tr>\n";
  return h.str() + "</table>\n";
}
MarkRow collision_row(const PanelMark& m) {
  auto cell = [](double x) { return std::isfinite(x) ? double_cell(x) : std::string("-"); };
  const std::string step = m.detail.substr(4, m.detail.find(',') - 4);  // "row N, ..."
  return {"<span class=\"collision\">first z &lt; 0</span> (midpoints of the enclosure)",
          esc(step),
          cell(m.t),
          cell(m.v),
          cell(m.z),
          cell(m.a)};
}

}  // namespace

// Writes a report's files into DIR, whole or not at all.
void write_report_directory(const std::string& dir, std::vector<std::pair<std::string, std::string>> files) {
  namespace fs = std::filesystem;
  // A fresh directory beside DIR, swapped into place when complete. An
  // existing DIR is replaced only when it is an earlier report (it holds
  // the marker cfcert writes into every report), never when it is a file,
  // another directory, or the working directory or one of its parents; it
  // stays whole until the new report is complete.
  files.push_back({report_marker, std::string("cfcert report\n")});
  const fs::path target(dir);
  std::error_code probe;
  if (fs::exists(target, probe)) {
    if (!fs::is_directory(target)) throw IoError(dir + ": exists and is not a directory");
    const fs::path here = fs::weakly_canonical(fs::current_path()), there = fs::weakly_canonical(target);
    for (fs::path p = here; !p.empty(); p = p.parent_path()) {
      if (p == there) throw IoError(dir + ": is the working directory or one of its parents");
      if (p == p.parent_path()) break;
    }
    if (!fs::is_empty(target) && !fs::exists(target / report_marker))
      throw IoError(dir + ": exists and is not a cfcert report (no " + std::string(report_marker) +
                    "); not replacing it");
  }
  std::string pattern = dir + ".partial-XXXXXX";
  if (!::mkdtemp(pattern.data())) throw IoError(dir + ": a temporary folder beside it cannot be created");
  const fs::path tmp(pattern);
  std::error_code ec;
  register_temporary(tmp.string(), true);
  auto discard = [&] {
    fs::remove_all(tmp, ec);
    for (const auto& f : files) unregister_temporary((tmp / f.first).string());
    unregister_temporary(tmp.string());
  };
  try {
    for (const auto& [name, text] : files) {
      register_temporary((tmp / name).string());
      write_text(tmp / name, text);
    }
  } catch (...) {
    discard();
    throw;
  }
  // The old report moves aside only now, and goes once the new one is in.
  const fs::path old(pattern + ".old");
  const bool had = fs::exists(target);
  if (had) fs::rename(target, old, ec);
  if (ec) {
    discard();
    throw IoError(dir + ": the earlier report cannot be moved aside");
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    if (had) fs::rename(old, target, ec);
    discard();
    throw IoError(dir + ": cannot be written");
  }
  for (const auto& f : files) unregister_temporary((tmp / f.first).string());
  unregister_temporary(tmp.string());
  if (had) fs::remove_all(old, ec);
}

void write_html_report(const std::string& dir, const Spec& spec, const std::vector<CertifyProblem>& problems,
                       const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time,
                       const ReportInvocation& invocation) {
  namespace fs = std::filesystem;
  if (problems.empty()) throw IoError(dir + ": nothing to report");
  const CertifyProblem& first = problems.front();
  const Box& box = first.domain;
  std::vector<std::pair<std::string, std::string>> files;  // name, contents
  std::ostringstream h, md;
  const std::string model = model_info(spec.model, spec.parameters).name;
  const bool has_all_time = !all_time.empty();
  const Verdict overall = overall_verdict(results, all_time);
  const int exit_code = exit_code_of(overall);
  const std::string verdict_word = to_string(overall);

  // What was asked.
  std::string params;
  for (const auto& info : parameter_table()) {
    const auto& m = model_info(spec.model, spec.parameters).parameters;
    const auto& pp = principle_parameters();
    if (std::find(m.begin(), m.end(), info.id) == m.end() && std::find(pp.begin(), pp.end(), info.id) == pp.end())
      continue;
    const auto range = spec.parameter_ranges.find(info.id);
    params += std::string(params.empty() ? "" : ", ") + info.name +
              (range == spec.parameter_ranges.end()
                   ? " = " + to_exact_string(spec.parameters[info.id])
                   : " in [" + to_exact_string(range->second.lo) + ", " + to_exact_string(range->second.hi) + "]") +
              unit_suffix(info.unit);
  }
  // A custom model: its own parameters, and its formulas as written.
  std::string formula;
  if (const CustomModel* cm = spec.parameters.custom()) {
    for (std::size_t i = 0; i < cm->source.parameters.size(); ++i)
      params += std::string(params.empty() ? "" : ", ") + cm->source.parameters[i].name + " = " +
                to_exact_string(spec.parameters.own()[i]) + (cm->source.parameters[i].unit.empty() ? "" : " " + cm->source.parameters[i].unit);
    for (const auto& d : cm->source.lets) formula += "let " + d.name + " = " + d.text + "; ";
    if (!cm->source.defined_when.empty()) formula += "defined when " + cm->source.defined_when + "; ";
    if (cm->source.input)
      formula += "input " + cm->source.input->name + " in [" + to_exact_string(cm->source.input->min) + ", " +
                 to_exact_string(cm->source.input->max) + "] (dawdling d stands for " + cm->source.input->name + " = min + d (max - min)); ";
    formula += "v(t+e) = " + cm->source.update + " (SHA-256 " + cm->hash + ")";
  }
  // An open end reaches to infinity (the window is the search's).
  auto state_text = [&](Var x) {
    const auto k = static_cast<std::size_t>(x);
    const Range& r = box[k];
    if (!first.unbounded.below[k] && !first.unbounded.above[k]) return range_text(r);
    return range_reaching(r.lo, r.hi, first.unbounded.below[k], first.unbounded.above[k], true);
  };
  std::string domain = "v in " + state_text(Var::v) + " m/s, z in " + state_text(Var::z) + " m";
  if (first.leader.kind != LeaderClass::stationary) domain += ", v_L in " + range_text(box[2]) + " m/s";
  if (model_info(spec.model, spec.parameters).has_disturbance)
    domain += ", dawdling in " + range_text(box[static_cast<int>(Var::dawdle)]);
  std::string leader = to_string(first.leader.kind);
  if (first.leader.kind == LeaderClass::braking) leader += " at " + to_exact_string(first.leader.decel) + " m/s^2";
  if (first.leader.kind == LeaderClass::bounded)
    leader += ", v_L <= " + to_exact_string(first.leader.max_speed) + " m/s";
  std::string initial = "none: one step ahead only";
  if (spec.initial) {
    initial = to_string(spec.initial->kind);
    if (spec.initial->kind != InitialKind::premises) initial += ", v in " + range_text(spec.initial->v) + " m/s";
    if (spec.initial->kind == InitialKind::box) initial += ", z in " + range_text(spec.initial->z) + " m";
    if (spec.initial->kind == InitialKind::equilibrium) initial += ", z = zeta + tau v";
    if (spec.initial->kind == InitialKind::premises)
      initial += ": every state of the domain where the principle's premises hold";
    if (spec.initial->v_leader) initial += ", v_L in " + range_text(*spec.initial->v_leader) + " m/s";
    initial += "; traces of at most " + to_exact_string(all_time_options(spec).horizon) + " s";
  }
  std::string hash = "(no file)";
  if (fs::is_regular_file(spec.source)) hash = file_sha256(spec.source);
  Rerun rerun = rerun_of(spec, problems);
  if (invocation.given) {
    // The options as given: budgets and all, so the command repeats the run.
    rerun.source = invocation.source.rfind("--model ", 0) == 0 ? invocation.source : shell_word(invocation.source);
    rerun.options.clear();
    rerun.exact = true;
    rerun.settings_changed = rerun.selection_changed = false;
    for (std::size_t k = 0; k < invocation.options.size(); ++k) {
      const std::string& w = invocation.options[k];
      rerun.options += " " + shell_word(w);
      if (w == "--set" || w.rfind("--set=", 0) == 0) rerun.settings_changed = true;
      if (w == "--principle" || w.rfind("--principle=", 0) == 0) rerun.selection_changed = true;
    }
  }

  // One sentence per principle.
  std::vector<std::pair<Verdict, std::string>> sentences;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const PrincipleInfo& info = principle_info(problems[i].principle);
    std::string s = one_step_phrase(problems[i], results[i]);
    std::optional<Verdict> at;
    if (i < all_time.size()) {
      s += "; " + all_time_phrase(all_time[i]);
      at = all_time[i].result.verdict;
    }
    sentences.push_back(
        {combined(results[i].verdict, at), std::string(info.name) + " (" + info.formula + "): " + s + "."});
  }

  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>cfcert report: " << esc(model)
    << ": " << verdict_word << " (exit code " << exit_code << ")</title>\n<style>" << style_sheet()
    << "</style>\n</head>\n<body>\n";
  h << "<h1>cfcert report: " << esc(model) << " is <span class=\"" << verdict_word << "\" id=\"overall\">"
    << verdict_word << "</span></h1>\n<p class=\"headline\">Verdict <span class=\"" << verdict_word << "\">"
    << verdict_word << "</span>: a CI gate sees exit code <b id=\"exit-code\">" << exit_code
    << "</b> (the codes: 0 all certified, 1 a principle violated, 3 some inconclusive).</p>\n<ul class=\"summary\">\n";
  md << "# cfcert report: " << valid_utf8(model) << " is " << verdict_word << " (exit code " << exit_code << ")\n\n";
  for (std::size_t i = 0; i < sentences.size(); ++i) {
    const std::string name = principle_info(problems[i].principle).name;
    const std::string rest = sentences[i].second.substr(name.size());
    h << "<li>" << verdict_span(sentences[i].first) << " <b>" << esc(name) << "</b>" << esc(rest) << "</li>\n";
    md << "- **" << to_string(sentences[i].first) << "** " << name << rest << "\n";
  }
  h << "</ul>\n<nav class=\"contents\">Contents: <a href=\"#asked\">what was asked</a> | <a href=\"#answered\">what "
       "was "
       "answered</a> | <a href=\"#recheck\">how to re-check</a> | <a href=\"#evidence\">where the evidence "
       "is</a></nav>\n";

  // What was asked.
  h << "<h2 id=\"asked\">What was asked</h2>\n<table class=\"facts\">\n";
  std::vector<std::pair<std::string, std::string>> header = {
      {"model", model + " (" + model_info(spec.model, spec.parameters).title + ")"},
      {"parameters", params},
      {"dt", range_text(box[static_cast<int>(Var::e)]) + " s"},
      {"domain", domain},
      {"leader", leader},
      {"initial set", initial}};
  if (!formula.empty()) header.insert(header.begin() + 1, {"formula", formula});
  md << "\n## What was asked\n\n";
  for (const auto& [k, v] : header) {
    h << "<tr><th>" << k << "</th><td>" << esc(v) << "</td></tr>\n";
    md << "- **" << k << "**: " << valid_utf8(v) << "\n";
  }
  h << "<tr><th>principles</th><td><ul>\n";
  md << "- **principles**:\n";
  for (const auto& p : problems) {
    const PrincipleInfo& info = principle_info(p.principle);
    std::string premises;
    for (PrincipleId id : p.premises)
      premises += std::string(premises.empty() ? "" : ", ") + principle_info(id).premise_form;
    const std::string line = std::string(info.name) + ": " + info.formula + ", " + info.equation + ", where " +
                             (premises.empty() ? std::string("(no premise)") : premises) +
                             (has_all_time ? "; one step ahead and for all time" : "; one step ahead");
    h << "<li><b>" << esc(info.name) << "</b>: <code>" << esc(info.formula) << "</code>, " << esc(info.equation)
      << ", where " << esc(premises.empty() ? "(no premise)" : premises)
      << (has_all_time ? "; one step ahead and for all time" : "; one step ahead") << "</li>\n";
    md << "  - " << line << "\n";
  }
  h << "</ul></td></tr>\n";
  const std::vector<std::pair<std::string, std::string>> source = {
      {"spec", spec.source + (spec.description.empty() ? "" : ": " + spec.description)},
      {"spec SHA-256", hash},
      {"command",
       "cfcert certify " + rerun.source + rerun.options +
           (rerun.exact ? "" : " (and options this report cannot name: the spec was changed on the command line)")},
      {"tool", std::string("cfcert ") + CFCERT_VERSION}};
  for (const auto& [k, v] : source) {
    h << "<tr><th>" << k << "</th><td>" << esc(v) << "</td></tr>\n";
    md << "- **" << k << "**: " << valid_utf8(v) << "\n";
  }
  h << "</table>\n";

  // What was answered.
  h << "<h2 id=\"answered\">What was answered</h2>\n<table class=\"verdicts\">\n<colgroup><col style=\"width:13em\"/>"
       "<col style=\"width:7.5em\"/>"
    << (has_all_time ? "<col style=\"width:7.5em\"/>" : "")
    << "<col style=\"width:17em\"/><col/></colgroup>\n<tr><th>principle</th><th>one step</th>"
    << (has_all_time ? "<th>for all time</th>" : "") << "<th>method</th><th>detail</th></tr>\n";
  md << "\n## What was answered\n\n| principle | one step |" << (has_all_time ? " for all time |" : "")
     << " method | detail |\n|---|---|" << (has_all_time ? "---|" : "") << "---|---|\n";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const std::string name = principle_info(problems[i].principle).name;
    const CertifyResult& r = results[i];
    std::string detail = one_step_detail(problems[i], r);
    std::string method = r.counterexample ? "counterexample, confirmed in exact arithmetic"
                         : r.verdict == Verdict::certified
                             ? "branch and bound: " + count_of(r.stats.boxes, "box", "boxes") + " proved or discarded"
                             : "branch and bound, the budget ran out";
    h << "<tr><td>" << name << "</td><td>"
      << verdict_cell(r.verdict,
                      r.counterexample ? "cx-" + name : (r.verdict == Verdict::certified ? "proof-" + name : ""))
      << "</td>";
    md << "| " << name << " | " << to_string(r.verdict) << " |";
    if (has_all_time) {
      const AllTimeResult& a = all_time[i].result;
      h << "<td>"
        << verdict_cell(a.verdict,
                        a.violation ? "trace-" + name : (a.verdict == Verdict::certified ? "proof-" + name : ""))
        << "</td>";
      md << " " << to_string(a.verdict) << " |";
      method += "; for all time: " + (a.method.empty() ? std::string("none succeeded") : a.method);
      const std::string at = all_time_detail(all_time[i]);
      if (!at.empty()) detail += (detail.empty() ? "" : "; ") + std::string("for all time: ") + at;
    }
    h << "<td>" << esc(method) << "</td><td>" << esc(detail) << "</td></tr>\n";
    md << " " << method << " | " << md_cell(detail) << " |\n";
  }
  h << "</table>\n";

  // How to re-check.
  // Every certified verdict is in the certificate: for all time where
  // proved so, else one step ahead where that is.
  std::vector<std::string> certified_names;
  std::size_t fully_proved = 0;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const bool one = results[i].verdict == Verdict::certified;
    const bool all = has_all_time && all_time[i].result.verdict == Verdict::certified;
    if (one && (all || !has_all_time)) ++fully_proved;
    if (has_all_time ? all : one)
      certified_names.push_back(principle_info(problems[i].principle).name);
    else if (has_all_time && one)
      certified_names.push_back(std::string(principle_info(problems[i].principle).name) + " (one step only)");
  }
  bool any_violation = false;
  for (std::size_t i = 0; i < problems.size(); ++i)
    any_violation = any_violation || results[i].counterexample || (i < all_time.size() && all_time[i].result.violation);
  h << "<h2 id=\"recheck\">How to re-check</h2>\n";
  md << "\n## How to re-check\n\n";
  const std::string certify_cmd = "cfcert certify " + rerun.source + rerun.options;
  if (!rerun.exact)
    h << "<p>This run changed the spec on the command line in a way this report cannot name as options: repeat the "
         "run's own options after <code>cfcert certify SPEC</code> in the commands below.</p>\n";
  if (!certified_names.empty()) {
    std::string list;
    for (const auto& n : certified_names) list += (list.empty() ? "" : ", ") + n;
    const bool whole = fully_proved == problems.size() && !rerun.selection_changed;
    const bool against_spec = rerun.exact && rerun.from_file && !rerun.settings_changed;
    const std::string check_cmd =
        "cfcert check proof.json" + (against_spec ? " --spec " + rerun.source + (whole ? "" : " --partial") : "");
    h << "<p>The certificate is the proof of every certified verdict (here: " << esc(list)
      << (has_all_time ? ", for all time unless marked" : ", one step ahead")
      << "). This report does not hold it: write it with the same run, then check it with the checker alone, which "
         "links no search code (exit 0 valid, 6 rejected) and prints the whole statement it proved:</p>\n<pre><code>"
      << esc(certify_cmd) << " --certificate proof.json\n"
      << esc(check_cmd) << "</code></pre>\n<p>"
      << (against_spec
              ? std::string("<code>--spec</code> rebuilds the statement from the spec file, so a certificate for other "
                            "parameters or a weaker question is rejected") +
                    (whole ? "."
                           : "; <code>--partial</code> because the certificate proves part of what the spec asks.")
              : std::string("Compare the statement it prints with <a href=\"#asked\">what was asked</a> (the spec was "
                            "changed on the command line, so <code>--spec</code> would rebuild another statement)."))
      << " See docs/certificate.md.</p>\n";
    md << "The certificate (proof of " << list << "):\n\n```sh\n"
       << valid_utf8(certify_cmd) << " --certificate proof.json\n"
       << valid_utf8(check_cmd) << "\n```\n\n";
  } else {
    h << "<p>No principle is certified"
      << ", so there is no certificate to check.</p>\n";
    md << "No principle is certified"
       << ", so there is no certificate to check.\n\n";
  }
  if (any_violation) {
    h << "<p>Each violation is re-checked from the JSON report: <code>cfcert replay</code> evaluates every "
         "counterexample "
         "again in exact arithmetic and encloses every violating trace again to its violating step:</p>\n<pre><code>"
      << esc(certify_cmd) << " --json report.json\ncfcert replay report.json</code></pre>\n";
    md << "The violations:\n\n```sh\n"
       << valid_utf8(certify_cmd) << " --json report.json\ncfcert replay report.json\n```\n\n";
  }
  if (rerun.from_file)
    h << "<p>The spec is the file read: compare <code>sha256sum " << esc(rerun.source) << "</code> with " << esc(hash)
      << ".</p>\n";

  // The sections come first, so that the evidence lists only the CSVs written.
  if (any_violation) md << "## Counterexamples and violating traces\n";
  const std::string opening = h.str();
  h.str("");
  // Counterexamples and traces.
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyProblem& p = problems[i];
    const std::string name = principle_info(p.principle).name;
    if (const auto& cx = results[i].counterexample) {
      const PointCheck& c = cx->check;
      h << "<h2 id=\"cx-" << name << "\">Counterexample: " << name << " (one step)</h2>\n<table class=\"facts\">\n";
      const auto free = free_variables(p);
      for (int k = 0; k < var_count; ++k)
        if (free[static_cast<std::size_t>(k)])
          h << "<tr><th>" << (k == static_cast<int>(Var::z) ? std::string("z") : variable_name(p, k)) << " ("
            << variable_unit(p, k) << ")</th><td>"
            << value_cell(k == static_cast<int>(Var::z) ? spacing_at(p, cx->point) : cx->point[k]) << "</td></tr>\n";
      if (certainly(c.defined)) {
        h << "<tr><th>next state</th><td>v(t+e) = " << value_cell(c.v_next, "m/s")
          << ", z(t+e) = " << value_cell(c.z_next, "m") << "</td></tr>\n";
        inequality_rows(h, cx->obligation, cx->formula, c.relation, value_cell(c.lhs), value_cell(c.rhs),
                        readable(c.lhs), readable(c.rhs), value_cell(c.margin), readable(c.margin));
      } else {
        h << "<tr><th>formula violated</th><td><code>" << esc(cx->formula) << "</code> (" << esc(cx->obligation)
          << ")</td></tr>\n<tr><th>issue</th><td>" << to_string(c.issue) << "</td></tr>\n";
      }
      h << "</table>\n<p>Confirmed in exact arithmetic; <code>cfcert replay</code> re-checks it from the JSON "
           "report.</p>\n";
      md << "\n**" << name << "** (one step): " << counterexample_line(p, *cx) << "\n";
      const SimulationSetup setup = counterexample_setup(p, *cx);
      const TraceData t = trace_data(setup);
      const std::string csv = name + "-one-step.csv";
      if (t.narrow) files.push_back({csv, t.csv});
      std::vector<PanelMark> marks;
      std::vector<MarkRow> rows;
      if (!t.points.empty()) {
        const TracePoint& q = t.points.front();
        PanelMark m{"counterexample", q.t, q.v, q.z, t.points.size() > 1 ? q.a : NAN, "", red, "circle"};
        m.detail = "the state whose next step violates " + cx->formula + ": v = " + to_exact_string(setup.v0) +
                   " m/s, z = " + to_exact_string(setup.z0) + " m";
        marks.push_back(m);
        rows.push_back({"<span class=\"violated\">counterexample</span> (the step from it violates)", "0", "0",
                        value_cell(setup.v0), value_cell(setup.z0),
                        std::isfinite(m.a) ? double_cell(q.a) : "-"});
      }
      if (const auto col = collision_mark(t)) rows.push_back(collision_row(*col));
      h << "<p>The trajectory from this state ("
        << (p.leader.kind == LeaderClass::stationary ? "stationary leader"
            : p.leader.kind == LeaderClass::braking  ? "the leader braking at " + readable(p.leader.decel) + " m/s^2"
                                                     : std::string("the leader held at its speed"))
        << ", e = " << to_exact_string(setup.dt) << " s, for " << to_exact_string(setup.duration) << " s";
      if (t.narrow)
        h << ", enclosed in " << to_string(t.arithmetic) << " arithmetic; <a href=\"" << csv << "\">" << csv << "</a>";
      h << "):</p>\n" << six_panels(t, p.parameters, name, marks) << (t.narrow ? marks_table(rows) : "");
    }
    if (i < all_time.size() && all_time[i].result.violation) {
      const TraceViolation& v = *all_time[i].result.violation;
      h << "<h2 id=\"trace-" << name << "\">Violating trace: " << name
        << " (for all time)</h2>\n<table class=\"facts\">\n"
        << "<tr><th>initial state</th><td>v = " << value_cell(v.v0, "m/s") << ", z = " << value_cell(v.z0, "m")
        << (first.leader.kind != LeaderClass::stationary ? ", v_L = " + value_cell(v.v_leader0, "m/s") : "")
        << "</td></tr>\n";
      if (!v.setup.dawdle_changes.empty())
        h << "<tr><th>dawdling</th><td>" << esc(dawdle_sequence_text(v.setup)) << "</td></tr>\n";
      h << "<tr><th>first violation</th><td>the step from step " << v.step << " to " << v.step + 1
        << ", at t = " << value_cell(v.time, "s") << "</td></tr>\n"
        << "<tr><th>state at step " << v.step << " (enclosed)</th><td>v in " << value_cell(v.v, "m/s") << ", z in "
        << value_cell(v.z, "m")
        << (first.leader.kind != LeaderClass::stationary ? ", v_L in " + value_cell(v.v_leader, "m/s") : "")
        << "</td></tr>\n";
      if (model_info(v.setup.model, v.setup.parameters).has_disturbance)
        h << "<tr><th>dawdling</th><td>" << esc(dawdle_sequence_text(v.setup)) << "</td></tr>\n";
      if (v.obligation != "defined") {
        const auto [left, right] = readable_apart(v.lhs, v.rhs);
        const Bounds margin = trace_margin(v.lhs, v.relation, v.rhs);
        inequality_rows(h, v.obligation, v.formula, v.relation, value_cell(v.lhs), value_cell(v.rhs), left, right,
                        value_cell(margin), readable(margin));
      }
      else
        h << "<tr><th>formula violated</th><td><code>" << esc(v.formula) << "</code> (" << esc(v.obligation)
          << ")</td></tr>\n";
      h << "</table>\n<p>Every step to the violation is enclosed rigorously; <code>cfcert replay</code> encloses the "
           "run "
           "again to this step from the JSON report.</p>\n";
      md << "\n**" << name << "** (for all time): " << all_time_detail(all_time[i]) << "\n";
      SimulationSetup setup = v.setup;
      // Past the violation by 20 s, within 60 000 steps unless the violation is later.
      const Rational more = setup.duration + Rational(20), cap = setup.dt * Rational(60000);
      setup.duration = more < cap ? more : (setup.duration < cap ? cap : setup.duration);
      const TraceData t = trace_data(setup);
      const std::string csv = name + "-all-time.csv";
      if (t.narrow) files.push_back({csv, t.csv});
      std::vector<PanelMark> marks;
      std::vector<MarkRow> rows;
      {
        const std::size_t k = static_cast<std::size_t>(v.step);
        const double vm = 0.5 * (v.v.lo + v.v.hi), zm = 0.5 * (v.z.lo + v.z.hi);
        const double a = k + 1 < t.points.size() ? t.points[k].a : NAN;
        PanelMark m{"violation", d(v.time), vm, zm, a, "", red, "circle"};
        m.detail = "step " + std::to_string(v.step) + ", t = " + to_exact_string(v.time) + " s: v in " +
                   exact_text(v.v) + " m/s, z in " + exact_text(v.z) + " m; " + v.formula + " fails";
        marks.push_back(m);
        rows.push_back({"<span class=\"violated\">violation</span> (the step from it violates)", std::to_string(v.step),
                        value_cell(v.time), value_cell(v.v), value_cell(v.z),
                        std::isfinite(a) ? double_cell(a) : "-"});
      }
      if (const auto col = collision_mark(t)) rows.push_back(collision_row(*col));
      const Rational past = setup.duration - v.time;
      h << "<p>The trace to " << readable(setup.duration) << " s, " << readable(past)
        << " s past the violation (a trace is drawn at most 20 s and 60 000 steps past it)";
      if (t.narrow)
        h << ", enclosed in " << to_string(t.arithmetic) << " arithmetic (<a href=\"" << csv << "\">" << csv << "</a>)";
      h << ":</p>\n" << six_panels(t, p.parameters, name, marks) << (t.narrow ? marks_table(rows) : "");
    }
  }
  // What was proved.
  bool any = false;
  std::map<std::string, std::string> grids_drawn;  // W's key -> the principle it is drawn under
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyProblem& p = problems[i];
    const std::string name = principle_info(p.principle).name;
    const bool one = results[i].verdict == Verdict::certified;
    const bool all = i < all_time.size() && all_time[i].result.verdict == Verdict::certified;
    if (!one && !all) continue;
    if (!any) h << "<h2>Certified</h2>\n", any = true;
    h << "<h3 id=\"proof-" << name << "\">" << name << "</h3>\n<ul>\n";
    std::string premises;
    for (PrincipleId id : p.premises)
      premises += std::string(premises.empty() ? "" : ", ") + principle_info(id).premise_form;
    if (one)
      h << "<li>One step ahead, for every state of " << esc(domain) << " and every e in "
        << range_text(box[static_cast<int>(Var::e)]) << " s where " << esc(premises.empty() ? "(no premise)" : premises)
        << ": " << count_of(results[i].stats.boxes, "box", "boxes") << " (" << results[i].stats.proved << " proved, "
        << results[i].stats.discarded << " outside the premises, " << results[i].stats.undefined
        << " where the model is undefined"
        << (results[i].stats.partly_undefined
                ? ", " + std::to_string(results[i].stats.partly_undefined) + " partly undefined: proved where the model is defined"
                : std::string())
        << ").</li>\n";
    // The set drawn over the (v, z) plane: the invariant for all time, else
    // the premises' states the one-step proof covers.
    const bool stationary = p.leader.kind == LeaderClass::stationary;
    auto draw = [&](const std::vector<PrincipleId>& conds, const std::vector<Template>& templates,
                    const std::string& label, const std::optional<Core>& core = std::nullopt) {
      PhaseDiagramOptions o;
      o.e = box[static_cast<int>(Var::e)].hi;
      o.v_max = d(box[0].hi) > 0 ? d(box[0].hi) : 1;
      o.z_max = std::min(d(box[1].hi), 150.0);
      o.region_label = label;
      const Params<double> pd = lift_params<double>(p.parameters);
      o.region = [conds, templates, pd, core, e = to_nearest_double(o.e)](double v, double z) {
        const State<double> s{v, z, 0};
        // The core's states: within its box, where its level set holds.
        if (core && !(v < to_nearest_double(core->v.lo) || to_nearest_double(core->v.hi) < v || z < to_nearest_double(core->z.lo) ||
                      to_nearest_double(core->z.hi) < z) &&
            certainly(problem::template_condition(core->level_set, pd, s, e).holds()))
          return true;
        for (PrincipleId id : conds)
          if (!certainly(state_satisfies(id, pd, s))) return false;
        for (const auto& t : templates)
          if (!certainly(problem::template_condition(t, pd, s, e).holds())) return false;
        return true;
      };
      return phase_diagram_svg(p.model, p.parameters, o, name + ": " + label + " in the (v, z) plane");
    };
    if (all && all_time[i].result.grid) {
      const AllTimeResult& a = all_time[i].result;
      const GridResult& g = *a.grid;
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: ";
      if (a.lead_in)
        h << "every one of the " << a.lead_in->steps
          << " steps of the trace from v = " << esc(to_exact_string(a.lead_in->v0))
          << " m/s, z = " << esc(to_exact_string(a.lead_in->z0)) << " m is proved (its states enclosed in "
          << (a.lead_in->arithmetic == TraceArithmetic::qr      ? "intervals kept by Lohner's QR method"
              : a.lead_in->arithmetic == TraceArithmetic::exact ? "exact rational intervals"
                                                                : "boxes of intervals")
          << "), and its last state lies in ";
      if (!a.tubes.empty()) {
        std::uint64_t steps = 0, longest = 0;
        for (const LeadIn& l : a.tubes) steps += l.steps, longest = std::max(longest, l.steps);
        h << "the initial set is cut into " << a.tubes.size()
          << " segments of the equilibrium line; from each, every trajectory at once is enclosed by Lohner's QR method ("
          << steps << " steps in all, at most " << longest
          << " per segment), every step is proved, and each enclosure ends in ";
      }
      h << "a grid invariant of " << g.invariant.size() << " of " << count_of(g.leaves, "cell", "cells")
        << " over v in [" << esc(to_exact_string(g.v.lo)) << ", " << esc(to_exact_string(g.v.hi)) << "] m/s, z in ["
        << esc(to_exact_string(g.z.lo)) << ", " << esc(to_exact_string(g.z.hi)) << "] m";
      if (g.leader_axis)
        h << " and the leader's speed v_L in [" << esc(to_exact_string(g.leader->lo)) << ", "
          << esc(to_exact_string(g.leader->hi)) << "] m/s as a third dimension, all it can reach from the initial set";
      else if (g.leader)
        h << ", the leader's speed held in [" << esc(to_exact_string(g.leader->lo)) << ", "
          << esc(to_exact_string(g.leader->hi)) << "] m/s, all it can reach from the initial set";
      h << " (docs/grid.md).</li>\n</ul>\n";
      // One picture per distinct W: principles that share a grid share it.
      std::string key =
          g.tree + "|" + to_exact_string(g.v.lo) + "|" + to_exact_string(g.v.hi) + "|" + to_exact_string(g.z.lo) + "|" +
          to_exact_string(g.z.hi) + "|" + (g.leader_axis ? "axis" : "") +
          (g.leader ? to_exact_string(g.leader->lo) + "|" + to_exact_string(g.leader->hi) : std::string());
      if (a.lead_in) key += "|lead-in " + to_exact_string(a.lead_in->v0) + "," + to_exact_string(a.lead_in->z0);
      const auto drawn = grids_drawn.find(key);
      if (drawn != grids_drawn.end()) {
        h << "<p class=\"same-grid\">W is the same grid invariant as drawn under <a href=\"#grid-" << drawn->second
          << "\">" << drawn->second << "</a>.</p>\n";
      } else {
        grids_drawn[key] = name;
        GridPicture extra;
        extra.initial = spec.initial;
        extra.parameters = &p.parameters;
        extra.lead_in = a.lead_in;
        const std::string with = a.lead_in ? ", with the lead-in trace's last state" : ", with the initial set";
        const std::string title = g.leader_axis ? name +
                                                      ": the grid invariant W projected onto the (v, z) plane (a point "
                                                      "is drawn when W holds it for some leader speed)" +
                                                      with
                                                : name + ": the grid invariant W in the (v, z) plane" + with;
        h << "<div id=\"grid-" << name << "\">\n" << grid_invariant_svg(g, title, extra) << "</div>\n";
      }
    } else if (all && all_time[i].result.method == "defined everywhere") {
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: the update is defined at "
        << "every state (no domain condition, no square root, no division but by constants), wherever the "
        << "trajectories go.</li>\n</ul>\n";
    } else if (all) {
      const AllTimeResult& a = all_time[i].result;
      std::string inv = "the domain";
      for (PrincipleId id : a.invariant_premises) inv += std::string(" and ") + principle_info(id).premise_form;
      for (const auto& t : a.templates) inv += " and " + to_string(t);
      if (a.reached_after) inv += ", which the first step from every initial state enters (that step keeping the principle)";
      if (a.relaxed.any()) inv += ", reaching to infinity in v and z where no condition bounds them";
      if (a.core) inv += ", or " + to_string(*a.core);
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: by the inductive invariant "
        << esc(inv) << " (" << count_of(a.boxes, "box", "boxes") << ").</li>\n</ul>\n";
      // A picture is of one parameter set: over a range there is none to draw.
      if (stationary && p.ranged.empty()) h << draw(a.invariant_premises, a.templates, "the invariant set", a.core);
    } else {
      h << "</ul>\n";
      if (stationary && p.ranged.empty()) h << draw(p.premises, {}, "the premises' states");
    }
  }
  // Where the evidence is.
  std::ostringstream ev;
  auto written = [&](const std::string& f) {
    return std::any_of(files.begin(), files.end(), [&](const auto& x) { return x.first == f; });
  };
  auto csv_link = [&](const std::string& f) {
    return written(f) ? " (<a href=\"" + f + "\">" + f + "</a>)" : std::string(" (not plotted: no CSV)");
  };
  ev << "<h2 id=\"evidence\">Where the evidence is</h2>\n<ul class=\"evidence\">\n";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const std::string name = principle_info(problems[i].principle).name;
    std::vector<std::string> items;
    if (results[i].counterexample)
      items.push_back("<a href=\"#cx-" + name + "\">the one-step counterexample</a> and the trajectory from it" +
                      csv_link(name + "-one-step.csv"));
    if (i < all_time.size() && all_time[i].result.violation)
      items.push_back("<a href=\"#trace-" + name + "\">the violating trace</a>" + csv_link(name + "-all-time.csv"));
    const bool one = results[i].verdict == Verdict::certified;
    const bool all = i < all_time.size() && all_time[i].result.verdict == Verdict::certified;
    if (one || all) items.push_back("<a href=\"#proof-" + name + "\">what was proved</a>");
    if (results[i].verdict == Verdict::inconclusive ||
        (i < all_time.size() && all_time[i].result.verdict == Verdict::inconclusive))
      items.push_back("what was left open: the detail column of <a href=\"#answered\">the verdicts</a>");
    std::string joined;
    for (const auto& it : items) joined += (joined.empty() ? "" : "; ") + it;
    ev << "<li><b>" << name << "</b>: " << joined << "</li>\n";
  }
  ev << "<li><a href=\"report.md\">report.md</a>: this summary in Markdown, for a pull-request comment</li>\n</ul>\n"
     << "<p>Plotted traces are enclosures drawn at their midpoints; the facts stated (counterexamples, violating "
        "steps, both sides of an inequality) come from the exact or enclosed computations, not from the plots.</p>\n";

  const std::string sections = h.str();
  h.str("");
  h << opening << ev.str() << sections;
  h << "</body>\n</html>\n";
  files.push_back({"report.md", md.str()});
  files.push_back({"index.html", h.str()});
  write_report_directory(dir, std::move(files));
}

void write_region_report(const std::string& dir, const Spec& spec, const std::vector<PrincipleRegions>& principles) {
  std::ostringstream h;
  Verdict overall = Verdict::certified;
  for (const auto& pr : principles) {
    const Verdict v = paving_verdict(pr.result);
    if (v == Verdict::violated || (v == Verdict::inconclusive && overall == Verdict::certified)) overall = v;
  }
  const std::string word = to_string(overall);
  const std::string model = model_info(spec.model, spec.parameters).name;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>cfcert regions: " << esc(model)
    << ": " << word << "</title>\n<style>" << style_sheet() << "</style>\n</head>\n<body>\n";
  h << "<h1>cfcert regions: " << esc(model) << " is <span class=\"" << word << "\" id=\"overall\">" << word
    << "</span></h1>\n<p class=\"headline\">From " << esc(spec.source)
    << ". A certified region holds for every parameter value in it (one proof); a violated one holds a witness value "
       "whose counterexample is confirmed in exact arithmetic, or, for all time, whose trace is enclosed rigorously; "
       "docs/regions.md.</p>\n";
  h << "<div class=\"figure\">" << region_svg(principles) << "</div>\n";
  for (const auto& pr : principles) {
    const CertifyProblem& p = pr.problem;
    const std::string name = principle_info(p.principle).name;
    const Verdict v = paving_verdict(pr.result);
    h << "<h2 id=\"" << esc(name) << "\">" << esc(name) << ": " << verdict_span(v) << "</h2>\n<p>"
      << esc(principle_info(p.principle).formula) << "; " << pr.result.regions.size() << " regions in "
      << readable(pr.result.seconds, 3) << " s" << (pr.result.budget_spent ? " (region budget spent)" : "") << ".</p>\n";
    if (!pr.result.transitions.empty()) {
      h << "<p>The verdict changes:</p>\n<ul>\n";
      for (const VerdictChange& t : pr.result.transitions)
        h << "<li>from " << verdict_span(t.from) << " to " << verdict_span(t.to) << " somewhere in ["
          << esc(to_exact_string(t.within.lo)) << ", " << esc(to_exact_string(t.within.hi)) << "] ("
          << esc(readable(t.within.lo)) << " to " << esc(readable(t.within.hi)) << ")</li>\n";
      h << "</ul>\n";
    }
    h << "<table class=\"facts\">\n<tr><th>region</th><th>verdict</th><th>witness and counterexample</th></tr>\n";
    std::size_t index = 0;
    for (const Region& r : pr.result.regions) {
      ++index;
      std::string box;
      for (std::size_t k = 0; k < r.box.size(); ++k)
        box += (k ? ", " : "") + variable_name(p, first_parameter_var + static_cast<int>(k)) + " [" +
               to_exact_string(r.box[k].lo) + ", " + to_exact_string(r.box[k].hi) + "]";
      h << "<tr id=\"" << esc(name) << "-" << index << "\"><td>" << esc(box) << "</td><td>" << verdict_span(r.verdict)
        << "</td><td>";
      if (r.witness) h << esc(counterexample_line(with_parameter_box(p, r.box), *r.witness));
      else if (r.trace) {
        AllTimeReport a;
        a.result.verdict = Verdict::violated;
        a.result.violation = r.trace;
        h << esc("for all time: " + all_time_detail(a));
      }
      else if (r.verdict == Verdict::inconclusive) h << esc(r.reason);
      h << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "</body>\n</html>\n";
  std::vector<std::pair<std::string, std::string>> files;
  files.push_back({"index.html", h.str()});
  files.push_back({"regions.json", region_report(spec, principles).dump(2) + "\n"});
  files.push_back({"regions.csv", region_csv(principles)});
  files.push_back({"regions.svg", region_svg(principles)});
  write_report_directory(dir, std::move(files));
}

void write_audit_report(const std::string& dir, const std::string& recording, const std::string& parameters_from,
                        const ParameterSet& parameters, const std::vector<std::pair<PrincipleId, std::string>>& verdicts,
                        const std::vector<AuditFigure>& figures, const std::string& json_report) {
  bool violated = false;
  for (const auto& [id, line] : verdicts) violated = violated || line.rfind("violated", 0) == 0;
  const std::string word = violated ? "violated" : "kept";
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>cfcert audit: " << esc(recording)
    << ": " << word << "</title>\n<style>" << style_sheet() << "</style>\n</head>\n<body>\n";
  h << "<h1>cfcert audit: " << esc(recording) << ": <span class=\"" << (violated ? "violated" : "certified")
    << "\" id=\"overall\">" << word << "</span></h1>\n<p class=\"headline\">Parameters of " << esc(parameters_from)
    << ". Each principle in its observational form, at every output step of the recording (docs/sumo.md); every "
       "margin reported is exact, computed from the decimals as recorded.</p>\n";
  h << "<table class=\"facts\">\n<tr><th>principle</th><th>verdict, pairs violating, violations, worst</th></tr>\n";
  for (const auto& [id, line] : verdicts)
    h << "<tr><td>" << esc(principle_info(id).name) << "</td><td>" << esc(line) << "</td></tr>\n";
  h << "</table>\n";
  for (const AuditFigure& f : figures) {
    const std::string name = principle_info(f.principle).name;
    h << "<h2 id=\"" << esc(name) << "\">" << esc(name) << ": the worst pair, " << esc(f.follower) << " behind "
      << esc(f.leader.empty() ? std::string("no leader") : f.leader) << "</h2>\n<p>" << esc(observed_formula(f.principle))
      << "; " << esc(f.worst.detail) << ".</p>\n";
    h << six_panels(f.trace, parameters, name + ": " + f.follower + " behind " + f.leader, {f.worst});
  }
  h << "</body>\n</html>\n";
  std::vector<std::pair<std::string, std::string>> files;
  files.push_back({"index.html", h.str()});
  files.push_back({"audit.json", json_report});
  write_report_directory(dir, std::move(files));
}

}  // namespace cfcert
