#include "commands.hpp"
#include "progress.hpp"
#include "cfcert/util/edit_distance.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/diagram.hpp"
#include "cfcert/engine/equilibria.hpp"
#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/certificate.hpp"
#include "cfcert/io/certify_report.hpp"
#include "cfcert/io/readable.hpp"
#include "cfcert/io/atomic_file.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/io/formats.hpp"
#include "cfcert/io/html_report.hpp"
#include "cfcert/io/junit.hpp"
#include "cfcert/io/region_report.hpp"
#include "cfcert/io/simulation_report.hpp"
#include "cfcert/model/builtin_formulas.hpp"
#include "cfcert/model/sumo_models.hpp"
#include "cfcert/io/sumo.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/model/models.hpp"

namespace cfcert::cli {

namespace {

// Refuses, before any work, an output that is an input, the same file as
// another output, or not a regular file (a device, a FIFO, a folder) or
// not writable: with --json X --csv X one would destroy the other, and
// /dev/null or a read-only file would be replaced by a regular file.
void guard_outputs(const std::vector<std::string>& inputs, const std::vector<std::pair<const char*, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::string>> taken;  // target, what holds it
  for (const auto& in : inputs)
    if (!in.empty()) taken.push_back({output_target(in), "the input " + in});
  for (const auto& [option, path] : outputs) {
    if (path.empty() || path == "-") continue;
    const std::string target = output_target(path);
    for (const auto& [t, what] : taken)
      if (t == target) throw InputError("command line", option, "an output that is not " + what, path);
    try {
      check_output_file(target);
    } catch (const IoError& e) {
      throw InputError("command line", option, "a regular file that may be written, or a new one", e.what());
    }
    taken.push_back({target, std::string("the output of ") + option});
  }
}

int code(ExitCode c) { return static_cast<int>(c); }

std::string parameter_lines(const std::vector<ParameterId>& ids, const char* indent) {
  std::ostringstream out;
  for (ParameterId id : ids) {
    const ParameterInfo& p = parameter_info(id);
    char line[256];
    std::snprintf(line, sizeof line, "%s%-13s %-7s default %-5s %-6s range %-18s %s\n", indent, p.name,
                  p.symbol, p.default_text, p.unit, range_text(p).c_str(), p.description);
    out << line;
  }
  return out.str();
}

std::vector<ParameterId> all_parameters() {
  std::vector<ParameterId> ids;
  for (const auto& p : parameter_table()) ids.push_back(p.id);
  return ids;
}

std::string simulate_footer() {
  std::ostringstream out;
  out << "\nParameters (--set NAME=VALUE; exact decimals or fractions such as 100/3):\n"
      << parameter_lines(all_parameters(), "  ") << "\nSettings (--set NAME=VALUE):\n";
  for (const auto& s : setting_table()) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-13s %-6s default %-11s range %-18s %s\n", s.name, s.unit, s.default_text,
                  setting_range_text(s).c_str(), s.meaning);
    out << line;
  }
  out << "\nModels: ";
  for (const auto& m : model_table()) out << m.name << (&m == &model_table().back() ? "\n" : ", ");
  out << "Exit codes: 0 ran to the end, 2 bad input, 4 cannot write a file,\n"
         "            5 the model became undefined at a state of the run.\n";
  return out.str();
}

int models_command(const std::string& formula_of) {
  if (!formula_of.empty()) {
    if (const char* text = sumo_model_text(formula_of)) {
      std::cout << text;
      return code(ExitCode::ok);
    }
    const ModelInfo* m = find_model(formula_of);
    if (!m) {
      std::string names;
      for (const auto& row : model_table()) names += std::string(names.empty() ? "" : ", ") + row.name;
      for (const auto& row : sumo_model_names()) names += ", " + row;
      throw InputError("command line", "--formula", "a built-in model name (" + names + ")", "\"" + formula_of + "\"");
    }
    std::cout << builtin_formula(m->id);
    return code(ExitCode::ok);
  }
  for (const auto& m : model_table()) {
    std::cout << m.name << ": " << m.title << "\n  " << m.equation << "\n";
    std::cout << parameter_lines(m.parameters, "    ");
    std::cout << "  phases:";
    for (Phase p : m.phases) std::cout << ' ' << to_string(p);
    if (m.has_disturbance) std::cout << "\n  disturbance: dawdle (eta in [0, 1], --set dawdle=...)";
    std::cout << "\n\n";
  }
  for (const auto& name : sumo_model_names()) {
    const Spec spec = default_spec(name);
    const CustomModel& cm = *spec.parameters.custom();
    std::cout << name << ": " << cm.info.title << "\n  a formula (cfcert models --formula " << name
              << "; docs/sumo.md); SUMO's defaults:";
    for (const auto& [parameter, value] : sumo_table_defaults(name)) std::cout << ' ' << parameter << '=' << value;
    for (std::size_t i = 0; i < cm.source.parameters.size(); ++i)
      std::cout << ' ' << cm.source.parameters[i].name << '=' << to_exact_string(spec.parameters.own()[i]);
    std::cout << "\n\n";
  }
  return code(ExitCode::ok);
}

struct SimulateOptions {
  std::string spec_path;
  std::string model;
  std::vector<std::string> assignments;
  std::string csv, json, figure;
  std::string arithmetic = "double";
};

int simulate_command(const SimulateOptions& o) {
  if (o.spec_path.empty() == o.model.empty())
    throw InputError("command line", "simulate", "either a spec file or --model NAME (exactly one)");
  guard_outputs({o.spec_path}, {{"--json", o.json}, {"--csv", o.csv}, {"--figure", o.figure}});
  Spec spec = o.spec_path.empty() ? default_spec(o.model) : read_spec_file(o.spec_path);
  for (const auto& a : o.assignments) apply_assignment(spec, a);
  require_parameter_values(spec, "simulate");
  const SimulationSetup setup = simulation_setup(spec);
  Arithmetic arithmetic = Arithmetic::double_precision;
  if (o.arithmetic == "interval") arithmetic = Arithmetic::interval;
  else if (o.arithmetic == "qr") arithmetic = Arithmetic::qr;
  else if (o.arithmetic == "exact") arithmetic = Arithmetic::exact;

  std::unique_ptr<AtomicFile> csv_file;
  std::unique_ptr<CsvTraceWriter> csv;
  SimulationCallbacks callbacks;
  if (!o.csv.empty()) {
    csv_file = std::make_unique<AtomicFile>(o.csv);
    csv = std::make_unique<CsvTraceWriter>(csv_file->stream(), arithmetic != Arithmetic::double_precision, &spec.parameters);
  }
  TraceData figure;
  if (csv || !o.figure.empty())
    callbacks.row = [&](const TraceRow& r) {
      if (csv) csv->write(r);
      if (!o.figure.empty()) figure.points.push_back({r.t, r.v.mid(), r.z.mid(), r.final_row ? 0.0 : r.a.mid()});
    };
  const bool show_progress = ::isatty(STDERR_FILENO);
  if (show_progress) {
    auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
    callbacks.progress = [last](std::uint64_t done, std::uint64_t total) {
      const auto now = std::chrono::steady_clock::now();
      if (done < total && now - *last < std::chrono::milliseconds(200)) return;
      *last = now;
      std::fprintf(stderr, "\rsimulate: step %llu of %llu", static_cast<unsigned long long>(done),
                   static_cast<unsigned long long>(total));
      if (done >= total) std::fputc('\n', stderr);
      std::fflush(stderr);
    };
  }
  const SimulationSummary summary = simulate(setup, arithmetic, callbacks);
  if (show_progress && !summary.completed) std::fputc('\n', stderr);
  if (!o.json.empty())
    write_file_atomically(o.json, simulation_report(spec, setup, arithmetic, summary).dump(2) + "\n");
  if (csv_file) csv_file->commit();
  if (!o.figure.empty()) {
    const std::string title = spec.description.empty() ? std::string(model_info(setup.model, setup.parameters).name) : spec.description;
    write_file_atomically(o.figure, six_panel_figure_svg(figure, setup.parameters, title));  // long titles wrap
  }
  (o.json == "-" ? std::cerr : std::cout) << model_info(setup.model, setup.parameters).name << ": " << summary_line(summary) << "\n";
  return code(summary.completed ? ExitCode::ok : ExitCode::undefined);
}

struct CertifyOptions {
  std::vector<std::string> spec_paths;
  std::string spec_path;  // the one being certified
  std::string model;
  std::string sumo;  // FILE#VTYPE: a SUMO vType instead of a spec (docs/sumo.md)
  std::vector<std::string> assignments;
  std::vector<std::string> principles;
  std::string json;
  std::string traces;  // directory for the CSV of violating traces
  std::string certificate;
  std::string junit;
  std::string report;  // directory for the HTML report
  std::optional<std::uint64_t> max_boxes;
  std::optional<int> max_depth;
  std::optional<double> time_limit;
  unsigned threads = 0;
  bool progress = true;  // on a terminal
  std::vector<std::string> computing_options;  // as given, outputs and specs left out (for the report)
};

// The options of `cfcert certify ...` that change what is computed, as
// given: every word after the command but the spec paths, --model NAME and
// the output options with their values.
std::vector<std::string> computing_options(int argc, char** argv, const std::vector<std::string>& spec_paths) {
  static const std::vector<std::string> outputs = {"--json", "--report", "--certificate", "--junit", "--traces", "--model"};
  static const std::vector<std::string> valued = {"--set", "--principle", "--max-boxes", "--max-depth", "--time-limit",
                                                  "--threads"};
  std::vector<std::string> out;
  for (int i = 2; i < argc; ++i) {
    const std::string w = argv[i];
    const auto is = [&](const std::vector<std::string>& names) {
      return std::find(names.begin(), names.end(), w) != names.end();
    };
    const auto assigned = [&](const std::vector<std::string>& names) {
      return std::any_of(names.begin(), names.end(), [&](const std::string& n) { return w.rfind(n + "=", 0) == 0; });
    };
    if (is(outputs)) {
      ++i;  // and its value
    } else if (assigned(outputs)) {
    } else if (is(valued)) {
      out.push_back(w);
      if (i + 1 < argc) out.push_back(argv[++i]);
    } else if (w.rfind("--", 0) == 0) {
      out.push_back(w);  // --no-progress, --opt=value
    } else if (std::find(spec_paths.begin(), spec_paths.end(), w) == spec_paths.end()) {
      out.push_back(w);
    }
  }
  // --no-progress changes nothing computed.
  out.erase(std::remove(out.begin(), out.end(), std::string("--no-progress")), out.end());
  return out;
}

// One spec (or --model); its JUnit test cases go to *suite.
// The spec of a SUMO vType (FILE#VTYPE), its warnings on standard error.
Spec sumo_spec(const std::string& reference, const std::string& option, const std::vector<std::string>& assignments) {
  SumoImportOptions options = parse_sumo_reference(reference, option);
  // The step: a --set dt= is SUMO's --step-length (validate_spec then asks
  // whether the IDM's sub-steps fit it).
  options.check_substeps = false;
  for (const auto& a : assignments)
    if (a.rfind("dt=", 0) == 0)
      if (const auto q = parse_rational(a.substr(3)); q && Rational(0) < *q) options.step_length = *q;
  const SumoImport imported = import_sumo_vtype(options);
  for (const auto& w : imported.warnings) std::cerr << "cfcert: warning: " << reference << ": " << w << "\n";
  return parse_spec(parse_exact_json(imported.spec.dump(), reference));
}

struct SumoOptions {
  std::string file, vtype, out, spec_path, id = "cfcert";
  std::string step_length = "1", lane_speed;
};

