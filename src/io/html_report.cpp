#include "cfcert/io/html_report.hpp"

#include <openssl/evp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "cfcert/io/atomic_file.hpp"
#include "cfcert/io/errors.hpp"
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

double d(const Rational& q) { return to_nearest_double(q); }

// A vertical reference line at x over [y0, y1].
PlotSeries vertical(const std::string& label, double x, double y0, double y1, const std::string& colour) {
  return {label, {{x, y0}, {x, y1}}, colour, true};
}

std::pair<double, double> extent(const std::vector<TracePoint>& pts, double TracePoint::*field) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : pts)
    if (std::isfinite(p.*field)) lo = std::min(lo, p.*field), hi = std::max(hi, p.*field);
  if (!(lo <= hi)) return {0, 1};
  return {lo, hi};
}

// zeta + B(v) = zeta + v tau' + v^2/(2 beta) as (x = spacing, y = speed) or swapped.
PlotSeries braking_curve(const ParameterSet& p, double v_max, bool spacing_on_x) {
  PlotSeries s{"zeta + B(v)", {}, orange, true};
  const double zeta = d(p[ParameterId::zeta]), tr = d(p[ParameterId::tau_reaction]), beta = d(p[ParameterId::beta]);
  for (int i = 0; i <= 60; ++i) {
    const double v = v_max * i / 60.0, z = zeta + v * tr + v * v / (2 * beta);
    s.points.push_back(spacing_on_x ? std::array<double, 2>{z, v} : std::array<double, 2>{v, z});
  }
  return s;
}

PlotSeries series_of(const std::vector<TracePoint>& pts, double TracePoint::*x, double TracePoint::*y,
                     const std::string& label, bool drop_last = false) {
  PlotSeries s{label, {}, blue, false};
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (drop_last && i + 1 == pts.size()) break;  // the last row has no acceleration
    s.points.push_back({pts[i].*x, pts[i].*y});
  }
  return s;
}

}  // namespace

TraceData trace_data(const SimulationSetup& setup) {
  // Boxes first; the QR method when they grow until the model is only
  // possibly defined (a spiral into the stop).
  for (Arithmetic arithmetic : {Arithmetic::interval, Arithmetic::qr}) {
    TraceData out;
    std::ostringstream csv;
    CsvTraceWriter writer(csv, true);
    SimulationCallbacks callbacks;
    callbacks.row = [&](const TraceRow& r) {
      writer.write(r);
      out.points.push_back({r.t, r.v.mid(), r.z.mid(), r.final_row ? 0.0 : r.a.mid()});
    };
    out.summary = simulate(setup, arithmetic, callbacks);
    out.csv = csv.str();
    if (out.summary.completed || out.summary.undefined_certain || arithmetic == Arithmetic::qr) return out;
  }
  return {};
}

namespace {
std::vector<std::string> panel_svgs(const TraceData& trace, const ParameterSet& p);
}  // namespace

std::string six_panels(const TraceData& trace, const ParameterSet& p, const std::string& title) {
  std::string out = "<div class=\"panels\" title=\"" + xml_escape(title) + "\">\n";
  for (const auto& svg : panel_svgs(trace, p)) out += svg;
  return out + "</div>\n";
}

