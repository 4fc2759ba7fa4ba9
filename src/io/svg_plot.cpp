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

std::string tick_text(double x, double step) {
  char buf[32];
  const int digits = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (std::fabs(x) < step * 1e-9) x = 0;
  if (std::fabs(x) >= 1e6 || (x != 0 && std::fabs(x) < 1e-4)) std::snprintf(buf, sizeof buf, "%.3g", x);
  else std::snprintf(buf, sizeof buf, "%.*f", std::min(digits, 6), x);
  return buf;
}

std::pair<double, double> widen(std::pair<double, double> r) {
  if (!std::isfinite(r.first) || !std::isfinite(r.second) || r.first > r.second) return {0, 1};
  if (r.first == r.second) return {r.first - 0.5, r.second + 0.5};
  return r;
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
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) out.push_back(t);
  return out;
}

PlotSeries reference_line(const std::string& label, double y, double x0, double x1, const std::string& colour) {
  return {label, {{x0, y}, {x1, y}}, colour, true};
}

std::string svg_plot(const Plot& plot, int width, int height) {
  static std::atomic<int> counter{0};
  const int id = ++counter;
  const double left = 68, right = 14, top = 30, bottom = 46;
  const double pw = width - left - right, ph = height - top - bottom;
  // Ranges: the data's, or the plot's own.
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& s : plot.series)
    for (const auto& p : s.points) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) continue;
      xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
      ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
    }
  // Plain variables, not structured bindings: the lambdas below capture them.
  const auto xs = widen(plot.x_range ? *plot.x_range : std::make_pair(xmin, xmax));
  const auto ys = widen(plot.y_range ? *plot.y_range : std::make_pair(ymin, ymax));
  const double x0 = xs.first, x1 = xs.second;
  double y0 = ys.first, y1 = ys.second;
  if (!plot.y_range) {  // a margin, so that curves do not run along the frame
    const double pad = 0.05 * (y1 - y0);
    y0 -= pad, y1 += pad;
  }
  auto sx = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto sy = [&](double y) { return top + (y1 - y) / (y1 - y0) * ph; };
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" viewBox=\"0 0 " << width << " " << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o << "<title>" << xml_escape(plot.title) << "</title>\n";
  o << "<rect width=\"" << width << "\" height=\"" << height << "\" fill=\"#ffffff\"/>\n";
  o << "<defs><clipPath id=\"clip" << id << "\"><rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\""
    << num(pw) << "\" height=\"" << num(ph) << "\"/></clipPath></defs>\n";
  // Grid and ticks.
  const auto xt = nice_ticks(x0, x1), yt = nice_ticks(y0, y1);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1;
  o << "<g class=\"axis x\" stroke=\"#dddddd\">\n";
  for (double t : xt)
    o << "<line x1=\"" << num(sx(t)) << "\" y1=\"" << num(top) << "\" x2=\"" << num(sx(t)) << "\" y2=\""
      << num(top + ph) << "\"/>\n";
  o << "</g>\n<g class=\"axis y\" stroke=\"#dddddd\">\n";
  for (double t : yt)
    o << "<line x1=\"" << num(left) << "\" y1=\"" << num(sy(t)) << "\" x2=\"" << num(left + pw) << "\" y2=\""
      << num(sy(t)) << "\"/>\n";
  o << "</g>\n<g class=\"ticks\" fill=\"#333333\">\n";
  for (double t : xt)
    o << "<text class=\"tick x\" x=\"" << num(sx(t)) << "\" y=\"" << num(top + ph + 15) << "\" text-anchor=\"middle\">"
      << tick_text(t, xstep) << "</text>\n";
  for (double t : yt)
    o << "<text class=\"tick y\" x=\"" << num(left - 5) << "\" y=\"" << num(sy(t) + 4) << "\" text-anchor=\"end\">"
      << tick_text(t, ystep) << "</text>\n";
  o << "</g>\n";
  o << "<rect x=\"" << num(left) << "\" y=\"" << num(top) << "\" width=\"" << num(pw) << "\" height=\"" << num(ph)
    << "\" fill=\"none\" stroke=\"#333333\"/>\n";
  o << "<text class=\"title\" x=\"" << num(left + pw / 2) << "\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">"
    << xml_escape(plot.title) << "</text>\n";
  o << "<text class=\"label x\" x=\"" << num(left + pw / 2) << "\" y=\"" << num(height - 8.0)
    << "\" text-anchor=\"middle\">" << xml_escape(plot.x_label) << "</text>\n";
  o << "<text class=\"label y\" transform=\"translate(14," << num(top + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
    << xml_escape(plot.y_label) << "</text>\n";
  // Series, thinned to about two points per pixel column.
  o << "<g clip-path=\"url(#clip" << id << ")\" fill=\"none\" stroke-width=\"1.6\">\n";
  for (const auto& s : plot.series) {
    const std::size_t stride = std::max<std::size_t>(1, s.points.size() / static_cast<std::size_t>(2 * pw));
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (i % stride != 0 && i + 1 != s.points.size()) continue;
      const auto& p = s.points[i];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
        pen = false;
        continue;
      }
      d += (pen ? "L" : "M") + num(sx(p[0])) + " " + num(sy(p[1])) + " ";
      pen = true;
    }
    o << "<path class=\"series\" data-label=\"" << xml_escape(s.label) << "\" stroke=\"" << s.colour << "\""
      << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " d=\"" << d << "\"/>\n";
  }
  o << "</g>\n";
  // Legend, top right inside the frame.
  const double lx = left + pw - 8, lh = 15;
  double longest = 0;
  for (const auto& s : plot.series) longest = std::max(longest, 6.2 * static_cast<double>(s.label.size()));
  o << "<g class=\"legend\">\n<rect x=\"" << num(lx - longest - 34) << "\" y=\"" << num(top + 6) << "\" width=\""
    << num(longest + 30) << "\" height=\"" << num(lh * static_cast<double>(plot.series.size()) + 6)
    << "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#bbbbbb\"/>\n";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const auto& s = plot.series[i];
    const double y = top + 6 + lh * (static_cast<double>(i) + 0.5) + 3;
    o << "<line x1=\"" << num(lx - longest - 28) << "\" y1=\"" << num(y) << "\" x2=\"" << num(lx - longest - 10)
      << "\" y2=\"" << num(y) << "\" stroke=\"" << s.colour << "\" stroke-width=\"2\""
      << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    o << "<text x=\"" << num(lx - longest - 6) << "\" y=\"" << num(y + 4) << "\">" << xml_escape(s.label) << "</text>\n";
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

}  // namespace cfcert