int sumo_import_command(const SumoOptions& o) {
  SumoImportOptions options;
  options.file = o.file;
  options.vtype_id = o.vtype;
  const auto number = [](const std::string& text, const char* option) {
    const auto q = parse_rational(text);
    if (!q || !(Rational(0) < *q) || Rational(1000) < *q)
      throw InputError("command line", option, "a decimal number in (0, 1000]", "\"" + text + "\"");
    return *q;
  };
  options.step_length = number(o.step_length, "--step-length");
  if (!o.lane_speed.empty()) options.lane_speed = number(o.lane_speed, "--lane-speed");
  const SumoImport imported = import_sumo_vtype(options);
  for (const auto& w : imported.warnings) std::cerr << "cfcert: warning: " << o.file << "#" << o.vtype << ": " << w << "\n";
  // What is written must read back as a spec: parsed here before it is written.
  const std::string text = imported.spec.dump(2) + "\n";
  (void)parse_spec(parse_exact_json(text, o.file + "#" + o.vtype));
  if (o.out.empty() || o.out == "-") std::cout << text;
  else write_file_atomically(o.out, text);
  return code(ExitCode::ok);
}

int sumo_export_command(const SumoOptions& o) {
  const Spec spec = read_spec_file(o.spec_path);
  validate_spec(spec);
  std::optional<Rational> lane_speed;
  if (!o.lane_speed.empty()) {
    lane_speed = parse_rational(o.lane_speed);
    if (!lane_speed || !(Rational(0) < *lane_speed) || Rational(1000) < *lane_speed)
      throw InputError("command line", "--lane-speed", "a decimal number in (0, 1000]", "\"" + o.lane_speed + "\"");
  }
  const std::string xml = export_sumo_vtype(spec, o.id, lane_speed);
  if (o.out.empty() || o.out == "-") std::cout << xml;
  else write_file_atomically(o.out, xml);
  return code(ExitCode::ok);
}

struct AuditOptions {
  std::string file, spec_path, sumo, json, report;
  std::vector<std::string> assignments, principles;
};

int audit_command(const AuditOptions& o) {
  if (o.spec_path.empty() == o.sumo.empty())
    throw InputError("command line", "audit", "the vehicles' parameters: --spec SPEC or --sumo FILE#VTYPE (exactly one)");
  Spec spec = o.sumo.empty() ? read_spec_file(o.spec_path) : sumo_spec(o.sumo, "--sumo", o.assignments);
  for (const auto& a : o.assignments) apply_assignment(spec, a);
  validate_spec(spec);
  if (!spec.parameter_ranges.empty())
    throw InputError(spec.source, "/parameters/" + std::string(parameter_info(spec.parameter_ranges.begin()->first).name),
                     "one value per parameter for an audit (give one with --set)", "a range");
  std::vector<PrincipleId> principles;
  for (const auto& name : o.principles) {
    const PrincipleId id = parse_principle_name("command line", "--principle", name);
    const auto& audited = audited_principles();
    if (std::find(audited.begin(), audited.end(), id) == audited.end())
      throw InputError("command line", "--principle", "a principle data can show (not an objective or well-definedness)", name);
    principles.push_back(id);
  }
  guard_outputs({o.file}, {{"--json", o.json}});
  if (!o.report.empty() && std::filesystem::exists(o.report) && !std::filesystem::is_directory(o.report))
    throw InputError("command line", "--report", "a folder for the report", o.report + ", a file");
  Auditor auditor(spec.parameters, principles);
  const auto step = [&](const std::string& time, std::vector<ObservedVehicle>& vehicles) { auditor.step(time, vehicles); };
  const auto started = std::chrono::steady_clock::now();
  const bool csv = o.file.size() >= 4 && o.file.substr(o.file.size() - 4) == ".csv";
  if (csv) read_trajectory_csv(o.file, step);
  else read_fcd(o.file, step);
  const AuditResult r = auditor.finish();
  if (r.vehicle_steps == 0) throw InputError(o.file, csv ? "line 1" : "/fcd-export", "a recording of at least one vehicle", "none");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::ostream& text = o.json == "-" ? std::cerr : std::cout;
  text << "audit " << o.file << ": " << r.steps << " output steps, " << r.vehicle_steps << " vehicle-steps ("
       << r.followed_steps << " behind a leader on the lane), parameters of "
       << (o.sumo.empty() ? o.spec_path : o.sumo) << "\n";
  text << std::left << std::setw(24) << "principle" << std::setw(10) << "verdict" << std::setw(16) << "pairs violating"
       << std::setw(12) << "violations" << "worst (margin, vehicle behind leader, t)\n";
  bool any = false;
  std::vector<std::pair<PrincipleId, std::string>> report_lines;
  struct Worst {
    PrincipleId id;
    std::pair<std::string, std::string> pair;
    AuditViolation violation;
  };
  std::vector<Worst> worst_pairs;
  nlohmann::json out;
  out["file"] = o.file;
  out["parameters_from"] = o.sumo.empty() ? o.spec_path : o.sumo;
  out["steps"] = r.steps;
  out["vehicle_steps"] = r.vehicle_steps;
  out["followed_steps"] = r.followed_steps;
  out["exact_evaluations"] = r.exact_evaluations;
  out["principles"] = nlohmann::json::array();
  for (const PrincipleId id : principles.empty() ? audited_principles() : principles) {
    std::uint64_t violating = 0, violations = 0, pairs = 0;
    const std::pair<std::string, std::string>* worst_pair = nullptr;
    const AuditViolation* worst = nullptr;
    nlohmann::json list = nlohmann::json::array();
    const auto found = r.pairs.find(id);
    if (found != r.pairs.end())
      for (const auto& [pair, a] : found->second) {
        ++pairs;
        if (!a.violations) continue;
        ++violating;
        violations += a.violations;
        if (!worst || a.worst->margin < worst->margin) worst = &*a.worst, worst_pair = &pair;
        list.push_back({{"follower", pair.first}, {"leader", pair.second}, {"checked", a.checked}, {"violations", a.violations},
                        {"first", {{"t", a.first->time}, {"margin", to_exact_string(a.first->margin)}}},
                        {"worst", {{"t", a.worst->time}, {"margin", to_exact_string(a.worst->margin)}}}});
      }
    any = any || violating > 0;
    report_lines.push_back({id, std::string(violating ? "violated" : "kept") + ", " + std::to_string(violating) + " of " +
                                    std::to_string(pairs) + " pairs, " + std::to_string(violations) + " steps" +
                                    (worst ? ", worst " + readable(worst->margin) + " (" + worst_pair->first + " behind " +
                                                 worst_pair->second + ", t = " + worst->time + " s)"
                                           : std::string())});
    if (worst) worst_pairs.push_back({id, *worst_pair, *worst});
    text << std::setw(24) << principle_info(id).name << std::setw(10) << (violating ? "violated" : "kept")
         << std::setw(16) << (std::to_string(violating) + " of " + std::to_string(pairs)) << std::setw(12) << violations
         << (worst ? readable(worst->margin) + ", " + worst_pair->first +
                         (worst_pair->second.empty() ? std::string() : " behind " + worst_pair->second) + ", t = " + worst->time + " s"
                   : std::string())
         << "\n";
    out["principles"].push_back({{"principle", principle_info(id).name},
                                 {"verdict", violating ? "violated" : "kept"},
                                 {"pairs", pairs},
                                 {"pairs_violating", violating},
                                 {"violations", violations},
                                 {"violating_pairs", list}});
  }
  text << "read and checked in " << std::fixed << std::setprecision(2) << seconds << " s ("
       << static_cast<std::uint64_t>(r.vehicle_steps / std::max(seconds, 1e-9)) << " vehicle-steps/s)\n";
  out["seconds"] = seconds;
  if (!o.json.empty()) {
    const std::string body = out.dump(2) + "\n";
    if (o.json == "-") std::cout << body;
    else write_file_atomically(o.json, body);
  }
  if (!o.report.empty()) {
    // A second pass keeps the worst pairs' trajectories (t, v, z) only.
    std::map<std::pair<std::string, std::string>, std::vector<TracePoint>> kept;
    for (const Worst& w : worst_pairs) kept[w.pair];
    const auto collect = [&](const std::string& time, std::vector<ObservedVehicle>& vehicles) {
      std::map<std::string, const ObservedVehicle*> by_id;
      for (const auto& v : vehicles) by_id[v.id] = &v;
      for (const auto& v : vehicles) {
        const auto it = kept.find({v.id, v.leader});
        if (it == kept.end()) continue;
        const auto lead = by_id.find(v.leader);
        const double z = lead == by_id.end() ? 0 : std::strtod(lead->second->position.c_str(), nullptr) -
                                                      std::strtod(v.position.c_str(), nullptr);
        it->second.push_back({std::strtod(time.c_str(), nullptr), std::strtod(v.speed.c_str(), nullptr), z, 0});
      }
    };
    if (csv) read_trajectory_csv(o.file, collect);
    else read_fcd(o.file, collect);
    std::vector<AuditFigure> figures;
    for (const Worst& w : worst_pairs) {
      AuditFigure f;
      f.principle = w.id;
      f.follower = w.pair.first;
      f.leader = w.pair.second;
      auto& points = kept[w.pair];
      for (std::size_t k = 0; k + 1 < points.size(); ++k)
        if (points[k + 1].t > points[k].t) points[k].a = (points[k + 1].v - points[k].v) / (points[k + 1].t - points[k].t);
      f.trace.points = points;
      f.trace.narrow = !points.empty();
      f.trace.note = "no recorded step of the pair";
      const double t = std::strtod(w.violation.time.c_str(), nullptr);
      f.worst.label = "worst step";
      f.worst.t = t;
      for (const TracePoint& p : points)
        if (p.t == t) f.worst.v = p.v, f.worst.z = p.z, f.worst.a = p.a;
      f.worst.detail = "worst margin " + to_exact_string(w.violation.margin) + " at t = " + w.violation.time + " s";
      figures.push_back(std::move(f));
    }
    write_audit_report(o.report, o.file, o.sumo.empty() ? o.spec_path : o.sumo, spec.parameters, report_lines, figures,
                       out.dump(2) + "\n");
  }
  return code(any ? ExitCode::violated : ExitCode::ok);
}