std::string six_panel_figure_svg(const TraceData& trace, const ParameterSet& p, const std::string& title) {
  const auto panels = panel_svgs(trace, p);
  std::ostringstream o;
  const int w = 480, h = 320, top = 36;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"figure\" viewBox=\"0 0 " << 2 * w << " " << top + 3 * h
    << "\" width=\"" << 2 * w << "\" height=\"" << top + 3 * h << "\" font-family=\"sans-serif\">\n<title>"
    << xml_escape(title) << "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n<text x=\"" << w
    << "\" y=\"24\" text-anchor=\"middle\" font-size=\"16\">" << xml_escape(title) << "</text>\n";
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
std::vector<std::string> panel_svgs(const TraceData& trace, const ParameterSet& p) {
  const auto& pts = trace.points;
  const double zeta = d(p[ParameterId::zeta]), zeta_min = d(p[ParameterId::zeta_min]), mu = d(p[ParameterId::mu]);
  const double alpha = d(p[ParameterId::alpha]), beta = d(p[ParameterId::beta]);
  const auto [t0, t1] = extent(pts, &TracePoint::t);
  const auto [v0, v1] = extent(pts, &TracePoint::v);
  const auto [z0, z1] = extent(pts, &TracePoint::z);
  const auto [a0, a1] = extent(pts, &TracePoint::a);
  const double vtop = std::max(v1, mu) * 1.02, vbottom = std::min(v0, 0.0);
  const double zlo = std::min(z0, zeta_min) - 1, zhi = z1;
  std::vector<std::string> o;
  {
    Plot pl{"(a) speed vs time", "t (s)", "v (m/s)", {series_of(pts, &TracePoint::t, &TracePoint::v, "v(t)")}, {}, {}};
    pl.series.push_back(reference_line("mu", mu, t0, t1, red));
    pl.series.push_back(reference_line("v = 0", 0, t0, t1, grey));
    o.push_back(svg_plot(pl));
  }
  {
    Plot pl{"(b) speed vs spacing", "z (m)", "v (m/s)", {series_of(pts, &TracePoint::z, &TracePoint::v, "v(z)")}, {}, {}};
    pl.series.push_back(vertical("zeta", zeta, vbottom, vtop, grey));
    pl.series.push_back(vertical("zeta'", zeta_min, vbottom, vtop, black));
    pl.series.push_back(reference_line("mu", mu, zlo, zhi, red));
    PlotSeries b = braking_curve(p, std::max(v1, 0.0), true);
    pl.series.push_back(b);
    pl.x_range = {{zlo, zhi}};
    o.push_back(svg_plot(pl));
  }
  {
    Plot pl{"(c) acceleration vs time", "t (s)", "a (m/s^2)",
            {series_of(pts, &TracePoint::t, &TracePoint::a, "a(t)", true)}, {}, {}};
    pl.series.push_back(reference_line("-beta", -beta, t0, t1, red));
    pl.series.push_back(reference_line("alpha", alpha, t0, t1, green));
    o.push_back(svg_plot(pl));
  }
  {
    Plot pl{"(d) acceleration vs spacing", "z (m)", "a (m/s^2)",
            {series_of(pts, &TracePoint::z, &TracePoint::a, "a(z)", true)}, {}, {}};
    pl.series.push_back(reference_line("-beta", -beta, zlo, zhi, red));
    pl.series.push_back(reference_line("alpha", alpha, zlo, zhi, green));
    pl.series.push_back(vertical("zeta", zeta, std::min(a0, -beta), std::max(a1, alpha), grey));
    pl.x_range = {{zlo, zhi}};
    o.push_back(svg_plot(pl));
  }
  {
    Plot pl{"(e) phase plane", "v (m/s)", "z (m)", {series_of(pts, &TracePoint::v, &TracePoint::z, "(v, z)")}, {}, {}};
    pl.series.push_back(reference_line("zeta", zeta, vbottom, vtop, grey));
    pl.series.push_back(reference_line("zeta'", zeta_min, vbottom, vtop, black));
    pl.series.push_back(braking_curve(p, std::max(v1, 0.0), false));
    pl.x_range = {{vbottom, vtop}};
    pl.y_range = {{zlo, zhi}};
    o.push_back(svg_plot(pl));
  }
  {
    // The end: the last tenth of the time, where violations happen.
    std::vector<TracePoint> tail;
    for (const auto& q : pts)
      if (q.t >= t1 - 0.1 * (t1 - t0)) tail.push_back(q);
    Plot pl{"(f) the end, speed vs spacing", "z (m)", "v (m/s)", {series_of(tail, &TracePoint::z, &TracePoint::v, "v(z), last tenth")}, {}, {}};
    const auto [tz0, tz1] = extent(tail, &TracePoint::z);
    const auto [tv0, tv1] = extent(tail, &TracePoint::v);
    if (zeta >= tz0 - 1 && zeta <= tz1 + 1) pl.series.push_back(vertical("zeta", zeta, tv0, tv1, grey));
    if (zeta_min >= tz0 - 1 && zeta_min <= tz1 + 1) pl.series.push_back(vertical("zeta'", zeta_min, tv0, tv1, black));
    pl.series.push_back(reference_line("v = 0", 0, tz0, tz1, grey));
    o.push_back(svg_plot(pl));
  }
  return o;
}
}  // namespace

