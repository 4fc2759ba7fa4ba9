#include "cfcert/io/region_report.hpp"

#include <cmath>
#include <sstream>

#include "cfcert/io/certify_report.hpp"
#include "cfcert/io/formats.hpp"
#include "cfcert/io/readable.hpp"
#include "cfcert/io/xml.hpp"

namespace cfcert {

namespace {
using nlohmann::json;

json range_json(const Range& r) { return {{"min", to_exact_string(r.lo)}, {"max", to_exact_string(r.hi)}}; }

const char* colour_of(Verdict v) {
  switch (v) {
    case Verdict::certified: return "#2ca02c";
    case Verdict::violated: return "#d62728";
    case Verdict::inconclusive: return "#bbbbbb";
  }
  return "#bbbbbb";
}

std::string name_of(const CertifyProblem& p, std::size_t k) {
  return variable_name(p, first_parameter_var + static_cast<int>(k));
}
std::string unit_of(const CertifyProblem& p, std::size_t k) {
  const std::string u = variable_unit(p, first_parameter_var + static_cast<int>(k));
  return u == "1" ? "" : " (" + u + ")";
}
const Rational& witness_value(const Region& r, std::size_t k) { return r.witness_point[k]; }
bool has_witness(const Region& r) { return r.witness_point.size() == r.box.size() && !r.box.empty(); }

// The share of the parameter box's volume in each verdict.
json areas(const PrincipleRegions& pr) {
  double total = 1, by[3] = {0, 0, 0};
  for (std::size_t k = 0; k < pr.problem.ranged.size(); ++k) {
    const Range& d = pr.problem.domain[static_cast<std::size_t>(first_parameter_var) + k];
    total *= to_nearest_double(d.hi - d.lo);
  }
  for (const Region& r : pr.result.regions) {
    double v = 1;
    for (const Range& side : r.box) v *= to_nearest_double(side.hi - side.lo);
    by[static_cast<int>(r.verdict)] += v;
  }
  return {{"certified", by[0] / total}, {"violated", by[1] / total}, {"inconclusive", by[2] / total}};
}
}  // namespace

Verdict paving_verdict(const RegionResult& r) {
  bool all = true;
  for (const Region& x : r.regions) {
    if (x.verdict == Verdict::violated) return Verdict::violated;
    all = all && x.verdict == Verdict::certified;
  }
  return all ? Verdict::certified : Verdict::inconclusive;
}

json region_report(const Spec& spec, const std::vector<PrincipleRegions>& principles) {
  json out = format_header(region_report_format);
  out["spec"] = spec_to_json(spec);
  json list = json::array();
  Verdict overall = Verdict::certified;
  for (const auto& pr : principles) {
    const CertifyProblem& p = pr.problem;
    json names = json::array(), resolution = json::object();
    for (std::size_t k = 0; k < p.ranged.size(); ++k) {
      names.push_back(name_of(p, k));
      resolution[name_of(p, k)] = to_exact_string(pr.options.resolution[k]);
    }
    json regions = json::array();
    for (const Region& r : pr.result.regions) {
      json box = json::object();
      for (std::size_t k = 0; k < r.box.size(); ++k) box[name_of(p, k)] = range_json(r.box[k]);
      json entry = {{"box", box}, {"verdict", to_string(r.verdict)}, {"boxes", r.boxes}};
      if (has_witness(r)) {
        json at = json::object();
        for (std::size_t k = 0; k < r.box.size(); ++k) at[name_of(p, k)] = to_exact_string(witness_value(r, k));
        entry["witness"] = at;
      }
      if (r.witness) entry["counterexample"] = counterexample_to_json(p, *r.witness);
      if (r.trace) {
        AllTimeReport a;
        a.result.verdict = Verdict::violated;
        a.result.method = "trace";
        a.result.violation = r.trace;
        entry["trace"] = all_time_json(at_parameter_point(with_parameter_box(p, r.box), r.witness_point), a)["violation"];
      }
      if (r.traces) entry["traces"] = r.traces;
      if (r.verdict == Verdict::inconclusive) entry["reason"] = r.reason;
      regions.push_back(entry);
    }
    json transitions = json::array();
    for (const VerdictChange& t : pr.result.transitions)
      transitions.push_back({{"from", to_string(t.from)}, {"to", to_string(t.to)}, {"within", range_json(t.within)}});
    const Verdict v = paving_verdict(pr.result);
    if (v == Verdict::violated || (v == Verdict::inconclusive && overall == Verdict::certified)) overall = v;
    list.push_back({{"id", principle_info(p.principle).name},
                    {"formula", principle_info(p.principle).formula},
                    {"parameters", names},
                    {"resolution", resolution},
                    {"verdict", to_string(v)},
                    {"regions", regions},
                    {"transitions", transitions},
                    {"area", areas(pr)},
                    {"budget_spent", pr.result.budget_spent},
                    {"seconds", pr.result.seconds}});
  }
  out["verdict"] = to_string(overall);
  out["exit_code"] = overall == Verdict::certified ? 0 : overall == Verdict::violated ? 1 : 3;
  out["principles"] = list;
  return out;
}

std::string region_csv(const std::vector<PrincipleRegions>& principles) {
  std::ostringstream out;
  std::size_t most = 0;
  for (const auto& pr : principles) most = std::max(most, pr.problem.ranged.size());
  out << "principle,verdict";
  for (std::size_t k = 1; k <= most; ++k)
    out << ",parameter_" << k << ",min_" << k << ",max_" << k << ",witness_" << k;
  out << "\n";
  for (const auto& pr : principles)
    for (const Region& r : pr.result.regions) {
      out << principle_info(pr.problem.principle).name << "," << to_string(r.verdict);
      for (std::size_t k = 0; k < most; ++k) {
        if (k >= r.box.size()) {
          out << ",,,,";
          continue;
        }
        out << "," << name_of(pr.problem, k) << "," << to_exact_string(r.box[k].lo) << "," << to_exact_string(r.box[k].hi)
            << "," << (has_witness(r) ? to_exact_string(witness_value(r, k)) : "");
      }
      out << "\n";
    }
  return out.str();
}

std::string region_svg(const std::vector<PrincipleRegions>& principles) {
  // One panel per principle, stacked: a bar (one parameter) or a plane.
  const double width = 640, left = 70, right = 20, bar_height = 28, plane_height = 320;
  std::ostringstream body;
  double y = 30;
  body << "<text x=\"" << left << "\" y=\"18\" class=\"title\">Parameter regions: certified "
       << "<tspan fill=\"#2ca02c\">&#9632;</tspan>, violated <tspan fill=\"#d62728\">&#9632;</tspan> (witness &#215;),"
       << " inconclusive <tspan fill=\"#bbbbbb\">&#9632;</tspan>; the defaults &#9671;</text>\n";
  for (const auto& pr : principles) {
    const CertifyProblem& p = pr.problem;
    const std::size_t dims = p.ranged.size();
    const Range& dx = p.domain[static_cast<std::size_t>(first_parameter_var)];
    const double x0 = to_nearest_double(dx.lo), x1 = to_nearest_double(dx.hi);
    const double plot_w = width - left - right;
    const auto sx = [&](const Rational& q) { return left + (to_nearest_double(q) - x0) / (x1 - x0) * plot_w; };
    std::string heading = principle_info(p.principle).name;
    for (std::size_t k = 2; k < dims; ++k)
      heading += ", " + name_of(p, k) + " in [" + readable(p.domain[static_cast<std::size_t>(first_parameter_var) + k].lo) +
                 ", " + readable(p.domain[static_cast<std::size_t>(first_parameter_var) + k].hi) + "] (projected)";
    body << "<text x=\"" << left << "\" y=\"" << y + 14 << "\" class=\"heading\">" << xml_escape(heading) << "</text>\n";
    y += 22;
    const double h = dims == 1 ? bar_height : plane_height;
    double y0 = 0, y1 = 1;
    if (dims >= 2) {
      const Range& dy = p.domain[static_cast<std::size_t>(first_parameter_var) + 1];
      y0 = to_nearest_double(dy.lo), y1 = to_nearest_double(dy.hi);
    }
    const auto sy = [&](const Rational& q) { return y + h - (to_nearest_double(q) - y0) / (y1 - y0) * h; };
    body << "<g class=\"regions\">\n";
    for (const Region& r : pr.result.regions) {
      const double rx = sx(r.box[0].lo), rw = std::max(0.5, sx(r.box[0].hi) - rx);
      const double ry = dims == 1 ? y : sy(r.box[1].hi), rh = dims == 1 ? h : std::max(0.5, sy(r.box[1].lo) - ry);
      body << "<rect x=\"" << rx << "\" y=\"" << ry << "\" width=\"" << rw << "\" height=\"" << rh << "\" fill=\""
           << colour_of(r.verdict) << "\" data-verdict=\"" << to_string(r.verdict) << "\"><title>";
      for (std::size_t k = 0; k < r.box.size(); ++k)
        body << (k ? ", " : "") << xml_escape(name_of(p, k)) << " [" << to_exact_string(r.box[k].lo) << ", "
             << to_exact_string(r.box[k].hi) << "]";
      body << ": " << to_string(r.verdict) << "</title></rect>\n";
    }
    body << "</g>\n<g class=\"witnesses\">\n";
    for (const Region& r : pr.result.regions) {
      if (!has_witness(r)) continue;
      const double wx = sx(witness_value(r, 0)), wy = dims == 1 ? y + h / 2 : sy(witness_value(r, 1));
      body << "<path d=\"M" << wx - 3 << " " << wy - 3 << " l6 6 m0 -6 l-6 6\" stroke=\"#000\" stroke-width=\"1\"><title>witness ";
      for (std::size_t k = 0; k < r.box.size(); ++k)
        body << (k ? ", " : "") << xml_escape(name_of(p, k)) << " = " << to_exact_string(witness_value(r, k));
      body << "</title></path>\n";
    }
    body << "</g>\n";
    // The parameter table's default values, where the box holds them.
    {
      const ParameterSet defaults;
      bool inside = true;
      std::vector<Rational> at;
      for (std::size_t k = 0; k < dims; ++k) {
        const Rational& d = defaults[p.ranged[k]];
        const Range& side = p.domain[static_cast<std::size_t>(first_parameter_var) + k];
        inside = inside && !(d < side.lo) && !(side.hi < d);
        at.push_back(d);
      }
      if (inside && dims >= 1) {
        const double dx_ = sx(at[0]), dy_ = dims == 1 ? y + h / 2 : sy(at[1]);
        body << "<path class=\"default\" d=\"M" << dx_ << " " << dy_ - 5 << " l5 5 l-5 5 l-5 -5 z\" fill=\"#fff\" "
             << "stroke=\"#000\" stroke-width=\"1.2\"><title>the defaults: ";
        for (std::size_t k = 0; k < dims; ++k) body << (k ? ", " : "") << xml_escape(name_of(p, k)) << " = " << to_exact_string(at[k]);
        body << "</title></path>\n";
      }
    }
    for (const VerdictChange& t : pr.result.transitions) {
      const double a = sx(t.within.lo), b = sx(t.within.hi);
      body << "<rect class=\"transition\" x=\"" << a - 1 << "\" y=\"" << y - 4 << "\" width=\"" << std::max(2.0, b - a + 2)
           << "\" height=\"" << h + 8 << "\" fill=\"none\" stroke=\"#000\" stroke-dasharray=\"3 2\"><title>"
           << to_string(t.from) << " to " << to_string(t.to) << " within [" << to_exact_string(t.within.lo) << ", "
           << to_exact_string(t.within.hi) << "]</title></rect>\n";
    }
    // Axes: the ends of each range.
    body << "<rect x=\"" << left << "\" y=\"" << y << "\" width=\"" << plot_w << "\" height=\"" << h
         << "\" fill=\"none\" stroke=\"#333\"/>\n";
    body << "<text x=\"" << left << "\" y=\"" << y + h + 14 << "\" class=\"tick\">" << readable(dx.lo) << "</text>\n";
    body << "<text x=\"" << left + plot_w << "\" y=\"" << y + h + 14 << "\" class=\"tick\" text-anchor=\"end\">"
         << readable(dx.hi) << "</text>\n";
    body << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << y + h + 14 << "\" class=\"label\" text-anchor=\"middle\">"
         << xml_escape(name_of(p, 0) + unit_of(p, 0)) << "</text>\n";
    if (dims >= 2) {
      const Range& dy = p.domain[static_cast<std::size_t>(first_parameter_var) + 1];
      body << "<text x=\"" << left - 6 << "\" y=\"" << y + h << "\" class=\"tick\" text-anchor=\"end\">" << readable(dy.lo)
           << "</text>\n";
      body << "<text x=\"" << left - 6 << "\" y=\"" << y + 10 << "\" class=\"tick\" text-anchor=\"end\">" << readable(dy.hi)
           << "</text>\n";
      body << "<text x=\"14\" y=\"" << y + h / 2 << "\" class=\"label\" text-anchor=\"middle\" transform=\"rotate(-90 14 "
           << y + h / 2 << ")\">" << xml_escape(name_of(p, 1) + unit_of(p, 1)) << "</text>\n";
    }
    y += h + 34;
  }
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << y << "\" viewBox=\"0 0 "
      << width << " " << y << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
      << "<style>.title{font-size:13px}.heading{font-weight:bold}.tick{fill:#333}</style>\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n"
      << body.str() << "</svg>\n";
  return out.str();
}

}  // namespace cfcert