int certify_one(const CertifyOptions& o, JunitSuite* suite) {
  const std::string started = junit_timestamp();
  if (int(!o.spec_path.empty()) + int(!o.model.empty()) + int(!o.sumo.empty()) != 1)
    throw InputError("command line", "certify", "either a spec file, --model NAME or --sumo FILE#VTYPE (exactly one)");
  Spec spec = !o.sumo.empty() ? sumo_spec(o.sumo, "--sumo", o.assignments)
              : o.spec_path.empty() ? default_spec(o.model) : read_spec_file(o.spec_path);
  for (const auto& a : o.assignments) apply_assignment(spec, a);
  validate_spec(spec);
  if (!o.principles.empty()) {
    spec.principles.clear();
    for (const auto& name : o.principles) {
      const PrincipleId id = parse_principle_name("command line", "--principle", name);
      const auto old = std::find_if(spec.principles.begin(), spec.principles.end(),
                                    [&](const PrincipleSelection& s) { return s.id == id; });
      if (old == spec.principles.end()) spec.principles.push_back({id, default_premises(id), {}});
    }
  }
  CertifyBudget budget = spec.budget;
  if (o.max_boxes) budget.max_boxes = *o.max_boxes;
  if (o.max_depth) budget.max_depth = *o.max_depth;
  if (o.time_limit) budget.time_limit = *o.time_limit;
  budget.threads = o.threads;
  budget.record_cover = !o.certificate.empty();
  const std::vector<CertifyProblem> problems = certify_problems(spec);
  std::ostream& text = o.json == "-" ? std::cerr : std::cout;
  const Box& d = problems.front().domain;
  auto range = [](const Range& r) { return r.lo == r.hi ? readable(r.lo) : "[" + readable(r.lo) + ", " + readable(r.hi) + "]"; };
  // An open end reaches to infinity; the window's end is the search's.
  const Unbounded& open = problems.front().unbounded;
  auto state_range = [&](Var x, const Range& r) {
    const auto i = static_cast<std::size_t>(x);
    if (!open.below[i] && !open.above[i]) return range(r);
    return range_reaching(r.lo, r.hi, open.below[i], open.above[i]) + " (searched within " + range(r) + ")";
  };
  text << "certify " << (!o.sumo.empty() ? "--sumo " + o.sumo : o.spec_path.empty() ? "--model " + o.model : o.spec_path) << ": model "
       << model_info(spec.model, spec.parameters).name << ", e = " << range(d[static_cast<int>(Var::e)]) << " s, leader "
       << to_string(problems.front().leader.kind) << ", v in " << state_range(Var::v, d[static_cast<int>(Var::v)])
       << " m/s, z in "
       << (problems.front().gap_from ? range(problems.front().z_range) : state_range(Var::z, d[static_cast<int>(Var::z)])) << " m";
  for (std::size_t k = 0; k < problems.front().ranged.size(); ++k) {
    const int var = first_parameter_var + static_cast<int>(k);
    text << ", " << variable_name(problems.front(), var) << " in " << range(d[var]) << " "
         << variable_unit(problems.front(), var);
  }
  text << "\n";
  ProgressLine progress(o.progress);
  budget.progress = progress.counters();
  const std::string shown_name =
      o.spec_path.empty() ? o.model : std::filesystem::path(o.spec_path).filename().string();
  std::vector<CertifyResult> results;
  for (const auto& p : problems) {
    progress.stage(shown_name + ": " + principle_info(p.principle).name + ", one step");
    results.push_back(certify(p, budget));
  }
  progress.done();
  std::vector<AllTimeReport> all_time;
  if (spec.initial) {
    AllTimeOptions options = all_time_options(spec);
    TraceCache cache;  // the principles of a spec share their traces
    options.cache = &cache;
    options.progress = progress.counters();
    for (std::size_t i = 0; i < problems.size(); ++i) {
      const CertifyProblem& p = problems[i];
      progress.stage(shown_name + ": " + principle_info(p.principle).name + ", for all time");
      AllTimeReport a;
      // The time limit is the principle's, one step and for all time together.
      CertifyBudget left = budget;
      if (budget.time_limit > 0) left.time_limit = std::max(1e-3, budget.time_limit - results[i].stats.seconds);
      try {
        a.result = certify_all_time(p, *spec.initial, spec.leader, options, left);
      } catch (const std::invalid_argument& e) {
        throw InputError(spec.source, "/initial", "an initial set inside the domain (/domain)", e.what());
      }
      if (a.result.violation) {
        // The figures of the lead-vehicle problem, from the same start, past the violation.
        SimulationSetup run = a.result.violation->setup;
        // 20 s past the violation, at most 100 000 steps past it (the cost
        // of the figures stays small beside the search's).
        const Rational more = run.duration + Rational(20), cap = run.duration + run.dt * Rational(100000);
        run.duration = more < cap ? more : cap;
        if (!o.traces.empty()) {
          const std::string stem = o.spec_path.empty() ? o.model : std::filesystem::path(o.spec_path).stem().string();
          a.trace_csv = (std::filesystem::path(o.traces) / (stem + "-" + principle_info(p.principle).name + ".csv")).string();
        }
        // Interval boxes first; then the QR method, then exact rationals,
        // while the enclosure is too wide for figures a person reads.
        const auto steps = static_cast<std::uint64_t>(floor_to_long(run.duration / run.dt));
        std::string widest;
        for (Arithmetic arithmetic : {Arithmetic::interval, Arithmetic::qr, Arithmetic::exact}) {
          if (arithmetic == Arithmetic::qr && !run.dawdle_changes.empty()) continue;  // QR takes one dawdling
          if (arithmetic == Arithmetic::exact && steps > figure_exact_steps) continue;
          std::unique_ptr<AtomicFile> csv_file;
          std::unique_ptr<CsvTraceWriter> csv;
          SimulationCallbacks callbacks;
          if (!a.trace_csv.empty()) {
            csv_file = std::make_unique<AtomicFile>(a.trace_csv);
            csv = std::make_unique<CsvTraceWriter>(csv_file->stream(), true, &run.parameters);
            callbacks.row = [&](const TraceRow& r) { csv->write(r); };
          }
          const SimulationSummary m = simulate(run, arithmetic, callbacks);
          const bool narrow = m.max_width_speed <= figure_enclosure_width && m.max_width_spacing <= figure_enclosure_width;
          if ((m.completed || m.undefined_certain) && narrow) {
            a.metrics = m;
            if (csv_file) csv_file->commit();
            break;
          }
          widest = std::string(to_string(arithmetic)) +
                   (narrow ? ": the run stopped where the model is possibly undefined"
                           : ": enclosures " + readable(std::max(m.max_width_speed, m.max_width_spacing)) + " wide");
        }
        if (!a.metrics) {
          a.metrics_note = "no metrics: no enclosure of the trace stayed within " + readable(figure_enclosure_width) +
                           " (last tried " + widest + "); the violation itself is confirmed at its step";
          if (!a.trace_csv.empty()) a.trace_csv.clear();
        }
      }
      all_time.push_back(std::move(a));
    }
    progress.done();
  }
  if (!o.json.empty())
    write_file_atomically(o.json, certify_report(spec, budget, problems, results, all_time).dump(2) + "\n");
  if (!o.certificate.empty()) {
    const std::string name = o.spec_path.empty() ? "--model " + o.model : o.spec_path;
    write_file_atomically(o.certificate,
                          certificate_to_json(name, problems, results, spec.initial, all_time).dump(1) + "\n");
  }
  if (!o.report.empty())
    write_html_report(o.report, spec, problems, results, all_time,
                      ReportInvocation{true, o.spec_path.empty() ? "--model " + o.model : o.spec_path, o.computing_options});
  if (suite) {
    const std::string spec_name = o.spec_path.empty() ? "--model " + o.model : o.spec_path;
    suite->name = spec_name;
    suite->timestamp = started;
    suite->hostname = host_name();
    suite->properties.push_back({"spec", spec_name});
    if (!o.spec_path.empty() && std::filesystem::is_regular_file(o.spec_path))
      suite->properties.push_back({"spec_sha256", file_sha256(o.spec_path)});
    suite->properties.push_back({"cfcert_version", CFCERT_VERSION});
    const std::string classname = o.spec_path.empty() ? "cfcert." + o.model : junit_classname(o.spec_path);
    for (std::size_t i = 0; i < problems.size(); ++i) {
      const char* name = principle_info(problems[i].principle).name;
      JunitCase c{std::string(name) + " (one step)", classname, results[i].stats.seconds, JunitCase::passed, "", "", ""};
      if (results[i].verdict != Verdict::certified) {
        const bool violated = results[i].verdict == Verdict::violated;
        c.outcome = violated ? JunitCase::failure : JunitCase::error;
        c.type = to_string(results[i].verdict);
        c.message = one_step_detail(problems[i], results[i]);
        if (results[i].counterexample)
          c.details = counterexample_to_json(problems[i], *results[i].counterexample).dump(2);
        else
          c.details = c.message;
      }
      suite->cases.push_back(std::move(c));
      if (i >= all_time.size()) continue;
      const AllTimeResult& a = all_time[i].result;
      JunitCase t{std::string(name) + " (for all time)", classname, a.seconds, JunitCase::passed, "", "", ""};
      if (a.verdict != Verdict::certified) {
        t.outcome = a.verdict == Verdict::violated ? JunitCase::failure : JunitCase::error;
        t.type = to_string(a.verdict);
        t.message = all_time_detail(all_time[i]);
        for (const auto& n : a.notes) t.details += n + "\n";
        if (a.violation) {
          // The body: the violation's replay object, which cfcert replay takes alone.
          t.details = all_time_json(problems[i], all_time[i])["violation"]["replay"].dump(2);
          if (!all_time[i].trace_csv.empty()) t.message += " (trace: " + all_time[i].trace_csv + ")";
        }
      }
      suite->cases.push_back(std::move(t));
    }
  }
  text << verdict_table(problems, results);
  if (spec.initial) {
    text << "\nfor all time from " << to_string(spec.initial->kind) << " initial states:\n"
         << all_time_table(problems, all_time);
  }
  switch (overall_verdict(results, all_time)) {
    case Verdict::certified: return code(ExitCode::ok);
    case Verdict::violated: return code(ExitCode::violated);
    case Verdict::inconclusive: return code(ExitCode::inconclusive);
  }
  return code(ExitCode::usage);
}

// Several specs as a shell glob gives them (specs/*.json): the JSON
// Schemas beside them are skipped, with a note.
std::vector<std::string> spec_files(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) {
    const std::string name = std::filesystem::path(p).filename().string();
    if (paths.size() > 1 && name.size() > 12 && name.compare(name.size() - 12, 12, ".schema.json") == 0) {
      std::cerr << "cfcert: skipping " << p << " (a JSON Schema, not a spec)\n";
      continue;
    }
    out.push_back(p);
  }
  return out;
}

// Severity of exit codes, for the worst over several specs.
int severity(int rc) {
  switch (static_cast<ExitCode>(rc)) {
    case ExitCode::ok: return 0;
    case ExitCode::inconclusive: return 1;
    case ExitCode::violated: return 2;
    case ExitCode::io_error: return 3;
    default: return 4;  // bad input
  }
}

int certify_command(const CertifyOptions& options) {
  if (!options.report.empty() && std::filesystem::exists(options.report) && !std::filesystem::is_directory(options.report))
    throw InputError("command line", "--report", "a folder for the report", options.report + ", a file");
  if (!options.report.empty()) {
    const auto parent = std::filesystem::path(options.report).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent))
      throw InputError("command line", "--report", "a folder in an existing folder", options.report);
  }
  if (options.spec_paths.size() <= 1)
    guard_outputs(options.spec_paths, {{"--json", options.json}, {"--certificate", options.certificate}, {"--junit", options.junit}});
  else
    guard_outputs(options.spec_paths, {{"--junit", options.junit}});
  std::vector<JunitSuite> suites;
  auto finish = [&](int rc) {
    if (!options.junit.empty()) write_file_atomically(options.junit, junit_xml(suites));
    return rc;
  };
  if (options.spec_paths.size() <= 1) {
    CertifyOptions o = options;
    o.spec_path = options.spec_paths.empty() ? std::string() : options.spec_paths.front();
    suites.emplace_back();
    return finish(certify_one(o, options.junit.empty() ? nullptr : &suites.back()));
  }
  // Several specs: each in turn, one summary, the worst exit code. --json
  // and --certificate then name existing directories.
  if (!options.model.empty()) throw InputError("command line", "--model", "either spec files or --model NAME", "both");
  for (const auto* dir : {&options.json, &options.certificate, &options.report})
    if (!dir->empty() && (*dir == "-" || !std::filesystem::is_directory(*dir)))
      throw InputError("command line", dir == &options.json ? "--json" : dir == &options.certificate ? "--certificate" : "--report",
                       "an existing directory when several specs are given", *dir);
  // Each spec writes DIR/STEM.*: two specs of one name would overwrite.
  const std::vector<std::string> files = spec_files(options.spec_paths);
  const std::string* dir_option = !options.json.empty() ? &options.json : !options.certificate.empty() ? &options.certificate
                                  : !options.report.empty() ? &options.report : nullptr;
  if (dir_option) {
    std::map<std::string, std::string> by_stem;
    for (const auto& path : files) {
      const std::string stem = std::filesystem::path(path).stem().string();
      const auto [it, fresh] = by_stem.emplace(stem, path);
      if (!fresh)
        throw InputError("command line", dir_option == &options.json ? "--json" : dir_option == &options.certificate ? "--certificate" : "--report",
                         "specs of distinct file names (each writes its outputs under its name)",
                         it->second + " and " + path + " are both " + stem);
    }
  }
  int worst = code(ExitCode::ok);
  std::vector<std::pair<std::string, int>> summary;
  for (const auto& path : files) {
    CertifyOptions o = options;
    o.spec_path = path;
    const std::string stem = std::filesystem::path(path).stem().string();
    if (!options.json.empty()) o.json = (std::filesystem::path(options.json) / (stem + ".report.json")).string();
    if (!options.certificate.empty())
      o.certificate = (std::filesystem::path(options.certificate) / (stem + ".certificate.json")).string();
    if (!options.report.empty()) o.report = (std::filesystem::path(options.report) / stem).string();
    suites.emplace_back();
    int rc;
    try {
      rc = certify_one(o, &suites.back());
    } catch (const InputError& e) {
      std::cerr << "cfcert: error: " << e.what() << "\n";
      suites.back().name = path;
      suites.back().timestamp = junit_timestamp();
      suites.back().hostname = host_name();
      suites.back().properties = {{"spec", path}};
      suites.back().cases.push_back({"spec", junit_classname(path), 0, JunitCase::error, "bad input", e.what(), e.what()});
      rc = code(ExitCode::usage);
    }
    std::cout << "\n";
    summary.push_back({path, rc});
    if (severity(rc) > severity(worst)) worst = rc;
  }
  std::cout << "summary of " << summary.size() << " specs:\n";
  for (const auto& [path, rc] : summary) {
    const char* what = rc == 0 ? "certified" : rc == 1 ? "violated" : rc == 3 ? "inconclusive" : rc == 4 ? "io error" : "bad input";
    std::cout << "  " << std::left << std::setw(16) << what << path << "\n";
  }
  std::cout << "exit " << worst << "\n";
  return finish(worst);
}