namespace {
// The ticks, title and axis labels of a (v, z) picture, closing the <g
// class="ticks"> the caller opened: range {v0, v1, z0, z1} drawn in the
// plot area {left, top, width, height}.
void plane_axes(std::ostream& o, std::array<double, 4> range, std::array<double, 4> area, double height,
                const std::string& title) {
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
  for (double t : nice_ticks(v0, v1))
    o << "<line x1=\"" << num(sx(t)) << "\" y1=\"" << num(top + ph) << "\" x2=\"" << num(sx(t)) << "\" y2=\""
      << num(top + ph + 4) << "\" stroke=\"#333333\"/><text class=\"tick x\" x=\"" << num(sx(t)) << "\" y=\""
      << num(top + ph + 16) << "\" text-anchor=\"middle\">" << (t == 0 ? 0.0 : t) << "</text>\n";
  for (double t : nice_ticks(z0, z1))
    o << "<line x1=\"" << num(left - 4) << "\" y1=\"" << num(sy(t)) << "\" x2=\"" << num(left) << "\" y2=\""
      << num(sy(t)) << "\" stroke=\"#333333\"/><text class=\"tick y\" x=\"" << num(left - 6) << "\" y=\""
      << num(sy(t) + 4) << "\" text-anchor=\"end\">" << (t == 0 ? 0.0 : t) << "</text>\n";
  o << "</g>\n<text class=\"title\" x=\"" << num(left + pw / 2) << "\" y=\"20\" text-anchor=\"middle\" font-size=\"13\">"
    << xml_escape(title) << "</text>\n<text class=\"label x\" x=\"" << num(left + pw / 2) << "\" y=\""
    << num(height - 10.0) << "\" text-anchor=\"middle\">v (m/s)</text>\n<text class=\"label y\" transform=\"translate(16,"
    << num(top + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\">z (m)</text>\n";
}
}  // namespace

std::string phase_diagram_svg(ModelId model, const ParameterSet& ps, const PhaseDiagramOptions& opt,
                              const std::string& title) {
  const Params<double> p = lift_params<double>(ps);
  const double e = d(opt.e), zeta = d(ps[ParameterId::zeta]), zeta_min = d(ps[ParameterId::zeta_min]);
  const int width = 760, height = 560;
  const double left = 64, right = 200, top = 34, bottom = 46;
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
  auto style_of = [&](const Update<double>& u, double z) -> Style {
    if (z < zeta_min) return {"below minimum jam spacing", "#000000"};
    if (z < zeta) return {"below comfort jam spacing", "#9e9e9e"};
    if (!certainly(u.defined)) return {"undefined", "#f4c2c2"};
    switch (u.phases.first()) {
      case Phase::bounded_acceleration: return {"bounded acceleration", "#8fd18f"};
      case Phase::equilibrium_cruising: return {"equilibrium cruising", "#4f7fdc"};
      case Phase::equilibrium_acceleration: return {"equilibrium acceleration", "#8fe3e3"};
      case Phase::equilibrium_deceleration: return {"equilibrium deceleration", "#d9a66b"};
      case Phase::bounded_deceleration: return {"bounded deceleration", "#f2e25c"};
      case Phase::accelerating: return {"accelerating", "#8fd18f"};
      case Phase::cruising: return {"cruising", "#4f7fdc"};
      case Phase::decelerating: return {"decelerating", "#d9a66b"};
      case Phase::safe_stopping: return {"safe stopping", "#d9a66b"};
      case Phase::speed_limit: return {"speed limit", "#4f7fdc"};
      case Phase::safe_speed: return {"safe speed", "#d9a66b"};
    }
    return {"?", "#ffffff"};
  };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"phase-diagram\" viewBox=\"0 0 " << width << " " << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<title>" << xml_escape(title) << "</title>\n<rect width=\"" << width << "\" height=\"" << height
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
  // Traces.
  for (std::size_t k = 0; k < opt.traces.size(); ++k) {
    std::string dpath;
    bool pen = false;
    const auto& pts = opt.traces[k].points;
    const std::size_t stride = std::max<std::size_t>(1, pts.size() / 1500);
    for (std::size_t i = 0; i < pts.size(); i += stride) {
      const auto& q = pts[i];
      if (!std::isfinite(q.v) || !std::isfinite(q.z)) continue;
      dpath += (pen ? "L" : "M") + num(sx(std::clamp(q.v, -0.05 * opt.v_max, opt.v_max))) + " " +
               num(sy(std::clamp(q.z, -0.05 * opt.z_max, opt.z_max))) + " ";
      pen = true;
    }
    o << "<path class=\"trace\" clip-path=\"url(#plot-area)\" fill=\"none\" stroke=\"#c2185b\" stroke-width=\"2\" d=\""
      << dpath << "\"/>\n";
  }
  // Axes.
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#333333\"/>\n<g class=\"ticks\">\n";
  plane_axes(o, {0, opt.v_max, 0, opt.z_max}, {left, top, pw, ph}, height, title);
  o << "<g class=\"legend\">\n";
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const double y = top + 8 + 18 * static_cast<double>(k);
    o << "<rect x=\"" << num(left + pw + 14) << "\" y=\"" << num(y) << "\" width=\"14\" height=\"12\" fill=\""
      << legend[k].second << "\" stroke=\"#666666\"/><text x=\"" << num(left + pw + 34) << "\" y=\"" << num(y + 10)
      << "\">" << xml_escape(legend[k].first) << "</text>\n";
  }
  if (!opt.traces.empty())
    o << "<line x1=\"" << num(left + pw + 14) << "\" y1=\"" << num(top + 14 + 18 * static_cast<double>(legend.size()))
      << "\" x2=\"" << num(left + pw + 28) << "\" y2=\"" << num(top + 14 + 18 * static_cast<double>(legend.size()))
      << "\" stroke=\"#c2185b\" stroke-width=\"2\"/><text x=\"" << num(left + pw + 34) << "\" y=\""
      << num(top + 18 + 18 * static_cast<double>(legend.size())) << "\">trace</text>\n";
  o << "</g>\n</svg>\n";
  return o.str();
}

