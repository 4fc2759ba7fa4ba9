#include "cfcert/io/svg_plot.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace cfcert {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

// Legend geometry: rows of entries, each a symbol and its label.
constexpr double legend_row = 15, legend_symbol = 24, char_width = 6.2;

double entry_width(const PlotSeries& s) {
  return legend_symbol + 6 + char_width * static_cast<double>(s.label.size()) + 14;
}

// Each entry's row and x offset (from the legend's left edge), and the rows.
struct LegendLayout {
  std::vector<std::pair<int, double>> at;
  int rows = 0;
  double widest = 0;
};
LegendLayout layout_legend(const Plot& plot, double available) {
  LegendLayout l;
  double x = 0;
  int row = 0;
  for (const auto& s : plot.series) {
    const double w = entry_width(s);
    if (x > 0 && x + w > available) ++row, x = 0;
    l.at.push_back({row, x});
    x += w;
    l.widest = std::max(l.widest, x);
  }
  l.rows = plot.series.empty() ? 0 : row + 1;
  return l;
}

// The span of an axis: the given extent, widened to a minimum span around
// its middle, then padded by 5% on each side.
std::pair<double, double> axis_span(std::pair<double, double> r, double min_span, bool pad) {
  if (!std::isfinite(r.first) || !std::isfinite(r.second) || r.first > r.second) r = {0, 1};
  const double magnitude = std::max(std::fabs(r.first), std::fabs(r.second));
  double span = std::max(min_span, 1e-9 * magnitude);
  if (!(span > 0)) span = 1;  // every value 0
  if (r.second - r.first < span) {
    const double mid = 0.5 * (r.first + r.second);
    r = {mid - 0.5 * span, mid + 0.5 * span};
  }
  if (pad) {
    const double p = 0.05 * (r.second - r.first);
    r = {r.first - p, r.second + p};
  }
  return r;
}

// Indices to draw of a long line: its first and last point, and in each
// group of `group` points the lowest and highest (in index order), so that
// spikes and extremes survive the thinning.
std::vector<std::size_t> thinned(const std::vector<std::array<double, 2>>& pts, std::size_t group) {
  std::vector<std::size_t> out;
  if (group <= 1) {
    for (std::size_t i = 0; i < pts.size(); ++i) out.push_back(i);
    return out;
  }
  for (std::size_t g = 0; g < pts.size(); g += group) {
    const std::size_t end = std::min(pts.size(), g + group);
    std::size_t lo = g, hi = g;
    for (std::size_t i = g; i < end; ++i) {
      if (!std::isfinite(pts[i][1])) continue;
      if (!std::isfinite(pts[lo][1]) || pts[i][1] < pts[lo][1]) lo = i;
      if (!std::isfinite(pts[hi][1]) || pts[i][1] > pts[hi][1]) hi = i;
    }
    if (g == 0) out.push_back(0);
    for (std::size_t i : {std::min(lo, hi), std::max(lo, hi)})
      if (out.empty() || out.back() != i) out.push_back(i);
  }
  if (!pts.empty() && out.back() != pts.size() - 1) out.push_back(pts.size() - 1);
  return out;
}

std::string symbol_svg(const std::string& symbol, double x, double y, double r, const std::string& colour,
                       const std::string& inner) {
  std::ostringstream o;
  if (symbol == "diamond")
    o << "<path class=\"marker\" d=\"M" << num(x) << " " << num(y - r * 1.3) << " L" << num(x + r * 1.3) << " "
      << num(y) << " L" << num(x) << " " << num(y + r * 1.3) << " L" << num(x - r * 1.3) << " " << num(y)
      << " Z\" fill=\"" << colour << "\" stroke=\"#ffffff\" stroke-width=\"1\">";
  else if (symbol == "cross")
    o << "<path class=\"marker\" d=\"M" << num(x - r) << " " << num(y - r) << " L" << num(x + r) << " " << num(y + r)
      << " M" << num(x - r) << " " << num(y + r) << " L" << num(x + r) << " " << num(y - r)
      << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2.5\">";
  else
    o << "<circle class=\"marker\" cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"" << num(r) << "\" fill=\""
      << colour << "\" stroke=\"#ffffff\" stroke-width=\"1\">";
  o << inner << (symbol == "diamond" || symbol == "cross" ? "</path>" : "</circle>");
  return o.str();
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || target < 2) return {lo};
  // The step of 1, 2 or 5 times a power of ten whose tick count is nearest
  // the target, with at least three ticks.
  const double raw = (hi - lo) / (target - 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  long best = -1;
  for (double scale : {power / 10, power, power * 10})
    for (double m : {1.0, 2.0, 5.0}) {
      const double s = m * scale;
      const long count = static_cast<long>(std::floor(hi / s + 1e-9) - std::ceil(lo / s - 1e-9)) + 1;
      if (count < 3) continue;
      const long score = std::labs(count - target);
      if (best < 0 || score < best) best = score, step = s;
    }
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + step * 1e-9; k += 1) out.push_back(k * step);
  return out;
}