struct MatrixOptions {
  std::vector<std::string> spec_paths;
  std::string out;
  std::uint64_t max_boxes = 50000;
  double time_limit = 0;
  bool progress = true;  // on a terminal
};

// The model x principle table of verdicts over specs, in Markdown.
int matrix_command(const MatrixOptions& o) {
  if (o.spec_paths.empty()) throw InputError("command line", "matrix", "at least one spec file");
  guard_outputs(o.spec_paths, {{"--out", o.out}});
  CertifyBudget budget;
  budget.max_boxes = o.max_boxes;
  budget.time_limit = o.time_limit;
  budget.threads = 1;
  const auto& principles = principle_table();
  std::ostringstream md;
  md << "| spec | model |";
  for (const auto& p : principles) md << " " << p.name << " |";
  md << "\n|---|---|";
  for (std::size_t i = 0; i < principles.size(); ++i) md << ":-:|";
  md << "\n";
  auto mark = [](Verdict v) { return v == Verdict::certified ? "✓" : v == Verdict::violated ? "✗" : "?"; };
  bool any_violated = false, any_inconclusive = false;
  const std::vector<std::string> paths = spec_files(o.spec_paths);
  ProgressLine progress(o.progress);
  budget.progress = progress.counters();
  std::size_t done_specs = 0;
  for (const auto& path : paths) {
    Spec spec = read_spec_file(path);
    validate_spec(spec);
    const auto problems = certify_problems(spec);
    std::vector<std::string> cells(principles.size(), "·");
    TraceCache cache;  // the principles of a spec share their traces
    ++done_specs;
    for (const auto& p : problems) {
      progress.stage("spec " + std::to_string(done_specs) + " of " + std::to_string(paths.size()) + ", " +
                     std::filesystem::path(path).filename().string() + ": " + principle_info(p.principle).name);
      const CertifyResult r = certify(p, budget);
      std::string cell = mark(r.verdict);
      if (spec.initial) {
        AllTimeOptions options = all_time_options(spec);
        if (o.time_limit <= 0) options.invariant_seconds = 0, options.exact_seconds = 1e9;  // budgets of steps only
        options.cache = &cache;
        options.progress = progress.counters();
        cell += std::string(" / ") + mark(certify_all_time(p, *spec.initial, spec.leader, options, budget).verdict);
      }
      any_violated = any_violated || cell.find("✗") != std::string::npos;
      any_inconclusive = any_inconclusive || cell.find('?') != std::string::npos;
      for (std::size_t i = 0; i < principles.size(); ++i)
        if (principles[i].id == p.principle) cells[i] = cell;
    }
    md << "| " << std::filesystem::path(path).stem().string() << " | " << model_info(spec.model, spec.parameters).name << " |";
    for (const auto& c : cells) md << " " << c << " |";
    md << "\n";
  }
  progress.done();
  std::ostringstream doc;
  doc << "# Verdicts\n\n"
      << "Generated by `cfcert matrix` over " << count_of(paths.size(), "spec", "specs");
  if (o.max_boxes != MatrixOptions{}.max_boxes || o.time_limit > 0) doc << " (budget options given)";
  doc << "; regenerate it rather than edit it.\n"
      << "Budget: " << count_of(o.max_boxes, "box", "boxes") << " per obligation"
      << (o.time_limit > 0 ? ", " + readable(o.time_limit) + " s per principle" : std::string(", no time limit")) << ".\n\n"
      << "One step ahead over the spec's domain (docs/certify.md); where the spec has an initial set, then\n"
      << "for all time from it (docs/all-time.md), as `one step / for all time`. ✓ certified, ✗ violated\n"
      << "(with a confirmed counterexample or trace), ? inconclusive within the budget, · not selected by\n"
      << "the spec.\n\n"
      << md.str();
  if (o.out.empty()) std::cout << doc.str();
  else write_file_atomically(o.out, doc.str());
  return code(any_violated ? ExitCode::violated : any_inconclusive ? ExitCode::inconclusive : ExitCode::ok);
}

namespace {

bool meet(const RationalInterval& a, const RationalInterval& b) {
  return !(a.upper() < b.lower()) && !(b.upper() < a.lower());
}
bool meet(const Bounds& a, const Bounds& b) { return !(a.hi < b.lo) && !(b.hi < a.lo); }

// Does a report's decimal say its exact value? The nearest double of an
// exact value, or a double within an enclosure (its midpoint is written).
bool decimal_agrees(double d, const RationalInterval& x) {
  if (x.is_point()) {
    const double nearest = to_nearest_double(x.lower());
    return d == nearest || std::fabs(d - nearest) <= 1e-12 * std::fabs(nearest);
  }
  const double lo = enclosing_doubles(x.lower()).first, hi = enclosing_doubles(x.upper()).second;
  const double slack = 1e-12 * std::max(std::fabs(lo), std::fabs(hi));
  return lo - slack <= d && d <= hi + slack;
}

std::string claimed_text(const RationalInterval& x) {
  return x.is_point() ? to_exact_string(x.lower()) : "[" + to_exact_string(x.lower()) + ", " + to_exact_string(x.upper()) + "]";
}

// What a one-step counterexample claims that its exact re-evaluation does not.
std::vector<std::string> point_mismatches(const ReplayClaims& claims, const Counterexample& cx) {
  std::vector<std::string> out;
  const PointCheck& c = cx.check;
  if (claims.formula && *claims.formula != cx.formula)
    out.push_back("the formula is \"" + cx.formula + "\", not \"" + claims.formula->substr(0, 80) + "\"");
  if (claims.defined && *claims.defined != certainly(c.defined))
    out.push_back(std::string("the update is ") + (certainly(c.defined) ? "defined" : "not certainly defined") +
                  " there, not as claimed");
  if (claims.relation && certainly(c.defined) && *claims.relation != c.relation)
    out.push_back("the relation is " + c.relation + ", not " + *claims.relation);
  const std::vector<std::pair<std::string, const RationalInterval*>> found = {
      {"lhs", &c.lhs}, {"rhs", &c.rhs}, {"margin", &c.margin}, {"v_next", &c.v_next}, {"z_next", &c.z_next}};
  for (const auto& entry : claims.values) {
    const std::string& key = entry.first;
    const RationalInterval& claimed = entry.second;
    const auto it = std::find_if(found.begin(), found.end(), [&key](const auto& f) { return f.first == key; });
    if (it == found.end()) {
      out.push_back("values/" + key + " is no value of a counterexample");
      continue;
    }
    if (!certainly(c.defined)) continue;
    const RationalInterval& x = *it->second;
    const bool agrees = x.is_point() && claimed.is_point() ? x.lower() == claimed.lower() : meet(x, claimed);
    if (!agrees) out.push_back(key + " is " + claimed_text(x) + ", not " + claimed_text(claimed));
  }
  for (const auto& [where, d] : claims.decimals)
    if (!decimal_agrees(d.first, d.second)) out.push_back(where + "/decimal " + format_double(d.first) + " is not its exact value");
  return out;
}

}  // namespace

