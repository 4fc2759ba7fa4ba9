#include "cfcert/io/simulation_report.hpp"

#include <charconv>

#include "cfcert/io/formats.hpp"
#include <cmath>

namespace cfcert {

using nlohmann::json;

std::string format_double(double x) {
  if (std::isnan(x)) return "nan";
  // Plain notation where it stays short ("0.0001", not "1e-04"); still the
  // shortest text that reads back as x.
  char buffer[64];
  const double a = std::fabs(x);
  const bool plain = x == 0 || (a >= 1e-5 && a < 1e15);
  const auto r = plain ? std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed)
                       : std::to_chars(buffer, buffer + sizeof buffer, x);
  return std::string(buffer, r.ptr);
}

CsvTraceWriter::CsvTraceWriter(std::ostream& out, bool enclosures, const ParameterSet* parameters)
    : out_(out), enclosures_(enclosures), parameters_(parameters) {
  if (enclosures_)
    out_ << "t,v_lo,v_hi,z_lo,z_hi,v_leader_lo,v_leader_hi,a_lo,a_hi,phase\n";
  else
    out_ << "t,v,z,v_leader,a,phase\n";
}

void CsvTraceWriter::write(const TraceRow& row) {
  auto put = [&](const Bounds& b, bool present) {
    if (enclosures_) {
      if (present) out_ << format_double(b.lo) << ',' << format_double(b.hi) << ',';
      else out_ << ",,";
    } else {
      if (present) out_ << format_double(b.lo);
      out_ << ',';
    }
  };
  out_ << format_double(row.t) << ',';
  put(row.v, true);
  put(row.z, true);
  put(row.v_leader, true);
  put(row.a, !row.final_row);
  if (row.undefined) out_ << "undefined";
  if (!row.final_row) {
    bool first = true;
    for (unsigned i = 0; i < 32; ++i) {
      if (!row.phases.contains(static_cast<Phase>(i))) continue;
      out_ << (first ? "" : "|") << (parameters_ ? phase_name(i, *parameters_) : to_string(static_cast<Phase>(i)));
      first = false;
    }
  }
  out_ << '\n';
}

namespace {
json optional_number(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }
}  // namespace

json summary_to_json(const SimulationSummary& s) {
  return json{
      {"steps", s.steps},
      {"peak_speed", s.peak_speed},
      {"peak_speed_time", s.peak_speed_time},
      {"min_speed", s.min_speed},
      {"min_speed_time", s.min_speed_time},
      {"min_spacing", s.min_spacing},
      {"min_spacing_time", s.min_spacing_time},
      {"max_accel", s.max_accel},
      {"max_decel", s.max_decel},
      {"max_decel_time", s.max_decel_time},
      {"max_jerk", s.max_jerk},
      {"max_jerk_time", s.max_jerk_time},
      {"braking_onset_time", optional_number(s.braking_onset_time)},
      {"braking_onset_spacing", optional_number(s.braking_onset_spacing)},
      {"braking_onset_speed", optional_number(s.braking_onset_speed)},
      {"safe_stopping_spacing_at_onset", optional_number(s.safe_stopping_spacing_at_onset)},
      {"stop_time", optional_number(s.stop_time)},
      {"stop_spacing", optional_number(s.stop_spacing)},
      {"stopping_distance", optional_number(s.stopping_distance)},
      {"time_to_stop", optional_number(s.time_to_stop)},
      {"backward_travel_time", optional_number(s.backward_travel_time)},
      {"comfort_spacing_violation_time", optional_number(s.comfort_spacing_violation_time)},
      {"minimum_spacing_violation_time", optional_number(s.minimum_spacing_violation_time)},
      {"final_time", s.final_time},
      {"final_speed", s.final_speed},
      {"final_spacing", s.final_spacing},
      {"max_width_speed", s.max_width_speed},
      {"max_width_spacing", s.max_width_spacing},
      {"wide_time", optional_number(s.wide_time)},
  };
}

json simulation_report(const Spec& spec, const SimulationSetup& setup, Arithmetic arithmetic,
                       const SimulationSummary& summary) {
  json status = {{"completed", summary.completed}};
  if (!summary.completed) {
    status["undefined_step"] = *summary.undefined_step;
    status["undefined_time"] = summary.undefined_time;
    status["reason"] = summary.diverged ? "diverged" : summary.overflowed ? "overflow" : to_string(summary.undefined_issue);
    status["certain"] = summary.undefined_certain;
  }
  json used = spec_to_json(spec);
  used["dt"] = to_exact_string(setup.dt);
  json sim = {{"v0", to_exact_string(setup.v0)}, {"z0", to_exact_string(setup.z0)},
              {"T", to_exact_string(setup.duration)}, {"stop_speed", to_exact_string(setup.stop_speed)}};
  if (model_info(setup.model, setup.parameters).has_disturbance) sim["dawdle"] = to_exact_string(setup.dawdle);
  used["simulation"] = sim;
  json out = format_header(simulation_report_format);
  out.update(json{{"command", "simulate"},
              {"arithmetic", to_string(arithmetic)},
              {"spec", used},
              {"status", status},
              {"summary", summary_to_json(summary)}});
  return out;
}

std::string summary_line(const SimulationSummary& s) {
  auto fixed = [](double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%.4g", x);
    return std::string(b);
  };
  auto opt = [&](const std::optional<double>& x, const char* unit) {
    return x ? fixed(*x) + " " + unit : std::string("none");
  };
  std::string line = "peak_speed=" + fixed(s.peak_speed) + " m/s" +
                     " min_spacing=" + fixed(s.min_spacing) + " m" +
                     " min_speed=" + fixed(s.min_speed) + " m/s" +
                     " max_decel=" + fixed(s.max_decel) + " m/s^2" +
                     " braking_onset_spacing=" + opt(s.braking_onset_spacing, "m") +
                     " stopping_distance=" + opt(s.stopping_distance, "m");
  if (s.wide_time) line += " | enclosures wider than 1e-6 from t=" + fixed(*s.wide_time) + " s";
  if (s.diverged)
    line += " | stopped at step " + std::to_string(*s.undefined_step) + " (t=" + fixed(s.undefined_time) + " s): " +
            (s.undefined_certain ? "the state left |v| <= 1e4 m/s, |z| <= 1e7 m (a discrete-time blow-up)"
                                 : "the enclosure grew past |v| <= 1e4 m/s, |z| <= 1e7 m (try --arithmetic qr)");
  else if (s.overflowed)
    line += " | stopped at step " + std::to_string(*s.undefined_step) + " (t=" + fixed(s.undefined_time) +
            " s): the next speed is not a finite double (an overflow in double arithmetic; --arithmetic interval or exact "
            "may evaluate it)";
  else if (!s.completed)
    line += " | stopped at step " + std::to_string(*s.undefined_step) + " (t=" + fixed(s.undefined_time) +
            " s): model " + (s.undefined_certain ? "undefined" : "possibly undefined") + ": " +
            to_string(s.undefined_issue);
  return line;
}

}  // namespace cfcert