std::vector<std::string> tick_labels(const std::vector<double>& ticks) {
  std::vector<std::string> out;
  if (ticks.empty()) return out;
  const double step = ticks.size() > 1 ? std::fabs(ticks[1] - ticks[0]) : std::max(std::fabs(ticks[0]), 1.0);
  double magnitude = 0;
  for (double t : ticks) magnitude = std::max(magnitude, std::fabs(t));
  const bool scientific = magnitude >= 1e6 || (magnitude > 0 && magnitude < 1e-3);
  const int step_power = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  for (int extra = 0; extra < 8; ++extra) {
    out.clear();
    for (double t : ticks) {
      char buf[64];
      if (std::fabs(t) < step * 1e-6) {
        out.push_back("0");
        continue;
      }
      if (scientific) {
        const int magnitude_power = static_cast<int>(std::floor(std::log10(magnitude) + 1e-9));
        const int digits = std::clamp(magnitude_power - step_power + extra, 0, 16);
        std::snprintf(buf, sizeof buf, "%.*e", digits, t);
        std::string s = buf;  // "1.50e-05" -> "1.50e-5"
        const auto e = s.find('e');
        const int exponent = std::stoi(s.substr(e + 1));
        s = s.substr(0, e) + "e" + std::to_string(exponent);
        out.push_back(s);
      } else {
        const int decimals = std::clamp(-step_power + extra, 0, 16);
        std::snprintf(buf, sizeof buf, "%.*f", decimals, t);
        std::string s = buf;
        if (s.find_first_not_of("-0.") == std::string::npos) s = "0";
        out.push_back(s);
      }
    }
    bool distinct = true;
    for (std::size_t i = 1; i < out.size(); ++i) distinct = distinct && out[i] != out[i - 1];
    if (distinct) break;
  }
  return out;
}

PlotSeries horizontal_line(const std::string& label, double y, const std::string& colour) {
  PlotSeries s;
  s.label = label, s.colour = colour, s.dashed = true;
  s.kind = PlotSeries::Kind::horizontal;
  s.at = y;
  return s;
}

PlotSeries vertical_line(const std::string& label, double x, const std::string& colour) {
  PlotSeries s;
  s.label = label, s.colour = colour, s.dashed = true;
  s.kind = PlotSeries::Kind::vertical;
  s.at = x;
  return s;
}

PlotSeries reference_line(const std::string& label, double y, double, double, const std::string& colour) {
  return horizontal_line(label, y, colour);
}

bool clip_segment(std::array<double, 2>& a, std::array<double, 2>& b, double x0, double x1, double y0, double y1) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  double t0 = 0, t1 = 1;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a[0] - x0, x1 - a[0], a[1] - y0, y1 - a[1]};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  const std::array<double, 2> start = a;
  if (t0 > 0) a = {start[0] + t0 * dx, start[1] + t0 * dy};
  if (t1 < 1) b = {start[0] + t1 * dx, start[1] + t1 * dy};
  return true;
}