int replay_command(const std::string& path) {
  const std::vector<ReplayCase> cases = read_replay_file(path);
  if (cases.empty()) {
    // A report without counterexamples: nothing fails, so nothing to replay.
    std::cout << "nothing to replay: " << path
              << " holds no counterexample and no violating trace (a certified or inconclusive report is re-checked "
                 "with `cfcert check` on its certificate)\n";
    return code(ExitCode::ok);
  }
  std::size_t confirmed = 0, points = 0, traces = 0;
  for (const auto& c : cases) {
    if (c.trace) {
      ++traces;
      const TraceReplay& t = *c.trace;
      const TraceReplayOutcome r = replay_trace_violation(t);
      // What the violation object claims beside its replay object.
      std::vector<std::string> wrong;
      const ReplayClaims& k = c.claims;
      std::string formula;
      for (const auto& o : obligations(t.principle, lift_params<RationalInterval>(t.setup.parameters),
                                       Transition<RationalInterval>{}, t.options))
        if (t.obligation == o.name) formula = o.formula;
      if (k.step && *k.step != t.step) wrong.push_back("its step is " + std::to_string(*k.step) + ", its replay's " + std::to_string(t.step));
      if (k.obligation && *k.obligation != t.obligation) wrong.push_back("its obligation is " + *k.obligation + ", its replay's " + t.obligation);
      if (k.formula && *k.formula != formula && t.obligation != "defined")
        wrong.push_back("the formula is \"" + formula + "\", not \"" + k.formula->substr(0, 80) + "\"");
      if (k.v0 && *k.v0 != t.setup.v0) wrong.push_back("its initial v is not its replay's");
      if (k.z0 && *k.z0 != t.setup.z0) wrong.push_back("its initial z is not its replay's");
      if (k.time && *k.time != Rational(static_cast<long>(t.step)) * t.setup.dt) wrong.push_back("its time is not step * dt");
      std::string at;  // the values of a range the trace ran at: its replay's own
      for (const auto& [id, value] : k.parameter_point) {
        at += std::string(parameter_info(id).name) + " = " + readable(value) + ", ";
        if (t.setup.parameters[id] != value)
          wrong.push_back(std::string("its ") + parameter_info(id).name + " is " + to_exact_string(value) + ", its replay's " +
                          to_exact_string(t.setup.parameters[id]));
      }
      if (r.confirmed && t.obligation != "defined") {
        if (k.relation && *k.relation != r.relation) wrong.push_back("the relation is " + r.relation + ", not " + *k.relation);
        if (k.lhs && !meet(*k.lhs, r.lhs)) wrong.push_back("lhs is " + readable(r.lhs) + ", not " + readable(*k.lhs));
        if (k.rhs && !meet(*k.rhs, r.rhs)) wrong.push_back("rhs is " + readable(r.rhs) + ", not " + readable(*k.rhs));
      }
      const bool ok = r.confirmed && wrong.empty();
      confirmed += ok;
      std::cout << (ok ? "confirmed    " : "NOT confirmed ") << principle_info(t.principle).name << "/"
                << t.obligation << " (" << c.where << "): for all time, " << at << "from v = " << readable(t.setup.v0)
                << " m/s, z = " << readable(t.setup.z0) << " m, at step " << t.step << " (t = "
                << readable(Rational(static_cast<long>(t.step)) * t.setup.dt) << " s)";
      if (!t.setup.dawdle_changes.empty() || model_info(t.setup.model, t.setup.parameters).has_disturbance)
        std::cout << ", dawdle " << dawdle_sequence_text(t.setup);
      if (r.confirmed) {
        const auto [left, right] = readable_apart(r.lhs, r.rhs);
        std::cout << (t.obligation == "defined"
                          ? std::string(": the update is undefined")
                          : ": " + violated_sides(left, r.relation, right, readable(trace_margin(r.lhs, r.relation, r.rhs))))
                  << " (" << r.arithmetic << ")";
      } else {
        std::cout << ": " << r.why;
      }
      for (const auto& w : wrong) std::cout << "\n    but the report is wrong: " << w;
      std::cout << "\n";
      continue;
    }
    ++points;
    const PointCheck check = check_point(c.problem, c.obligation, c.point);
    Counterexample cx{c.obligation, "", c.point, check};
    for (const auto& o : obligations(c.problem.principle, lift_params<RationalInterval>(c.problem.parameters),
                                     Transition<RationalInterval>{}, c.problem.options))
      if (c.obligation == o.name) cx.formula = o.formula;
    std::vector<std::string> wrong = point_mismatches(c.claims, cx);
    std::string at;  // the values of a range the counterexample used: its parameters' own
    for (const auto& [id, value] : c.claims.parameter_point) {
      at += std::string(parameter_info(id).name) + " = " + readable(value) + ", ";
      if (c.problem.parameters[id] != value)
        wrong.push_back(std::string("its ") + parameter_info(id).name + " is " + to_exact_string(value) + ", its parameters' " +
                        to_exact_string(c.problem.parameters[id]));
    }
    const bool ok = check.violated() && wrong.empty();
    confirmed += ok;
    std::cout << (ok ? "confirmed    " : "NOT confirmed ") << principle_info(c.problem.principle).name << "/"
              << c.obligation << " (" << c.where << "): " << at << counterexample_line(c.problem, cx) << " (exact)";
    if (!check.violated()) {
      std::cout << " [premises " << to_string(check.premises) << ", defined " << to_string(check.defined)
                << ", holds " << to_string(check.holds) << "]";
    }
    for (const auto& w : wrong) std::cout << "\n    but the report is wrong: " << w;
    std::cout << "\n";
  }
  std::cout << "replayed " << count_of(points, "one-step counterexample", "one-step counterexamples") << " and "
            << count_of(traces, "for-all-time trace", "for-all-time traces") << ": " << confirmed << " confirmed";
  if (confirmed < cases.size()) std::cout << ", " << cases.size() - confirmed << " NOT confirmed";
  std::cout << "\n";
  return confirmed == cases.size() ? code(ExitCode::ok) : code(ExitCode::violated);
}

namespace {

// Exact, as proved, and readable when the exact text is not ("100/3 (~33.33333)").
std::string exact_and_readable(const Rational& q) {
  const std::string exact = to_exact_string(q), shown = readable(q);
  return shown == exact ? exact : exact + " (" + shown + ")";
}

std::string range_or_value(const Range& r) {
  return r.lo == r.hi ? exact_and_readable(r.lo) : "[" + exact_and_readable(r.lo) + ", " + exact_and_readable(r.hi) + "]";
}

// What a valid claim proves, every part of its statement: the model and
// its parameters, the leader class, the domain of every free variable, the
// premises, and for all time the initial set and the invariant.
std::string claim_statement(const check::PrincipleClaim& claim) {
  const CertifyProblem& p = claim.problem;
  std::ostringstream out;
  out << "  " << principle_info(p.principle).name << ": " << principle_info(p.principle).formula << "\n";
  out << "    model " << model_info(p.model, p.parameters).name << ",";
  const auto& read = model_info(p.model, p.parameters).parameters;
  const auto& by_principles = principle_parameters();
  bool first_parameter = true;
  for (const auto& info : parameter_table())
    if ((std::find(read.begin(), read.end(), info.id) != read.end() ||
         std::find(by_principles.begin(), by_principles.end(), info.id) != by_principles.end()) &&
        std::find(p.ranged.begin(), p.ranged.end(), info.id) == p.ranged.end())  // a ranging one: under "for every"
      out << (first_parameter ? " " : ", ") << info.name << " = " << exact_and_readable(p.parameters[info.id])
          << (std::string(info.unit) == "1" ? "" : std::string(" ") + info.unit),
          first_parameter = false;
  out << "\n    leader " << to_string(p.leader.kind);
  if (p.leader.kind == LeaderClass::braking) out << " at " << to_exact_string(p.leader.decel) << " m/s^2";
  if (p.leader.kind == LeaderClass::bounded) {
    out << ", v_L <= " << to_exact_string(p.leader.max_speed) << " m/s";
    if (p.leader.max_accel) out << ", accel <= " << to_exact_string(*p.leader.max_accel) << " m/s^2";
    if (p.leader.max_decel) out << ", decel <= " << to_exact_string(*p.leader.max_decel) << " m/s^2";
  }
  out << "\n    for every";
  const auto free = free_variables(p);
  bool first = true;
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const std::string unit = variable_unit(p, i);  // "1" for the dawdling: no unit shown
    const auto k = static_cast<std::size_t>(i);
    const std::string reach = !p.unbounded.below[k] && !p.unbounded.above[k]
                                  ? range_or_value(p.domain[i])
                                  : range_reaching(p.domain[i].lo, p.domain[i].hi, p.unbounded.below[k], p.unbounded.above[k], true);
    out << (first ? " " : ", ") << variable_name(p, i) << " in " << reach
        << (unit.empty() || unit == "1" ? std::string() : " " + unit);
    first = false;
  }
  out << "\n    where";
  if (p.premises.empty()) out << " (no premise)";
  for (std::size_t i = 0; i < p.premises.size(); ++i)
    out << (i ? " and " : " ") << principle_info(p.premises[i]).premise_form;
  if (p.gap_from)
    out << " and z(t) in " << range_or_value(p.z_range) << " m (z_minus_" << parameter_info(*p.gap_from).name
        << " = z(t) - " << parameter_info(*p.gap_from).name << ")";
  if (p.principle == PrincipleId::maximum_speed) {
    out << "\n    against";
    for (PrincipleId c : p.options.maximum_speed_constraints) out << " " << principle_info(c).name;
  }
  if (claim.one_step) out << "\n    one step ahead";
  if (const auto& a = claim.all_time) {
    out << "\n    for all time from the " << to_string(a->initial.kind) << " initial set";
    if (a->initial.kind != InitialKind::premises) out << " v in " << range_or_value(a->initial.v) << " m/s";
    if (a->initial.kind == InitialKind::box) out << ", z in " << range_or_value(a->initial.z) << " m";
    if (a->initial.kind != InitialKind::premises && a->initial.v_leader)
      out << ", v_L in " << range_or_value(*a->initial.v_leader) << " m/s";
    if (a->defined_everywhere) {
      out << ", as the update is defined at every state";
    } else if (a->grid) {
      out << ", by a grid invariant over v in " << range_or_value(a->grid->v) << " m/s, z in "
          << range_or_value(a->grid->z) << " m";
      if (a->grid->lead_in) out << " after a lead-in trace of " << a->grid->lead_in->steps << " steps";
      if (!a->grid->lead_ins.empty()) {
        std::uint64_t steps = 0;
        for (const LeadIn& l : a->grid->lead_ins) steps += l.steps;
        out << " after " << a->grid->lead_ins.size() << " tubes of trajectories from segments of the line (" << steps
            << " steps in all)";
      }
    } else {
      out << ", by the inductive invariant";
      for (std::size_t i = 0; i < a->premises.size(); ++i)
        out << (i ? " and " : " ") << principle_info(a->premises[i]).premise_form;
      for (const auto& t : a->templates) out << " and " << to_string(t);
      if (a->reached_after) out << ", which every first step from the initial set enters (and keeps the principle)";
      if (a->relaxed.any()) out << ", reaching to infinity in v and z where no condition bounds them";
      if (a->core) out << ", or " << to_string(*a->core);
    }
  }
  out << "\n";
  return out.str();
}

}  // namespace

struct RegionOptionsCli {
  std::string spec_path;
  std::vector<std::string> assignments, principles, resolutions;
  std::string json, csv, svg, report;
  std::uint64_t max_regions = RegionOptions{}.max_regions;
  std::uint64_t boxes_per_region = RegionOptions{}.boxes_per_region;
  double time_limit = RegionOptions{}.time_limit;
  unsigned threads = 0;
  bool progress = true;
};

int region_command(const RegionOptionsCli& o) {
  guard_outputs({o.spec_path}, {{"--json", o.json}, {"--csv", o.csv}, {"--svg", o.svg}, {"--report", o.report}});
  Spec spec = read_spec_file(o.spec_path);
  for (const auto& a : o.assignments) apply_assignment(spec, a);
  validate_spec(spec);
  if (spec.parameter_ranges.empty())
    throw InputError(spec.source, "/parameters", "a parameter given as a range {\"min\", \"max\"} (region paves the ranges)",
                     "none");
  for (const auto& r : o.resolutions) {
    const std::string where = "--resolution " + r;
    const auto eq = r.find('=');
    const ParameterInfo* info = eq == std::string::npos ? nullptr : find_parameter(r.substr(0, eq));
    if (!info || !spec.parameter_ranges.count(info->id))
      throw InputError("command line", where, "NAME=WIDTH for a parameter that ranges in the spec");
    const auto w = parse_rational(r.substr(eq + 1));
    if (!w || !(Rational(0) < *w)) throw InputError("command line", where, "a width > 0", "\"" + r.substr(eq + 1) + "\"");
    spec.resolution[info->id] = *w;
  }
  if (!o.principles.empty()) {
    spec.principles.clear();
    for (const auto& name : o.principles) {
      const PrincipleId id = parse_principle_name("command line", "--principle", name);
      spec.principles.push_back({id, default_premises(id), {}});
    }
  }
  ProgressLine progress(o.progress);
  std::vector<PrincipleRegions> all;
  TraceCache cache;  // for all time: the principles of a spec share their traces
  for (const CertifyProblem& p : certify_problems(spec)) {
    PrincipleRegions pr;
    pr.problem = p;
    pr.options.max_regions = o.max_regions;
    pr.options.boxes_per_region = o.boxes_per_region;
    pr.options.time_limit = o.time_limit;
    pr.options.threads = o.threads;
    pr.options.progress = progress.counters();
    for (std::size_t k = 0; k < p.ranged.size(); ++k) {
      const auto given = spec.resolution.find(p.ranged[k]);
      const Range& d = p.domain[static_cast<std::size_t>(first_parameter_var) + k];
      // Default: 64 regions along one parameter, 16 per side of a plane, 8 beyond.
      const int parts = p.ranged.size() == 1 ? 64 : p.ranged.size() == 2 ? 16 : 8;
      pr.options.resolution.push_back(given != spec.resolution.end() ? given->second : (d.hi - d.lo) / Rational(parts));
    }
    progress.stage(principle_info(p.principle).name);  // one spec: the line keeps its width for the regions
    if (spec.initial) {
      AllTimeRegions at;
      at.initial = *spec.initial;
      at.leader = spec.leader;
      at.options = all_time_options(spec);
      at.options.cache = &cache;
      try {
        pr.result = pave(p, pr.options, &at);
      } catch (const std::invalid_argument& e) {
        throw InputError(spec.source, "/initial", "an initial set inside the domain (/domain) for every parameter value", e.what());
      }
    } else {
      pr.result = pave(p, pr.options);
    }
    all.push_back(std::move(pr));
  }
  progress.done();
  std::ostream& text = o.json == "-" ? std::cerr : std::cout;
  text << "region " << o.spec_path << ": model " << model_info(spec.model, spec.parameters).name;
  if (spec.initial) text << ", for all time";
  for (std::size_t k = 0; k < all.front().problem.ranged.size(); ++k) {
    const CertifyProblem& p = all.front().problem;
    const int var = first_parameter_var + static_cast<int>(k);
    text << ", " << variable_name(p, var) << " in [" << readable(p.domain[var].lo) << ", " << readable(p.domain[var].hi)
         << "] (resolution " << readable(all.front().options.resolution[k]) << ")";
  }
  text << "\n";
  text << "principle               verdict        regions  certified  violated  inconclusive   time  transitions\n";
  Verdict overall = Verdict::certified;
  for (const auto& pr : all) {
    std::uint64_t by[3] = {0, 0, 0};
    for (const Region& r : pr.result.regions) ++by[static_cast<int>(r.verdict)];
    const Verdict v = paving_verdict(pr.result);
    if (v == Verdict::violated || (v == Verdict::inconclusive && overall == Verdict::certified)) overall = v;
    std::string changes;
    for (const VerdictChange& t : pr.result.transitions)
      changes += std::string(changes.empty() ? "" : "; ") + to_string(t.from) + " to " + to_string(t.to) + " in [" +
                 readable(t.within.lo) + ", " + readable(t.within.hi) + "]";
    char line[200];
    std::snprintf(line, sizeof line, "%-23s %-13s %8zu %10llu %9llu %13llu %6.1fs  ", principle_info(pr.problem.principle).name,
                  to_string(v), pr.result.regions.size(), static_cast<unsigned long long>(by[0]),
                  static_cast<unsigned long long>(by[1]), static_cast<unsigned long long>(by[2]), pr.result.seconds);
    text << line << changes << (pr.result.budget_spent ? " (region budget spent)" : "") << "\n";
  }
  if (!o.json.empty()) write_file_atomically(o.json, region_report(spec, all).dump(2) + "\n");
  if (!o.csv.empty()) write_file_atomically(o.csv, region_csv(all));
  if (!o.svg.empty()) write_file_atomically(o.svg, region_svg(all));
  if (!o.report.empty()) write_region_report(o.report, spec, all);
  return overall == Verdict::certified ? code(ExitCode::ok) : overall == Verdict::violated ? 1 : 3;
}