std::string grid_invariant_svg(const GridResult& g, const std::string& title) {
  const int width = 560, height = 440;
  const double left = 64, right = 20, top = 34, bottom = 46;
  const double pw = width - left - right, ph = height - top - bottom;
  const double v0 = d(g.v.lo), v1 = d(g.v.hi), z0 = d(g.z.lo), z1 = d(g.z.hi);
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
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"grid-invariant\" width=\"" << width << "\" height=\"" << height
    << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<title>" << xml_escape(title) << "</title>\n<g class=\"cells\" fill=\"#7cb342\">\n";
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
  o << "</g>\n<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#333333\"/>\n<g class=\"ticks\">\n";
  plane_axes(o, {v0, v1, z0, z1}, {left, top, pw, ph}, height, title);
  o << "</svg>\n";
  return o.str();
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
  return "body{font-family:sans-serif;max-width:1060px;margin:2em auto;padding:0 1em;color:#222}"
         "table{border-collapse:collapse;margin:0.5em 0 1.5em}td,th{border:1px solid #ccc;padding:3px 8px;"
         "text-align:left;vertical-align:top}th{background:#f3f3f3}.certified{color:#1b7f1b;font-weight:bold}"
         ".violated{color:#b71c1c;font-weight:bold}.inconclusive{color:#a66300;font-weight:bold}"
         ".panels{display:grid;grid-template-columns:repeat(auto-fill,minmax(480px,1fr));gap:8px}"
         "svg{max-width:100%;height:auto}code{background:#f5f5f5;padding:0 3px}";
}