std::vector<std::string> wrap_text(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::string line, word;
  std::istringstream in(text);
  while (in >> word) {
    if (!line.empty() && line.size() + 1 + word.size() > width) lines.push_back(line), line.clear();
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

int legend_rows(const Plot& plot, int width) { return layout_legend(plot, width - 68.0 - 14.0).rows; }

std::string svg_plot(const Plot& plot, int width, int height) {
  static std::atomic<int> counter{0};
  const int id = ++counter;
  const auto title_lines = wrap_text(plot.title, static_cast<std::size_t>(std::max(20, (width - 20) / 7)));
  const double left = 68, right = 14, top = 30 + 16.0 * static_cast<double>(title_lines.size() - 1);
  const double pw = width - left - right;
  const LegendLayout legend = layout_legend(plot, pw);
  const int rows = std::max(legend.rows, plot.legend_rows);
  const double ph = std::max(60.0, height - top - 48 - legend_row * rows);
  const double frame_bottom = top + ph;
  const double total_height = std::max<double>(height, frame_bottom + 44 + legend_row * rows);
  // Ranges: those of the series that set them (reference lines count), or
  // the plot's own; then widened and padded.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  auto take_x = [&](double x) {
    if (std::isfinite(x)) xmin = std::min(xmin, x), xmax = std::max(xmax, x);
  };
  auto take_y = [&](double y) {
    if (std::isfinite(y)) ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  };
  for (const auto& s : plot.series) {
    if (!s.sets_range) continue;
    if (s.kind == PlotSeries::Kind::horizontal)
      take_y(s.at);
    else if (s.kind == PlotSeries::Kind::vertical)
      take_x(s.at);
    else
      for (const auto& p : s.points) {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
        take_x(p[0]), take_y(p[1]);
      }
  }
  // Plain variables, not structured bindings: the lambdas below capture them.
  const auto xs = axis_span(plot.x_range ? *plot.x_range : std::make_pair(xmin, xmax), plot.min_x_span, true);
  const auto ys = axis_span(plot.y_range ? *plot.y_range : std::make_pair(ymin, ymax), plot.min_y_span, true);
  const double x0 = xs.first, x1 = xs.second, y0 = ys.first, y1 = ys.second;
  auto sx = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto sy = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" viewBox=\"0 0 " << width << " " << num(total_height)
    << "\" width=\"" << width << "\" height=\"" << num(total_height)
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<title>" << xml_escape(plot.title) << "</title>\n";
  o << "<rect width=\"" << width << "\" height=\"" << num(total_height) << "\" fill=\"#ffffff\"/>\n";
  o << "<defs><clipPath id=\"clip" << id << "\"><rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\""
    << num(pw) << "\" height=\"" << num(ph) << "\"/></clipPath></defs>\n";
  // Grid and ticks.
  const auto xt = nice_ticks(x0, x1), yt = nice_ticks(y0, y1);
  const auto xl = tick_labels(xt), yl = tick_labels(yt);
  o << "<g class=\"axis x\" stroke=\"#e3e3e3\">\n";
  for (double t : xt)
    o << "<line x1=\"" << num(sx(t)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(sx(t)) << "\" y2=\""
      << num(top + ph) << "\"/>\n";
  o << "</g>\n<g class=\"axis y\" stroke=\"#e3e3e3\">\n";
  for (double t : yt)
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(sy(t)) << "\" x2=\"" << num(left + pw) << "\" y2=\""
      << num(sy(t)) << "\"/>\n";
  o << "</g>\n<g class=\"ticks\" fill=\"#333333\">\n";
  for (std::size_t i = 0; i < xt.size(); ++i)
    o << "<text class=\"tick x\" x=\"" << num(sx(xt[i])) << "\" y=\"" << num(top + ph + 15)
      << "\" text-anchor=\"middle\">" << xl[i] << "</text>\n";
  for (std::size_t i = 0; i < yt.size(); ++i)
    o << "<text class=\"tick y\" x=\"" << num(left - 5) << "\" y=\"" << num(sy(yt[i]) + 4) << "\" text-anchor=\"end\">"
      << yl[i] << "</text>\n";
  o << "</g>\n";
  for (std::size_t i = 0; i < title_lines.size(); ++i)
    o << "<text class=\"title\" x=\"" << num(left + pw / 2) << "\" y=\"" << num(18 + 16.0 * static_cast<double>(i))
      << "\" text-anchor=\"middle\" font-size=\"13\">" << xml_escape(title_lines[i]) << "</text>\n";
  o << "<text class=\"label x\" x=\"" << num(left + pw / 2) << "\" y=\"" << num(frame_bottom + 31)
    << "\" text-anchor=\"middle\">" << xml_escape(plot.x_label) << "</text>\n";
  o << "<text class=\"label y\" transform=\"translate(14," << num(top + ph / 2)
    << ") rotate(-90)\" text-anchor=\"middle\">" << xml_escape(plot.y_label) << "</text>\n";
  // Series: reference lines, dashed curves, solid curves, then markers.
  auto rank = [](const PlotSeries& s) {
    if (s.kind == PlotSeries::Kind::horizontal || s.kind == PlotSeries::Kind::vertical) return 0;
    if (s.kind == PlotSeries::Kind::markers) return 3;
    return s.dashed ? 1 : 2;
  };
  std::vector<std::size_t> order(plot.series.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rank(plot.series[a]) < rank(plot.series[b]); });
  o << "<g clip-path=\"url(#clip" << id << ")\" fill=\"none\" stroke-width=\"1.6\">\n";
  for (std::size_t k : order) {
    const auto& s = plot.series[k];
    if (s.kind == PlotSeries::Kind::markers) continue;
    std::string d;
    const char* kind = "line";
    if (s.kind == PlotSeries::Kind::horizontal) {
      kind = "reference";
      if (s.at >= y0 && s.at <= y1)
        d = "M" + num(left) + " " + num(sy(s.at)) + " L" + num(left + pw) + " " + num(sy(s.at));
    } else if (s.kind == PlotSeries::Kind::vertical) {
      kind = "reference";
      if (s.at >= x0 && s.at <= x1)
        d = "M" + num(sx(s.at)) + " " + num(top) + " L" + num(sx(s.at)) + " " + num(top + ph);
    } else {
      const std::size_t group =
          s.points.size() > static_cast<std::size_t>(4 * pw) ? s.points.size() / static_cast<std::size_t>(2 * pw) : 1;
      const auto idx = thinned(s.points, group);
      bool pen = false;
      std::array<double, 2> last{0, 0};
      for (std::size_t j = 1; j < idx.size(); ++j) {
        std::array<double, 2> a = s.points[idx[j - 1]], b = s.points[idx[j]];
        if (!std::isfinite(a[0]) || !std::isfinite(a[1]) || !std::isfinite(b[0]) || !std::isfinite(b[1])) {
          pen = false;
          continue;
        }
        const std::array<double, 2> end = b;
        if (!clip_segment(a, b, x0, x1, y0, y1)) {
          pen = false;
          continue;
        }
        if (!pen || a != last) d += "M" + num(sx(a[0])) + " " + num(sy(a[1])) + " ";
        d += "L" + num(sx(b[0])) + " " + num(sy(b[1])) + " ";
        last = b;
        pen = b == end;
      }
    }
    o << "<path class=\"series\" data-kind=\"" << kind << "\" data-label=\"" << xml_escape(s.label) << "\" stroke=\""
      << s.colour << "\"" << (s.dashed ? " stroke-dasharray=\"6 4\" stroke-width=\"1.3\"" : " stroke-width=\"1.8\"")
      << " d=\"" << d << "\"/>\n";
  }
  o << "</g>\n";
  for (std::size_t k : order) {
    const auto& s = plot.series[k];
    if (s.kind != PlotSeries::Kind::markers) continue;
    o << "<g class=\"markers\" data-label=\"" << xml_escape(s.label) << "\">\n";
    for (std::size_t j = 0; j < s.points.size(); ++j) {
      const auto& p = s.points[j];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || p[0] < x0 || p[0] > x1 || p[1] < y0 || p[1] > y1) continue;
      const std::string tip = j < s.tooltips.size() ? "<title>" + xml_escape(s.tooltips[j]) + "</title>" : "";
      o << symbol_svg(s.symbol, sx(p[0]), sy(p[1]), 5, s.colour, tip) << "\n";
    }
    o << "</g>\n";
  }
  // The frame, over everything, with its data range for tests and readers.
  char range[200];
  std::snprintf(range, sizeof range, " data-x0=\"%.17g\" data-x1=\"%.17g\" data-y0=\"%.17g\" data-y1=\"%.17g\"", x0, x1,
                y0, y1);
  o << "<rect class=\"frame\" x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\""
    << num(ph) << "\"" << range << " fill=\"none\" stroke=\"#333333\"/>\n";
  // Legend, below the plot area: never over the data.
  const double ly = frame_bottom + 38;
  o << "<g class=\"legend\">\n<rect class=\"legend-box\" x=\"" << num(left) << "\" y=\"" << num(ly) << "\" width=\""
    << num(std::min(pw, legend.widest + 4)) << "\" height=\"" << num(legend_row * legend.rows + 4)
    << "\" fill=\"#ffffff\" stroke=\"#cccccc\"/>\n";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    const double x = left + 6 + legend.at[i].second, y = ly + 2 + legend_row * (legend.at[i].first + 0.5);
    if (s.kind == PlotSeries::Kind::markers)
      o << symbol_svg(s.symbol, x + legend_symbol / 2, y, 4, s.colour, "");
    else
      o << "<line x1=\"" << num(x) << "\" y1=\"" << num(y) << "\" x2=\"" << num(x + legend_symbol) << "\" y2=\""
        << num(y) << "\" stroke=\"" << s.colour << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>";
    o << "<text x=\"" << num(x + legend_symbol + 6) << "\" y=\"" << num(y + 4) << "\">" << xml_escape(s.label)
      << "</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace cfcert
