// The report's figures (docs/report.md): which enclosure a trace figure is
// drawn from, plot layout (ticks, clipping, titles) and the grid picture.
#include <doctest/doctest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "cfcert/io/html_report.hpp"
#include "cfcert/io/svg_plot.hpp"

using namespace cfcert;

namespace {

// BDA-Newell at beta = 9.375 m/s^2, e = 0.001 s, from (30 m/s, 55 m): it
// stops at about 3.2 s, 9.375 mm/s backwards (the exact minimum speed is
// -e beta = -0.009375 m/s); boxes of intervals then grow without bound
// (150 m/s wide by 63 s), the QR method's stay narrow.
SimulationSetup blow_up_setup() {
  SimulationSetup s;
  s.model = ModelId::bda_newell;
  s.parameters.set(ParameterId::beta, *parse_rational("9.375"));
  s.dt = *parse_rational("0.001");
  s.duration = *parse_rational("63.202");
  s.v0 = Rational(30);
  s.z0 = Rational(55);
  return s;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a trace figure is drawn only from a narrow enclosure") {
  const SimulationSetup s = blow_up_setup();
  // The boxes blow up: the old figures came from these.
  const SimulationSummary boxes = simulate(s, Arithmetic::interval);
  REQUIRE(boxes.max_width_speed > 1);
  const TraceData t = trace_data(s);
  CHECK(t.narrow);
  CHECK(t.arithmetic == Arithmetic::qr);
  CHECK(t.summary.max_width_speed <= 1e-3);
  CHECK(t.summary.max_width_spacing <= 1e-3);
  CHECK(t.summary.min_speed == doctest::Approx(-0.009375).epsilon(1e-6));
  double lowest = 0;
  for (const auto& p : t.points) lowest = std::min(lowest, p.v);
  CHECK(lowest == doctest::Approx(-0.009375).epsilon(1e-6));
  CHECK(t.points.size() == 63203);
}

TEST_CASE("short runs fall back to exact rationals; a trace none keeps narrow is not plotted") {
  SimulationSetup s = blow_up_setup();
  s.duration = Rational(15);  // 15 000 steps: exact rationals may run
  TraceOptions strict;
  strict.max_width = 1e-13;  // no double interval enclosure stays this narrow; exact ones do
  const TraceData exact = trace_data(s, strict);
  CHECK(exact.narrow);
  CHECK(exact.arithmetic == Arithmetic::exact);

  strict.exact_steps = 1000;  // too long for exact rationals now
  const TraceData none = trace_data(s, strict);
  CHECK_FALSE(none.narrow);
  CHECK(none.points.empty());
  CHECK(none.csv.empty());
  CHECK(none.note.find("exact rationals not tried") != std::string::npos);
  CHECK(none.note.find("intervals: enclosures") != std::string::npos);
  const std::string html = six_panels(none, s.parameters, "blown up");
  CHECK(html.find("<svg") == std::string::npos);
  CHECK(html.find("class=\"no-plot\"") != std::string::npos);
  CHECK(html.find("exact rationals not tried") != std::string::npos);
  const std::string figure = six_panel_figure_svg(none, s.parameters, "blown up");
  CHECK(count(figure, "class=\"plot\"") == 0);
  CHECK(figure.find("Not plotted") != std::string::npos);
}

TEST_CASE("tick labels tell adjacent ticks apart, and a near-constant axis keeps a span") {
  // Around 7 with a tiny step: every label differs (not "7.000000" seven times).
  const auto ticks = nice_ticks(7 - 2e-4, 7 + 2e-4);
  const auto labels = tick_labels(ticks);
  REQUIRE(labels.size() >= 3);
  for (std::size_t i = 1; i < labels.size(); ++i) CHECK(labels[i] != labels[i - 1]);
  CHECK(tick_labels({-1e-5, 0, 1e-5}) == std::vector<std::string>{"-1e-5", "0", "1e-5"});
  CHECK(tick_labels({0, 0.5, 1, 1.5}) == std::vector<std::string>{"0", "0.5", "1.0", "1.5"});
  CHECK(tick_labels({-200, -100, 0, 100}) == std::vector<std::string>{"-200", "-100", "0", "100"});

  // A constant series with a minimum span: the axis spans it, centred.
  Plot pl{"flat", "z (m)", "v (m/s)", {}, {}, {}};
  PlotSeries flat;
  flat.label = "v(z)";
  flat.points = {{7, 0}, {7 + 1e-12, -4e-12}, {7 + 2e-12, 0}};
  pl.series.push_back(flat);
  pl.min_x_span = 0.04, pl.min_y_span = 0.003;
  const std::string svg = svg_plot(pl);
  std::smatch m;
  REQUIRE(std::regex_search(
      svg, m, std::regex("data-x0=\"([^\"]+)\" data-x1=\"([^\"]+)\" data-y0=\"([^\"]+)\" data-y1=\"([^\"]+)\"")));
  CHECK(std::stod(m[2]) - std::stod(m[1]) >= 0.04);
  CHECK(std::stod(m[4]) - std::stod(m[3]) >= 0.003);
  CHECK(svg.find(">7.000000<") == std::string::npos);
}

TEST_CASE("clip_segment keeps the part inside the frame") {
  std::array<double, 2> a{-1, 0.5}, b{2, 0.5};
  REQUIRE(clip_segment(a, b, 0, 1, 0, 1));
  CHECK(a[0] == 0);
  CHECK(b[0] == 1);
  std::array<double, 2> c{-1, -1}, e{-0.5, 2};
  CHECK_FALSE(clip_segment(c, e, 0, 1, 0, 1));
  std::array<double, 2> f{0.2, 0.2}, g{0.8, 0.8};
  REQUIRE(clip_segment(f, g, 0, 1, 0, 1));
  CHECK(f[0] == 0.2);
  CHECK(g[1] == 0.8);
}

TEST_CASE("a long figure title is wrapped, never cut") {
  SimulationSetup s = blow_up_setup();
  s.duration = Rational(1);
  const TraceData t = trace_data(s);
  std::string long_title;
  for (int i = 0; i < 30; ++i) long_title += "word" + std::to_string(i) + " ";
  long_title += "last";
  const std::string svg = six_panel_figure_svg(t, s.parameters, long_title);
  const std::regex line("<text class=\"figure-title\"[^>]*>([^<]*)</text>");
  std::string joined;
  int lines = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), line); it != std::sregex_iterator(); ++it) {
    const std::string text = (*it)[1];
    CHECK(text.size() <= 100);
    joined += (joined.empty() ? "" : " ") + text;
    ++lines;
  }
  CHECK(lines >= 2);
  CHECK(joined == long_title);
  CHECK(svg.find("...") == std::string::npos);
}

TEST_CASE("the grid picture draws the initial set over W, with a legend") {
  GridResult g;
  g.v = {Rational(0), Rational(4)};
  g.z = {Rational(0), Rational(8)};
  g.invariant = {{0, 2, 0, 4}, {2, 4, 0, 8}};
  g.leaves = 4;
  GridPicture extra;
  InitialSet box;
  box.kind = InitialKind::box;
  box.v = {Rational(1), Rational(3)};
  box.z = {Rational(1), Rational(3)};
  extra.initial = box;
  std::string title;
  for (int i = 0; i < 20; ++i) title += "long title ";
  const std::string svg = grid_invariant_svg(g, title, extra);
  CHECK(svg.find("class=\"initial-set\"") != std::string::npos);
  CHECK(svg.find("class=\"legend\"") != std::string::npos);
  CHECK(svg.find("initial set (box)") != std::string::npos);
  CHECK(svg.find("W: 2 cells of 4") != std::string::npos);
  CHECK(count(svg, "class=\"title\"") >= 2);  // wrapped to the picture's width
}