std::string range_text(const Range& r) {
  return r.lo == r.hi ? to_exact_string(r.lo) : "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]";
}

std::string verdict_cell(Verdict v, const std::string& link) {
  const std::string word = to_string(v);
  const std::string text = "<span class=\"" + word + "\">" + word + "</span>";
  return link.empty() ? text : "<a href=\"#" + link + "\">" + text + "</a>";
}

std::string value_text(const RationalInterval& x) {
  if (x.is_point()) return to_exact_string(x.lower()) + " (~" + format_double(to_nearest_double(x.lower())) + ")";
  return "[" + to_exact_string(x.lower()) + ", " + to_exact_string(x.upper()) + "] (~" + format_double(num::approx(x)) + ")";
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
  if (p.leader.kind != LeaderClass::stationary) {
    s.leader.kind = LeaderKind::constant;
    s.leader.speed = cx.point[static_cast<int>(Var::v_leader)];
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

}  // namespace

void write_html_report(const std::string& dir, const Spec& spec, const std::vector<CertifyProblem>& problems,
                       const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time) {
  namespace fs = std::filesystem;
  if (problems.empty()) throw IoError(dir + ": nothing to report");
  const CertifyProblem& first = problems.front();
  const Box& box = first.domain;
  std::vector<std::pair<std::string, std::string>> files;  // name, contents
  std::ostringstream h, md;
  const std::string model = model_info(spec.model).name;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>cfcert report: "
    << xml_escape(model) << "</title>\n<style>" << style_sheet() << "</style>\n</head>\n<body>\n";
  h << "<h1>cfcert report: " << xml_escape(model) << "</h1>\n";
  // Header.
  std::string params;
  for (const auto& info : parameter_table()) {
    const auto& m = model_info(spec.model).parameters;
    const auto& pp = principle_parameters();
    if (std::find(m.begin(), m.end(), info.id) == m.end() && std::find(pp.begin(), pp.end(), info.id) == pp.end())
      continue;
    params += std::string(params.empty() ? "" : ", ") + info.name + " = " + to_exact_string(spec.parameters[info.id]) +
              " " + info.unit;
  }
  std::string domain = "v in " + range_text(box[0]) + " m/s, z in " + range_text(box[1]) + " m";
  if (first.leader.kind != LeaderClass::stationary) domain += ", v_L in " + range_text(box[2]) + " m/s";
  std::string leader = to_string(first.leader.kind);
  if (first.leader.kind == LeaderClass::braking) leader += " at " + to_exact_string(first.leader.decel) + " m/s^2";
  if (first.leader.kind == LeaderClass::bounded) leader += ", v_L <= " + to_exact_string(first.leader.max_speed) + " m/s";
  std::string initial = "none (one step only)";
  if (spec.initial) {
    initial = to_string(spec.initial->kind);
    if (spec.initial->kind != InitialKind::premises) initial += ", v in " + range_text(spec.initial->v) + " m/s";
    if (spec.initial->kind == InitialKind::box) initial += ", z in " + range_text(spec.initial->z) + " m";
  }
  std::string hash = "(no file)";
  if (fs::is_regular_file(spec.source)) hash = file_sha256(spec.source);
  const std::vector<std::pair<std::string, std::string>> header = {
      {"model", model + " (" + model_info(spec.model).title + ")"},
      {"parameters", params},
      {"dt", range_text(box[static_cast<int>(Var::e)]) + " s"},
      {"domain", domain},
      {"leader", leader},
      {"initial set", initial},
      {"tool", std::string("cfcert ") + CFCERT_VERSION},
      {"spec", spec.source + (spec.description.empty() ? "" : ": " + spec.description)},
      {"spec SHA-256", hash}};
  h << "<table class=\"header\">\n";
  md << "# cfcert report: " << model << "\n\n";
  for (const auto& [k, v] : header) {
    h << "<tr><th>" << k << "</th><td>" << xml_escape(v) << "</td></tr>\n";
    md << "- **" << k << "**: " << v << "\n";
  }
  h << "</table>\n";
  // Verdicts.
  h << "<h2>Verdicts</h2>\n<table class=\"verdicts\">\n<tr><th>principle</th><th>one step</th>"
    << (all_time.empty() ? "" : "<th>for all time</th>") << "<th>detail</th></tr>\n";
  md << "\n| principle | one step |" << (all_time.empty() ? "" : " for all time |") << " detail |\n|---|---|"
     << (all_time.empty() ? "" : "---|") << "---|\n";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const std::string name = principle_info(problems[i].principle).name;
    const CertifyResult& r = results[i];
    std::string detail = one_step_detail(problems[i], r);
    h << "<tr><td>" << name << "</td><td>"
      << verdict_cell(r.verdict, r.counterexample ? "cx-" + name : (r.verdict == Verdict::certified ? "proof-" + name : ""))
      << "</td>";
    md << "| " << name << " | " << to_string(r.verdict) << " |";
    if (!all_time.empty()) {
      const AllTimeResult& a = all_time[i].result;
      h << "<td>" << verdict_cell(a.verdict, a.violation ? "trace-" + name : (a.verdict == Verdict::certified ? "proof-" + name : ""))
        << "</td>";
      md << " " << to_string(a.verdict) << " |";
      const std::string at = all_time_detail(all_time[i]);
      if (!at.empty()) detail += (detail.empty() ? "" : "; ") + std::string("for all time: ") + at;
    }
    h << "<td>" << xml_escape(detail) << "</td></tr>\n";
    md << " " << detail << " |\n";
  }
  h << "</table>\n";
  // Counterexamples and traces.
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyProblem& p = problems[i];
    const std::string name = principle_info(p.principle).name;
    if (const auto& cx = results[i].counterexample) {
      const PointCheck& c = cx->check;
      h << "<h2 id=\"cx-" << name << "\">Counterexample: " << name << " (one step)</h2>\n<table>\n";
      const auto free = free_variables(p);
      for (int k = 0; k < var_count; ++k)
        if (free[static_cast<std::size_t>(k)])
          h << "<tr><th>" << var_name(static_cast<Var>(k)) << " (" << var_unit(static_cast<Var>(k)) << ")</th><td>"
            << to_exact_string(cx->point[k]) << "</td></tr>\n";
      h << "<tr><th>violated</th><td>" << xml_escape(cx->obligation + ": " + cx->formula) << "</td></tr>\n";
      if (certainly(c.defined))
        h << "<tr><th>left side</th><td>" << value_text(c.lhs) << "</td></tr>\n<tr><th>right side</th><td>"
          << value_text(c.rhs) << "</td></tr>\n<tr><th>margin</th><td>" << value_text(c.margin) << "</td></tr>\n";
      else
        h << "<tr><th>issue</th><td>" << to_string(c.issue) << "</td></tr>\n";
      h << "</table>\n<p>Confirmed in exact arithmetic; <code>cfcert replay</code> re-checks it from the JSON report.</p>\n";
      md << "\n**" << name << "** (one step): " << counterexample_line(p, *cx) << "\n";
      const SimulationSetup setup = counterexample_setup(p, *cx);
      const TraceData t = trace_data(setup);
      const std::string csv = name + "-one-step.csv";
      files.push_back({csv, t.csv});
      h << "<p>The trajectory from this state (" << (p.leader.kind == LeaderClass::stationary ? "stationary leader" : "the leader held at its speed")
        << ", e = " << to_exact_string(setup.dt) << " s, " << to_exact_string(setup.duration) << " s; <a href=\"" << csv
        << "\">" << csv << "</a>):</p>\n"
        << six_panels(t, p.parameters, name);
    }
    if (i < all_time.size() && all_time[i].result.violation) {
      const TraceViolation& v = *all_time[i].result.violation;
      h << "<h2 id=\"trace-" << name << "\">Violating trace: " << name << " (for all time)</h2>\n<table>\n"
        << "<tr><th>initial state</th><td>v = " << to_exact_string(v.v0) << " m/s, z = " << to_exact_string(v.z0)
        << " m" << (first.leader.kind != LeaderClass::stationary ? ", v_L = " + to_exact_string(v.v_leader0) + " m/s" : "")
        << "</td></tr>\n<tr><th>first violation</th><td>step " << v.step << ", t = " << to_exact_string(v.time)
        << " s</td></tr>\n<tr><th>violated</th><td>" << xml_escape(v.obligation + ": " + v.formula) << "</td></tr>\n"
        << "<tr><th>state</th><td>v in [" << format_double(v.v.lo) << ", " << format_double(v.v.hi) << "] m/s, z in ["
        << format_double(v.z.lo) << ", " << format_double(v.z.hi) << "] m</td></tr>\n";
      if (v.obligation != "defined")
        h << "<tr><th>left side</th><td>[" << format_double(v.lhs.lo) << ", " << format_double(v.lhs.hi)
          << "]</td></tr>\n<tr><th>right side</th><td>[" << format_double(v.rhs.lo) << ", " << format_double(v.rhs.hi)
          << "]</td></tr>\n";
      h << "</table>\n";
      md << "\n**" << name << "** (for all time): " << all_time_detail(all_time[i]) << "\n";
      SimulationSetup setup = v.setup;
      // Past the violation by 20 s, within 60 000 steps unless the violation is later.
      const Rational more = setup.duration + Rational(20), cap = setup.dt * Rational(60000);
      setup.duration = more < cap ? more : (setup.duration < cap ? cap : setup.duration);
      const TraceData t = trace_data(setup);
      const std::string csv = name + "-all-time.csv";
      files.push_back({csv, t.csv});
      h << "<p>The trace, enclosed in intervals (<a href=\"" << csv << "\">" << csv << "</a>):</p>\n"
        << six_panels(t, p.parameters, name);
    }
  }
  // What was proved.
  bool any = false;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyProblem& p = problems[i];
    const std::string name = principle_info(p.principle).name;
    const bool one = results[i].verdict == Verdict::certified;
    const bool all = i < all_time.size() && all_time[i].result.verdict == Verdict::certified;
    if (!one && !all) continue;
    if (!any) h << "<h2>Certified</h2>\n", any = true;
    h << "<h3 id=\"proof-" << name << "\">" << name << "</h3>\n<ul>\n";
    std::string premises;
    for (PrincipleId id : p.premises) premises += std::string(premises.empty() ? "" : ", ") + principle_info(id).premise_form;
    if (one)
      h << "<li>One step ahead, for every state of " << xml_escape(domain) << " and every e in "
        << range_text(box[static_cast<int>(Var::e)]) << " s where " << xml_escape(premises.empty() ? "(no premise)" : premises)
        << ": " << results[i].stats.boxes << " boxes (" << results[i].stats.proved << " proved, "
        << results[i].stats.discarded << " outside the premises, " << results[i].stats.undefined
        << " where the model is undefined).</li>\n";
    // The set drawn over the (v, z) plane: the invariant for all time, else
    // the premises' states the one-step proof covers.
    const bool stationary = p.leader.kind == LeaderClass::stationary;
    auto draw = [&](const std::vector<PrincipleId>& conds, const std::vector<Template>& templates, const std::string& label) {
      PhaseDiagramOptions o;
      o.e = box[static_cast<int>(Var::e)].hi;
      o.v_max = d(box[0].hi) > 0 ? d(box[0].hi) : 1;
      o.z_max = std::min(d(box[1].hi), 150.0);
      o.region_label = label;
      const Params<double> pd = lift_params<double>(p.parameters);
      o.region = [conds, templates, pd](double v, double z) {
        const State<double> s{v, z, 0};
        for (PrincipleId id : conds)
          if (!certainly(state_satisfies(id, pd, s))) return false;
        for (const auto& t : templates)
          if (!certainly(problem::template_condition(t, pd, s).holds())) return false;
        return true;
      };
      return phase_diagram_svg(p.model, p.parameters, o, name + ": " + label + " in the (v, z) plane");
    };
    if (all && all_time[i].result.grid) {
      const AllTimeResult& a = all_time[i].result;
      const GridResult& g = *a.grid;
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: ";
      if (a.lead_in)
        h << "every one of the " << a.lead_in->steps << " steps of the trace from v = " << xml_escape(to_exact_string(a.lead_in->v0))
          << " m/s, z = " << xml_escape(to_exact_string(a.lead_in->z0)) << " m is proved (its states enclosed in "
          << (a.lead_in->arithmetic == TraceArithmetic::qr      ? "intervals kept by Lohner's QR method"
              : a.lead_in->arithmetic == TraceArithmetic::exact ? "exact rational intervals"
                                                                : "boxes of intervals")
          << "), and its last state lies in ";
      h << "a grid invariant of " << g.invariant.size() << " of " << g.leaves << " cells over v in ["
        << xml_escape(to_exact_string(g.v.lo)) << ", " << xml_escape(to_exact_string(g.v.hi)) << "] m/s, z in ["
        << xml_escape(to_exact_string(g.z.lo)) << ", " << xml_escape(to_exact_string(g.z.hi)) << "] m";
      if (g.leader_axis)
        h << " and the leader's speed v_L in [" << xml_escape(to_exact_string(g.leader->lo)) << ", "
          << xml_escape(to_exact_string(g.leader->hi)) << "] m/s as a third dimension, all it can reach from the initial set";
      else if (g.leader)
        h << ", the leader's speed held in [" << xml_escape(to_exact_string(g.leader->lo)) << ", "
          << xml_escape(to_exact_string(g.leader->hi)) << "] m/s, all it can reach from the initial set";
      h << " (docs/grid.md).</li>\n</ul>\n";
      h << grid_invariant_svg(g, g.leader_axis ? name + ": the grid invariant W projected onto the (v, z) plane (a point is "
                                                        "drawn when W holds it for some leader speed)"
                                               : name + ": the grid invariant W in the (v, z) plane");
    } else if (all && all_time[i].result.method == "defined everywhere") {
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: the update is defined at "
        << "every state (no domain condition, no square root, no division but by constants), wherever the "
        << "trajectories go.</li>\n</ul>\n";
    } else if (all) {
      const AllTimeResult& a = all_time[i].result;
      std::string inv = "the domain";
      for (PrincipleId id : a.invariant_premises) inv += std::string(" and ") + principle_info(id).premise_form;
      for (const auto& t : a.templates) inv += " and " + to_string(t);
      h << "<li>For all time from the " << to_string(spec.initial->kind) << " initial set: by the inductive invariant "
        << xml_escape(inv) << " (" << a.boxes << " boxes).</li>\n</ul>\n";
      if (stationary) h << draw(a.invariant_premises, a.templates, "the invariant set");
    } else {
      h << "</ul>\n";
      if (stationary) h << draw(p.premises, {}, "the premises' states");
    }
  }
  h << "</body>\n</html>\n";
  files.push_back({"report.md", md.str()});
  files.push_back({"index.html", h.str()});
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
      throw IoError(dir + ": exists and is not a cfcert report (no " + std::string(report_marker) + "); not replacing it");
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

}  // namespace cfcert