int check_command(const std::string& path, const std::string& spec_path, bool partial) {
  const auto start = std::chrono::steady_clock::now();
  CertificateFile certificate = read_certificate_file(path);
  const std::size_t n = certificate.claims.size();
  const std::string what = (n || !certificate.diagram ? std::to_string(n) + (n == 1 ? " principle" : " principles") : std::string()) +
                           (n && certificate.diagram ? " and " : "") + (certificate.diagram ? "the fundamental diagram" : "");
  std::cout << "check " << path << ": " << what << (certificate.spec.empty() ? "" : ", made from " + certificate.spec) << "\n";
  if (certificate.claims.empty() && !certificate.diagram) {
    std::cout << "rejected: the certificate proves nothing (no principle, no diagram)\n";
    return code(ExitCode::rejected);
  }
  for (const auto& claim : certificate.claims) {
    // The gist of what is claimed; the whole statement follows a valid check.
    const Box& d = claim.problem.domain;
    auto range = [&](Var x) { return range_or_value(d[static_cast<int>(x)]); };
    std::cout << "  claims on model " << model_info(claim.problem.model, claim.problem.parameters).name << ", leader "
              << to_string(claim.problem.leader.kind) << ", e in " << range(Var::e) << " s, v in " << range(Var::v)
              << " m/s, z in " << (claim.problem.gap_from ? range_or_value(claim.problem.z_range) : range(Var::z)) << " m";
    for (std::size_t k = 0; k < claim.problem.ranged.size(); ++k) {
      const int var = first_parameter_var + static_cast<int>(k);
      std::cout << ", " << variable_name(claim.problem, var) << " in " << range_or_value(d[var]) << " "
                << variable_unit(claim.problem, var);
    }
    std::cout << "\n";
    break;
  }
  if (!spec_path.empty()) {
    Spec spec = read_spec_file(spec_path);
    validate_spec(spec);
    // What takes one value per parameter cannot be the spec's over a range.
    if (certificate.diagram) require_parameter_values(spec, "a fundamental diagram");
    const std::string drift = certificate_drift(certificate, spec);
    if (!drift.empty()) {
      std::cout << "rejected: the certificate does not match " << spec_path << ": " << drift << "\n";
      return code(ExitCode::rejected);
    }
    const std::string missing = partial ? std::string() : certificate_missing(certificate, spec);
    if (!missing.empty()) {
      std::cout << "rejected: " << spec_path << " asks for more than the certificate proves: " << missing << "\n";
      return code(ExitCode::rejected);
    }
    // The statement checked is the spec's, rebuilt from it: the
    // certificate's copy of it is read only to report a difference.
    restate_from_spec(certificate, spec);
    std::cout << "  the statement of every claim is rebuilt from " << spec_path << "\n";
  }
  std::uint64_t leaves = 0;
  if (const auto& d = certificate.diagram) {
    const auto t0 = std::chrono::steady_clock::now();
    const check::CheckOutcome c = check::check_diagram(*d);
    leaves += c.leaves;
    if (!c.valid) {
      std::cout << "rejected: " << c.failure << "\n";
      return code(ExitCode::rejected);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    char line[200];
    std::snprintf(line, sizeof line, "  fundamental diagram of %s, e = %s s, z in [%s, %s] m: one steady speed per spacing, valid  %llu boxes %.1f ms\n",
                  model_info(d->model, d->parameters).name, to_exact_string(d->e).c_str(), to_exact_string(d->z.lo).c_str(),
                  to_exact_string(d->z.hi).c_str(), static_cast<unsigned long long>(c.leaves), ms);
    std::cout << line;
  }
  for (const auto& claim : certificate.claims) {
    const auto t0 = std::chrono::steady_clock::now();
    const check::CheckOutcome c = check::check_claim(claim);
    leaves += c.leaves;
    if (!c.valid) {
      std::cout << "rejected: " << c.failure << "\n";
      return code(ExitCode::rejected);
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    char line[160];
    std::snprintf(line, sizeof line, "  %-24s %-22s valid  %8llu boxes %9.1f ms\n",
                  principle_info(claim.problem.principle).name,
                  claim.one_step && claim.all_time ? "one step, for all time" : claim.one_step ? "one step" : "for all time",
                  static_cast<unsigned long long>(c.leaves), ms);
    std::cout << line;
  }
  std::cout << "what is proved:\n";
  for (const auto& claim : certificate.claims) std::cout << claim_statement(claim);
  if (const auto& d = certificate.diagram)
    std::cout << "  the fundamental diagram of " << model_info(d->model, d->parameters).name << " at e = " << to_exact_string(d->e)
              << " s: one steady speed in [0, mu] for every z in " << range_or_value(d->z) << " m\n";
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char line[120];
  std::snprintf(line, sizeof line, "valid: %s, %llu boxes, %.2f s\n", what.c_str(),
                static_cast<unsigned long long>(leaves), s);
  std::cout << line;
  return code(ExitCode::ok);
}

struct ModelOptions {
  std::string spec_path, model, json;
  std::vector<std::string> assignments;
};

Spec spec_of(const ModelOptions& o, const char* command) {
  if (o.spec_path.empty() == o.model.empty())
    throw InputError("command line", command, "either a spec file or --model NAME (exactly one)");
  Spec spec = o.spec_path.empty() ? default_spec(o.model) : read_spec_file(o.spec_path);
  for (const auto& a : o.assignments) apply_assignment(spec, a);
  validate_spec(spec);
  require_parameter_values(spec, command);
  return spec;
}


// A computed double for the text output, marked as approximate (the JSON
// keeps all its digits): "~1498.999".
std::string g6(double x) { return "~" + readable(x, 7); }

struct PhasesOptions {
  ModelOptions model;
  std::string out;
  std::string v_max, z_max;
  std::vector<std::string> traces;  // "V,Z"
  unsigned cells = 90;
};

int phases_command(const PhasesOptions& o) {
  guard_outputs({o.model.spec_path}, {{"--out", o.out}});
  const Spec spec = spec_of(o.model, "phases");
  if (o.out.empty()) throw InputError("command line", "--out", "an SVG file to write");
  const ParameterSet& ps = spec.parameters;
  const double mu = to_nearest_double(ps[ParameterId::mu]);
  const double zeta = to_nearest_double(ps[ParameterId::zeta]), tau = to_nearest_double(ps[ParameterId::tau]);
  PhaseDiagramOptions opt;
  opt.e = single_step(spec);
  auto read = [](const std::string& text, const char* option, double fallback) {
    if (text.empty()) return fallback;
    const auto q = parse_rational(text);
    if (!q || !(Rational(0) < *q) || Rational(100000) < *q)
      throw InputError("command line", option, "a number in (0, 100000]", text);
    return to_nearest_double(*q);
  };
  opt.v_max = read(o.v_max, "--v-max", mu);
  opt.z_max = read(o.z_max, "--z-max", std::max(60.0, 1.5 * (zeta + mu * tau)));
  opt.columns = o.cells;
  opt.rows = std::max(8u, o.cells * 4 / 5);
  for (const auto& t : o.traces) {
    const auto comma = t.find(',');
    const auto v0 = comma == std::string::npos ? std::nullopt : parse_rational(t.substr(0, comma));
    const auto z0 = comma == std::string::npos ? std::nullopt : parse_rational(t.substr(comma + 1));
    if (!v0 || !z0) throw InputError("command line", "--trace", "V,Z: an initial speed and spacing", t);
    SimulationSetup setup;
    setup.model = spec.model;
    setup.parameters = ps;
    setup.dt = opt.e;
    const Rational cap = opt.e * Rational(200000);
    setup.duration = cap < Rational(300) ? cap : Rational(300);
    setup.v0 = *v0, setup.z0 = *z0;
    opt.traces.push_back(trace_data(setup));
  }
  const std::string title = std::string(model_info(spec.model, spec.parameters).name) + ": phases behind a stationary leader, e = " +
                            to_exact_string(opt.e) + " s";
  write_file_atomically(o.out, phase_diagram_svg(spec.model, ps, opt, title));
  std::cout << "phases of " << model_info(spec.model, spec.parameters).name << " written to " << o.out << "\n";
  return code(ExitCode::ok);
}

int diagram_command(const ModelOptions& o, const std::string& z_max_text, unsigned samples,
                    const std::string& certificate) {
  guard_outputs({o.spec_path}, {{"--json", o.json}, {"--certificate", certificate}});
  const Spec spec = spec_of(o, "diagram");
  // The spacings: --z-max, else the spec's diagram.z_max, else 200 m.
  const auto z_max = z_max_text.empty() ? std::optional<Rational>(spec.diagram ? spec.diagram->z_max : Rational(200))
                                        : parse_rational(z_max_text);
  const Rational zeta = spec.parameters[ParameterId::zeta];
  if (!z_max || !(zeta < *z_max) || Rational(100000) < *z_max)
    throw InputError("command line", "--z-max", "a spacing in (zeta, 100000] m", z_max_text);
  const Rational e = single_step(spec);
  const DiagramResult r =
      fundamental_diagram(spec.model, spec.parameters, e, *z_max, samples, 200000, !certificate.empty());
  if (!certificate.empty()) {
    if (!r.cover) throw InputError("command line", "--certificate", "a certified diagram to write a certificate of",
                                   std::string(to_string(r.verdict)));
    const check::DiagramClaim claim{spec.model, spec.parameters, e, r.z_range, *r.cover};
    write_file_atomically(certificate, diagram_certificate_to_json(o.spec_path.empty() ? "--model " + o.model : o.spec_path,
                                                                   claim).dump(1) + "\n");
  }
  std::ostream& text = o.json == "-" ? std::cerr : std::cout;
  const DiagramShape& sh = r.shape;
  text << "fundamental diagram of " << model_info(spec.model, spec.parameters).name << " (e = " << to_exact_string(e)
       << " s), spacings [" << to_exact_string(r.z_range.lo) << ", " << to_exact_string(r.z_range.hi) << "] m: "
       << to_string(r.verdict) << (r.reason.empty() ? "" : " (" + r.reason + ")") << "\n"
       << (model_info(spec.model, spec.parameters).has_disturbance
               ? "  the noise-free steady state: dawdling 0 at every step, whatever the spec's dawdle range\n"
               : "")
       << "  free-flow speed " << g6(sh.free_flow_speed) << " m/s, critical density "
       << g6(sh.critical_density) << " 1/m (spacing " << g6(sh.critical_spacing)
       << " m), capacity " << g6(sh.capacity) << " 1/s, jam density " << g6(sh.jam_density)
       << " 1/m, wave speed " << g6(sh.wave_speed) << " m/s\n"
       << "  " << (sh.triangular ? "triangular: V = min(v_f, (z - zeta)/T), T = " + g6(sh.time_gap) + " s"
                                 : std::string("not triangular")) << "\n";
  if (!o.json.empty()) {
    nlohmann::json samples_json = nlohmann::json::array();
    for (const auto& d : r.samples)
      samples_json.push_back({{"z", to_exact_string(d.z)}, {"k", d.k}, {"v", {{"lower", d.v.lo}, {"upper", d.v.hi}}},
                              {"q", {{"lower", d.q.lo}, {"upper", d.q.hi}}}});
    nlohmann::json report = format_header(diagram_report_format);
    report.update(nlohmann::json{
        {"spec", spec_to_json(spec)},
        {"e", to_exact_string(e)},
        {"fundamental_diagram",
         {{"verdict", to_string(r.verdict)}, {"reason", r.reason},
          {"spacings", {{"min", to_exact_string(r.z_range.lo)}, {"max", to_exact_string(r.z_range.hi)}}},
          {"shape", {{"free_flow_speed", sh.free_flow_speed}, {"critical_spacing", sh.critical_spacing},
                     {"critical_density", sh.critical_density}, {"capacity", sh.capacity},
                     {"jam_density", sh.jam_density}, {"wave_speed", sh.wave_speed},
                     {"triangular", sh.triangular}, {"time_gap", sh.time_gap}}},
          {"samples", samples_json}, {"boxes", r.boxes}, {"seconds", r.seconds}}}});
    write_file_atomically(o.json, report.dump(2) + "\n");
  }
  switch (r.verdict) {
    case Verdict::certified: return code(ExitCode::ok);
    case Verdict::violated: return code(ExitCode::violated);
    case Verdict::inconclusive: return code(ExitCode::inconclusive);
  }
  return code(ExitCode::usage);
}

int equilibria_command(const ModelOptions& o) {
  guard_outputs({o.spec_path}, {{"--json", o.json}});
  const Spec spec = spec_of(o, "equilibria");
  const Rational e = single_step(spec);
  StopEquilibrium s;
  try {
    s = stop_equilibrium(spec.model, spec.parameters, e);
  } catch (const std::domain_error& err) {
    std::ostream& text = o.json == "-" ? std::cerr : std::cout;
    text << model_info(spec.model, spec.parameters).name << ": " << err.what() << "\n";
    if (!o.json.empty()) {
      nlohmann::json report = format_header(equilibria_report_format);
      report.update(nlohmann::json{{"spec", spec_to_json(spec)}, {"stop", nullptr}, {"reason", err.what()}});
      write_file_atomically(o.json, report.dump(2) + "\n");
    }
    return code(ExitCode::inconclusive);
  }
  auto complex_text = [](const std::complex<double>& c) {
    std::string t = g6(c.real());
    if (c.imag() != 0) t += (c.imag() > 0 ? " + " : " - ") + g6(std::fabs(c.imag())) + "i";
    return t;
  };
  std::ostream& text = o.json == "-" ? std::cerr : std::cout;
  text << model_info(spec.model, spec.parameters).name << ": stop behind a stationary leader at v = 0, z = "
       << readable(s.z) << " m (e = " << readable(e) << " s)\n"
       << "  Jacobian of (a, -v): [[" << g6(s.a_v.mid()) << ", " << g6(s.a_z.mid())
       << "], [-1, 0]]  (da/dv in " << readable(s.a_v, 11) << ", da/dz in " << readable(s.a_z, 11) << ")\n"
       << "  eigenvalues " << complex_text(s.eigenvalues[0]) << ", " << complex_text(s.eigenvalues[1]) << ": "
       << s.classification << (s.backward_travel ? "; the approach spirals through v < 0 (backward travel)" : "")
       << "\n";
  if (!o.json.empty()) {
    nlohmann::json report = format_header(equilibria_report_format);
    report.update(nlohmann::json{
        {"spec", spec_to_json(spec)},
        {"stop", {{"v", 0}, {"z", to_nearest_double(s.z)}, {"z_exact", to_exact_string(s.z)}, {"e", to_exact_string(e)},
                  {"a_v", {{"lower", s.a_v.lo}, {"upper", s.a_v.hi}}},
                  {"a_z", {{"lower", s.a_z.lo}, {"upper", s.a_z.hi}}},
                  {"differentiable", s.differentiable},
                  {"eigenvalues", {{{"re", s.eigenvalues[0].real()}, {"im", s.eigenvalues[0].imag()}},
                                   {{"re", s.eigenvalues[1].real()}, {"im", s.eigenvalues[1].imag()}}}},
                  {"classification", s.classification},
                  {"backward_travel", s.backward_travel}}}});
    write_file_atomically(o.json, report.dump(2) + "\n");
  }
  return code(ExitCode::ok);
}

int principles_command() {
  for (const auto& p : principle_table()) {
    std::cout << p.name << "  (" << (p.order < 0 ? std::string("objective") : "order " + std::to_string(p.order)) << "; "
              << p.equation << ")\n"
              << "    " << p.formula << "\n"
              << "    as a premise: " << (p.premise_form ? p.premise_form : "(none)") << "\n"
              << "    obligations:";
    for (const auto& n : obligation_names(p.id)) std::cout << " " << n;
    std::cout << "\n";
  }
  return code(ExitCode::ok);
}

}  // namespace

int run(int argc, char** argv) {
  // CLI11's Range lets NaN through (every comparison with it is false).
  const CLI::Validator finite(
      [](std::string& input) {
        const double x = std::strtod(input.c_str(), nullptr);
        return std::isfinite(x) ? std::string() : "a finite number, not " + input;
      },
      "", "finite");
  CLI::App app{"cfcert: formal verification of car-following models"};
  app.set_version_flag("--version", std::string("cfcert ") + CFCERT_VERSION);
  app.require_subcommand(1);

  std::string models_formula;
  auto* models_app = app.add_subcommand("models", "List every model with its parameters (unit, default, valid range)");
  models_app->add_option("--formula", models_formula,
                         "Print the built-in model NAME written as a custom model (docs/custom-models.md)");

  SimulateOptions sim;
  CLI::App* simulate = app.add_subcommand("simulate", "Simulate a lead-vehicle problem and summarise the trace");
  simulate->add_option("spec", sim.spec_path, "Spec file (JSON; docs/spec.md)");
  simulate->add_option("--model", sim.model, "Model name, instead of a spec file");
  simulate->add_option("--set", sim.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  simulate->add_option("--csv", sim.csv, "Write the trace as CSV to FILE");
  simulate->add_option("--json", sim.json, "Write the JSON report to FILE ('-' for standard output)");
  simulate->add_option("--figure", sim.figure, "Write the trace's six-panel figure to FILE (SVG; docs/report.md)");
  simulate->add_option("--arithmetic", sim.arithmetic,
                       "double (default), interval (outward-rounded), qr (intervals by Lohner's QR method) or exact")
      ->check(CLI::IsMember({"double", "interval", "qr", "exact"}));
  simulate->footer(simulate_footer());

  CertifyOptions cert;
  CLI::App* certify = app.add_subcommand("certify", "Certify one-step principles over a domain by branch and bound");
  certify->add_option("spec", cert.spec_paths, "Spec files (JSON; docs/spec.md); several give one summary and the worst exit code");
  certify->add_option("--model", cert.model, "Model name, instead of a spec file");
  certify->add_option("--set", cert.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  certify->add_option("--sumo", cert.sumo, "FILE#VTYPE: a SUMO vType of a route file, instead of a spec (docs/sumo.md)");
  certify->add_option("--principle", cert.principles, "Certify only this principle, with default premises (repeatable)");
  certify->add_option("--json", cert.json, "Write the JSON report to FILE ('-' for standard output)");
  certify->add_option("--traces", cert.traces, "Write the CSV of every violating for-all-time trace into DIR")
      ->check(CLI::ExistingDirectory);
  certify->add_option("--certificate", cert.certificate,
                      "Write the proof of every certified verdict to FILE, for cfcert check (docs/certificate.md)");
  certify->add_option("--report", cert.report, "Write the HTML report (index.html, report.md, trace CSVs) into DIR (docs/report.md)");
  certify->add_option("--junit", cert.junit, "Write JUnit XML to FILE: a test case per principle and question (docs/ci.md)");
  certify->add_option("--max-boxes", cert.max_boxes, "Boxes per obligation before giving up (default 200000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000000}));
  certify->add_option("--max-depth", cert.max_depth, "Splits per box before giving up (default 64)")
      ->check(CLI::Range(0, 1000));
  certify->add_option("--time-limit", cert.time_limit, "Seconds per principle, 0 for none (default 60)")
      ->check(finite)
      ->check(CLI::Range(0.0, 86400.0));
  certify->add_option("--threads", cert.threads, "Worker threads (default: one per hardware thread)")
      ->check(CLI::Range(0u, 256u));
  certify->add_flag("!--no-progress", cert.progress,
                    "No progress line on standard error (shown only when it is a terminal)");
  certify->footer("Exit codes: 0 all certified, 1 a principle violated, 3 none violated but some inconclusive,\n"
                  "2 bad input, 4 a file could not be written. Principles: cfcert principles.");

  std::string replay_path;
  CLI::App* replay = app.add_subcommand("replay", "Re-check counterexamples exactly (a certify report or one counterexample)");
  replay->add_option("file", replay_path, "JSON file")->required();
  replay->footer("Exit codes: 0 every counterexample confirmed, 1 one is not, 2 bad input.");

  RegionOptionsCli reg;
  CLI::App* region = app.add_subcommand("region", "Pave a spec's parameter ranges into certified, violated and inconclusive regions (docs/regions.md)");
  region->add_option("spec", reg.spec_path, "Spec file with at least one parameter range (JSON; docs/spec.md)")->required();
  region->add_option("--set", reg.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  region->add_option("--principle", reg.principles, "Only this principle, with default premises (repeatable)");
  region->add_option("--resolution", reg.resolutions, "NAME=WIDTH: do not split that parameter below WIDTH (default: its range / 64, / 16 for two parameters, / 8 for more)");
  region->add_option("--json", reg.json, "Write the region report to FILE ('-' for standard output)");
  region->add_option("--csv", reg.csv, "Write a row per region to FILE");
  region->add_option("--svg", reg.svg, "Write the map of the regions to FILE (SVG)");
  region->add_option("--report", reg.report, "Write the HTML report (index.html with the map, and the JSON, CSV and SVG) into DIR");
  region->add_option("--max-regions", reg.max_regions, "Regions certified per principle before the rest are left inconclusive (default 4096)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10000000}));
  region->add_option("--boxes-per-region", reg.boxes_per_region, "One-step boxes per obligation of each region (default 20000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1000000000}));
  region->add_option("--time-limit", reg.time_limit, "Seconds per principle's paving, 0 for none (default 600)")
      ->check(finite)
      ->check(CLI::Range(0.0, 86400.0));
  region->add_option("--threads", reg.threads, "Worker threads of each region (default: one per hardware thread)")
      ->check(CLI::Range(0u, 256u));
  region->add_flag("!--no-progress", reg.progress, "No progress line on standard error (shown only when it is a terminal)");
  region->footer("Exit codes: 0 every region certified, 1 a region violated, 3 none violated but some inconclusive,\n"
                 "2 bad input, 4 a file could not be written.");

  PhasesOptions ph;
  CLI::App* phases = app.add_subcommand("phases", "The phase diagram in the (v, z) plane behind a stationary leader, as SVG");
  phases->add_option("spec", ph.model.spec_path, "Spec file (JSON; docs/spec.md)");
  phases->add_option("--model", ph.model.model, "Model name, instead of a spec file");
  phases->add_option("--set", ph.model.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  phases->add_option("--out", ph.out, "The SVG file to write")->required();
  phases->add_option("--v-max", ph.v_max, "Largest speed shown, m/s (default mu)");
  phases->add_option("--z-max", ph.z_max, "Largest spacing shown, m (default max(60, 1.5 (zeta + mu tau)))");
  phases->add_option("--trace", ph.traces, "V,Z: overlay the trace from this state (repeatable)");
  phases->add_option("--cells", ph.cells, "Cells along v (default 90)")->check(CLI::Range(4u, 400u));
  phases->footer("Exit codes: 0 written, 2 bad input, 4 the file could not be written.");

  MatrixOptions mat;
  CLI::App* matrix = app.add_subcommand("matrix", "The model x principle table of verdicts over specs, in Markdown");
  matrix->add_option("specs", mat.spec_paths, "Spec files (JSON; docs/spec.md)")->required();
  matrix->add_option("--out", mat.out, "Write the Markdown to FILE instead of standard output");
  matrix->add_flag("!--no-progress", mat.progress,
                   "No progress line on standard error (shown only when it is a terminal)");
  matrix->add_option("--max-boxes", mat.max_boxes, "Boxes per obligation before giving up (default 50000)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}));
  matrix->add_option("--time-limit", mat.time_limit, "Seconds per principle, 0 for none (default 0: the same verdicts on every machine)")
      ->check(finite)
      ->check(CLI::Range(0.0, 86400.0));
  matrix->footer("Exit codes: 0 all certified, 1 some violated, 3 none violated but some inconclusive, 2 bad input.");

  std::string check_path, check_spec;
  bool check_partial = false, check_all = false;
  CLI::App* check = app.add_subcommand("check", "Re-validate a certificate without the search engines (docs/certificate.md)");
  check->add_option("certificate", check_path, "Certificate file (JSON)")->required();
  check->add_option("--spec", check_spec,
                    "Check the certificate against this spec: the statement is rebuilt from it, and every principle "
                    "and question it asks must be proved");
  check->add_flag("--partial", check_partial, "With --spec: accept a certificate that proves only some of what the spec asks")
      ->needs(check->get_option("--spec"));
  check->add_flag("--require-all", check_all, "With --spec: every principle of the spec must be proved (the default)")
      ->needs(check->get_option("--spec"))
      ->excludes(check->get_option("--partial"));
  check->footer("Exit codes: 0 valid, 6 rejected (the first failing obligation is named), 2 bad input.");

  app.add_subcommand("principles", "List the principles: id, order, formula, equation, premise form");

  ModelOptions diag;
  std::string z_max;
  unsigned samples = 64;
  CLI::App* diagram = app.add_subcommand("diagram", "The fundamental diagram: one steady speed per density, and its shape");
  diagram->add_option("spec", diag.spec_path, "Spec file (JSON; docs/spec.md)");
  diagram->add_option("--model", diag.model, "Model name, instead of a spec file");
  diagram->add_option("--set", diag.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  diagram->add_option("--z-max", z_max, "Largest spacing covered, m (default: the spec's diagram.z_max, else 200)");
  diagram->add_option("--samples", samples, "Spacings at which V is enclosed (default 64)")->check(CLI::Range(3u, 100000u));
  diagram->add_option("--json", diag.json, "Write the JSON report to FILE ('-' for standard output)");
  std::string diagram_certificate;
  diagram->add_option("--certificate", diagram_certificate,
                      "Write the proof of a certified diagram to FILE, for cfcert check (docs/certificate.md)");
  diagram->footer("Exit codes: 0 well defined (one steady speed at every spacing), 1 not, 3 undecided, 2 bad input.");

  ModelOptions eq;
  CLI::App* equilibria = app.add_subcommand("equilibria", "The stop behind a stationary leader: Jacobian, eigenvalues, kind");
  equilibria->add_option("spec", eq.spec_path, "Spec file (JSON; docs/spec.md)");
  equilibria->add_option("--model", eq.model, "Model name, instead of a spec file");
  equilibria->add_option("--set", eq.assignments, "NAME=VALUE: override a parameter or setting (repeatable)");
  equilibria->add_option("--json", eq.json, "Write the JSON report to FILE ('-' for standard output)");
  equilibria->footer("Exit codes: 0 the stop found and classified, 3 no isolated stop, 2 bad input.");

  AuditOptions audit_options;
  CLI::App* audit = app.add_subcommand("audit", "Check recorded trajectories (SUMO FCD, or CSV) against the principles");
  audit->add_option("file", audit_options.file, "SUMO's --fcd-output (XML), or a CSV: id,t,x,v,lane[,leader]")->required();
  audit->add_option("--spec", audit_options.spec_path, "The vehicles' parameters: a spec");
  audit->add_option("--sumo", audit_options.sumo, "The vehicles' parameters: FILE#VTYPE of a SUMO route file");
  audit->add_option("--set", audit_options.assignments, "NAME=VALUE: override a parameter (repeatable)");
  audit->add_option("--principle", audit_options.principles, "Check only this principle (repeatable)");
  audit->add_option("--json", audit_options.json, "Write the JSON report to FILE ('-' for standard output)");
  audit->add_option("--report", audit_options.report,
                    "Write an HTML report to the folder DIR: the table and the worst pair's six panels per violated principle");
  audit->footer("Exit codes: 0 every principle kept, 1 some violated, 2 bad input, 4 cannot write.");

  SumoOptions sumo_options;
  CLI::App* sumo = app.add_subcommand("sumo", "SUMO interop: a vType as a spec, a spec as a vType (docs/sumo.md)");
  sumo->require_subcommand(1);
  CLI::App* sumo_import = sumo->add_subcommand("import", "Write the spec of a SUMO vType (standard output, or --out)");
  sumo_import->add_option("file", sumo_options.file, "SUMO route file (.rou.xml) holding the vType")->required();
  sumo_import->add_option("--vtype", sumo_options.vtype, "The vType's id")->required();
  sumo_import->add_option("--step-length", sumo_options.step_length, "SUMO's --step-length, s (default 1)");
  sumo_import->add_option("--lane-speed", sumo_options.lane_speed,
                          "The lane's speed limit, m/s: the desired speed is then min(maxSpeed, lane speed x speedFactor)");
  sumo_import->add_option("--out", sumo_options.out, "Write the spec to FILE");
  sumo_import->footer("Exit codes: 0 written, 2 bad input (file, vType or attribute named), 4 cannot write.");
  CLI::App* sumo_export = sumo->add_subcommand("export", "Write a SUMO route file with the vType of a spec's SUMO model");
  sumo_export->add_option("spec", sumo_options.spec_path, "Spec file of a SUMO model (sumo-idm, sumo-krauss)")->required();
  sumo_export->add_option("--lane-speed", sumo_options.lane_speed,
                          "The lane's speed limit, m/s: a mu range becomes the speed factor's cut-offs on it");
  sumo_export->add_option("--id", sumo_options.id, "The vType's id (default cfcert)");
  sumo_export->add_option("--out", sumo_options.out, "Write the route file to FILE");
  sumo_export->footer("Exit codes: 0 written, 2 bad input (not a SUMO model, a parameter that ranges), 4 cannot write.");

  remove_temporaries_on_signal();
  // An unknown command or option before any command is named as such, with
  // the nearest command (CLI11 would only say that a command is required).
  if (argc > 1) {
    const std::string first = argv[1];
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const bool known = std::find(names.begin(), names.end(), first) != names.end();
    const bool flag = first == "--help" || first == "-h" || first == "--version";
    if (!known && !flag) {
      const auto distance = [](const std::string& a, const std::string& b) { return edit_distance(a, b); };
      std::string listed;  // from the command table, so it cannot go stale
      for (std::size_t i = 0; i < names.size(); ++i)
        listed += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
      std::string nearest = names.empty() ? std::string() : names.front();
      for (const auto& n : names)
        if (distance(first, n) < distance(first, nearest)) nearest = n;
      std::cerr << "cfcert: error: command line: " << (first.rfind('-', 0) == 0 ? "unknown option " : "unknown command ")
                << (first.size() > 40 ? first.substr(0, 37) + "..." : first)
                << (first.rfind('-', 0) == 0 ? std::string("; options come after a command")
                    : first == "version" || first == "help"
                        ? "; did you mean --" + first + "?"
                    : distance(first, nearest) <= std::max<std::size_t>(2, first.size() / 3)
                        ? "; did you mean " + nearest + "?"
                        : "; the commands are " + listed)
                << "\nRun with --help for the commands.\n";
      return code(ExitCode::usage);
    }
  }
  try {
    app.parse(argc, argv);
    if (certify->parsed()) cert.computing_options = computing_options(argc, argv, cert.spec_paths);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? code(ExitCode::ok) : code(ExitCode::usage);  // --help, --version
    std::cerr << "cfcert: error: command line: " << e.what() << "\n" << "Run with --help for more information.\n";
    return code(ExitCode::usage);
  }

  try {
    if (app.got_subcommand("models")) return models_command(models_formula);
    if (simulate->parsed()) return simulate_command(sim);
    if (certify->parsed()) return certify_command(cert);
    if (replay->parsed()) return replay_command(replay_path);
    if (check->parsed()) return check_command(check_path, check_spec, check_partial);
    if (matrix->parsed()) return matrix_command(mat);
    if (phases->parsed()) return phases_command(ph);
    if (region->parsed()) return region_command(reg);
    if (app.got_subcommand("principles")) return principles_command();
    if (diagram->parsed()) return diagram_command(diag, z_max, samples, diagram_certificate);
    if (equilibria->parsed()) return equilibria_command(eq);
    if (sumo_import->parsed()) return sumo_import_command(sumo_options);
    if (audit->parsed()) return audit_command(audit_options);
    if (sumo_export->parsed()) return sumo_export_command(sumo_options);
  } catch (const InputError& e) {
    std::cerr << "cfcert: error: " << e.what() << "\n";
    return code(ExitCode::usage);
  } catch (const IoError& e) {
    std::cerr << "cfcert: error: " << e.what() << "\n";
    return code(ExitCode::io_error);
  } catch (const std::bad_alloc&) {
    std::cerr << "cfcert: internal error: out of memory\n";
    return code(ExitCode::internal);
  } catch (const std::exception& e) {
    // A bug, not bad input: said as such, never as a verdict.
    std::cerr << "cfcert: internal error: " << e.what() << "\n";
    return code(ExitCode::internal);
  }
  return code(ExitCode::usage);
}

}  // namespace cfcert::cli
