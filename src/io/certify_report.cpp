#include "cfcert/io/certify_report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/formats.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/readable.hpp"
#include "cfcert/io/simulation_report.hpp"

namespace cfcert {

using nlohmann::json;

namespace {

std::string decimal(const Rational& q) { return decimal_text(q); }

bool reads_parameter(const CertifyProblem& p, ParameterId id) {
  const auto& m = model_info(p.model, p.parameters).parameters;
  const auto& pp = principle_parameters();
  return std::find(m.begin(), m.end(), id) != m.end() || std::find(pp.begin(), pp.end(), id) != pp.end();
}

json names(const std::vector<PrincipleId>& ids) {
  json out = json::array();
  for (PrincipleId id : ids) out.push_back(principle_info(id).name);
  return out;
}

json leader_to_json_impl(const LeaderAssumption& l) {
  json out = {{"type", to_string(l.kind)}};
  if (l.kind == LeaderClass::braking) out["decel"] = to_exact_string(l.decel);
  if (l.kind == LeaderClass::bounded) {
    out["max_speed"] = to_exact_string(l.max_speed);
    if (l.max_accel) out["max_accel"] = to_exact_string(*l.max_accel);
    if (l.max_decel) out["max_decel"] = to_exact_string(*l.max_decel);
  }
  return out;
}

json box_to_json(const CertifyProblem& p, const Box& box) {
  json out = json::object();
  const auto free = free_variables(p);
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    out[variable_name(p, i)] = {{"min", to_exact_string(box[i].lo)}, {"max", to_exact_string(box[i].hi)}};
  }
  return out;
}

json stats_to_json(const CertifyStats& s) {
  return {{"boxes", s.boxes},
          {"proved", s.proved},
          {"discarded", s.discarded},
          {"undefined", s.undefined},
          {"partly_undefined", s.partly_undefined},
          {"split", s.split},
          {"exact_checks", s.exact_checks},
          {"monotone_decisions", s.monotone_decisions},
          {"depth", s.depth},
          {"seconds", s.seconds}};
}

std::string short_text(const Rational& q) { return readable(q); }

std::string range_text(const Range& r) {
  if (r.lo == r.hi) return short_text(r.lo);
  return "[" + short_text(r.lo) + ", " + short_text(r.hi) + "]";
}

std::string value_text(const RationalInterval& x) { return readable(x); }

}  // namespace

json leader_to_json(const LeaderAssumption& l) { return leader_to_json_impl(l); }

std::string negated_relation(const std::string& relation) {
  if (relation == ">=") return "<";
  if (relation == ">") return "<=";
  if (relation == "<=") return ">";
  if (relation == "<") return ">=";
  return "vs";
}

Bounds trace_margin(const Bounds& lhs, const std::string& relation, const Bounds& rhs) {
  const bool upper = relation == "<=" || relation == "<";
  const Bounds& big = upper ? rhs : lhs;
  const Bounds& small = upper ? lhs : rhs;
  return {big.lo - small.hi, big.hi - small.lo};
}

std::string violated_sides(const std::string& left, const std::string& relation, const std::string& right,
                           const std::string& margin) {
  std::string out = "left " + left + " " + negated_relation(relation) + " right " + right;
  if (!margin.empty()) out += " (margin " + margin + ")";
  return out;
}

json value_to_json(const RationalInterval& x) {
  if (x.is_point()) return {{"exact", to_exact_string(x.lower())}, {"decimal", decimal(x.lower())}};
  return {{"lower", to_exact_string(x.lower())},
          {"upper", to_exact_string(x.upper())},
          {"decimal", format_double(num::approx(x))}};
}

json counterexample_to_json(const CertifyProblem& p, const Counterexample& cx) {
  // A ranging parameter's value is the counterexample's: the replay is of
  // one parameter set.
  ParameterSet at = p.parameters;
  for (std::size_t k = 0; k < p.ranged.size(); ++k)
    at.set(p.ranged[k], cx.point[static_cast<std::size_t>(first_parameter_var) + k]);
  json params = json::object();
  for (const auto& info : parameter_table())
    if (reads_parameter(p, info.id)) params[info.name] = to_exact_string(at[info.id]);
  json point = json::object();
  const auto free = free_variables(p);
  for (int i = 0; i < first_parameter_var; ++i)
    if (free[static_cast<std::size_t>(i)]) {
      // The spacing itself where the problem's variable is a gap.
      const Rational x = i == static_cast<int>(Var::z) ? spacing_at(p, cx.point) : cx.point[i];
      point[var_name(static_cast<Var>(i))] = {{"exact", to_exact_string(x)}, {"decimal", decimal(x)}};
    }
  json out = {{"principle", principle_info(p.principle).name},
              {"obligation", cx.obligation},
              {"formula", cx.formula},
              {"model", model_info(p.model, p.parameters).name},
              {"parameters", params},
              {"leader", leader_to_json(p.leader)},
              {"premises", names(p.premises)},
              {"point", point},
              {"defined", certainly(cx.check.defined)}};
  if (p.principle == PrincipleId::maximum_speed) out["constraints"] = names(p.options.maximum_speed_constraints);
  add_custom_model_fields(out, p.parameters);
  if (!p.ranged.empty()) {  // which of the parameters are the range's witness value
    json w = json::object();
    for (std::size_t k = 0; k < p.ranged.size(); ++k) w[parameter_info(p.ranged[k]).name] = to_exact_string(at[p.ranged[k]]);
    out["parameter_point"] = w;
  }
  if (certainly(cx.check.defined)) {
    out["relation"] = cx.check.relation;  // lhs relation rhs is what the formula asks
    out["values"] = {{"v_next", value_to_json(cx.check.v_next)},
                     {"z_next", value_to_json(cx.check.z_next)},
                     {"lhs", value_to_json(cx.check.lhs)},
                     {"rhs", value_to_json(cx.check.rhs)},
                     {"margin", value_to_json(cx.check.margin)}};
  } else {
    out["issue"] = to_string(cx.check.issue);
  }
  return out;
}

Verdict overall_verdict(const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time) {
  std::vector<Verdict> all;
  for (const auto& r : results) all.push_back(r.verdict);
  for (const auto& a : all_time) all.push_back(a.result.verdict);
  Verdict v = Verdict::certified;
  for (Verdict x : all) {
    if (x == Verdict::violated) return Verdict::violated;
    if (x == Verdict::inconclusive) v = Verdict::inconclusive;
  }
  return v;
}

namespace {
json bounds_json(const Bounds& b) { return {{"lower", b.lo}, {"upper", b.hi}}; }

json all_time_to_json(const CertifyProblem& p, const AllTimeReport& a) {
  const AllTimeResult& r = a.result;
  json out = {{"verdict", to_string(r.verdict)},
              {"method", r.method},
              {"notes", r.notes},
              {"stats", {{"traces", r.traces}, {"steps", r.steps}, {"boxes", r.boxes}, {"seconds", r.seconds}}}};
  if (r.verdict == Verdict::certified && r.grid) {
    const GridResult& g = *r.grid;
    std::uint32_t k_min = 0, k_max = 0;
    for (std::uint32_t k : g.invariant_steps) {
      k_min = k_min == 0 ? k : std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
    out["grid"] = {{"region", {{"v", {{"min", to_exact_string(g.v.lo)}, {"max", to_exact_string(g.v.hi)}}},
                               {"z", {{"min", to_exact_string(g.z.lo)}, {"max", to_exact_string(g.z.hi)}}}}},
                   {"cells", g.leaves},
                   {"invariant_cells", g.invariant.size()},
                   {"violating_cells", g.bad},
                   {"uniform_cells", g.uniform_leaves},
                   {"depth", g.depth},
                   {"steps_per_cell", {{"min", k_min}, {"max", k_max}}},
                   {"model_steps", g.model_steps},
                   {"seconds", g.seconds}};
    if (g.leader) {
      out["grid"]["leader"] = {{"min", to_exact_string(g.leader->lo)}, {"max", to_exact_string(g.leader->hi)}};
      out["grid"]["leader_dimension"] = g.leader_axis;
    }
    if (r.lead_in)
      out["grid"]["lead_in"] = {{"steps", r.lead_in->steps},
                                {"arithmetic", to_string(r.lead_in->arithmetic)},
                                {"time", to_exact_string(r.lead_in->e * Rational(static_cast<long>(r.lead_in->steps)))},
                                {"end", {{"v", bounds_json(r.lead_in->v_end)}, {"z", bounds_json(r.lead_in->z_end)}}}};
    if (!r.tubes.empty()) {
      json tubes = json::array();
      for (const LeadIn& l : r.tubes)
        tubes.push_back({{"v", {{"min", to_exact_string(l.v0)}, {"max", to_exact_string(*l.v0_to)}}},
                         {"steps", l.steps},
                         {"time", to_exact_string(l.e * Rational(static_cast<long>(l.steps)))},
                         {"end", {{"v", bounds_json(l.v_end)}, {"z", bounds_json(l.z_end)}}}});
      out["grid"]["tubes"] = std::move(tubes);
    }
  } else if (r.verdict == Verdict::certified && r.method == "defined everywhere") {
    // nothing more to say: the method is the proof
  } else if (r.verdict == Verdict::certified) {
    json templates = json::array();
    for (const auto& t : r.templates) templates.push_back(to_string(t));
    out["invariant"] = {{"premises", names(r.invariant_premises)}, {"templates", templates}};
    if (r.reached_after) out["invariant"]["reached_after"] = r.reached_after;
    if (r.relaxed.any()) out["invariant"]["unbounded"] = unbounded_json(r.relaxed);
    if (r.core)
      out["invariant"]["core"] = {{"level_set", to_string(r.core->level_set)},
                                  {"v", {{"min", to_exact_string(r.core->v.lo)}, {"max", to_exact_string(r.core->v.hi)}}},
                                  {"z", {{"min", to_exact_string(r.core->z.lo)}, {"max", to_exact_string(r.core->z.hi)}}}};
  }
  if (r.violation) {
    const TraceViolation& v = *r.violation;
    json initial = {{"v", {{"exact", to_exact_string(v.v0)}, {"decimal", decimal(v.v0)}}},
                    {"z", {{"exact", to_exact_string(v.z0)}, {"decimal", decimal(v.z0)}}}};
    if (v.setup.leader.kind != LeaderKind::stationary)
      initial["v_leader"] = {{"exact", to_exact_string(v.v_leader0)}, {"decimal", decimal(v.v_leader0)}};
    json leader = {{"type", to_string(v.setup.leader.kind)}};
    if (v.setup.leader.kind != LeaderKind::stationary) leader["speed"] = to_exact_string(v.setup.leader.speed);
    if (v.setup.leader.kind == LeaderKind::braking) leader["decel"] = to_exact_string(v.setup.leader.decel);
    json violation = {{"initial_state", initial},
                      {"step", v.step},
                      {"time", {{"exact", to_exact_string(v.time)}, {"decimal", decimal(v.time)}}},
                      {"obligation", v.obligation},
                      {"formula", v.formula},
                      {"state", {{"v", bounds_json(v.v)}, {"z", bounds_json(v.z)}, {"v_leader", bounds_json(v.v_leader)}}},
                      {"replay", {{"dt", to_exact_string(v.setup.dt)},
                                  {"T", to_exact_string(v.setup.duration)},
                                  {"v0", to_exact_string(v.setup.v0)},
                                  {"z0", to_exact_string(v.setup.z0)},
                                  {"leader", leader}}}};
    // What `cfcert replay` needs besides: the model and its parameters,
    // the principle, and the dawdling of every step.
    json& replay = violation["replay"];
    replay["model"] = model_info(v.setup.model, v.setup.parameters).name;
    json params = json::object();
    for (const auto& info : parameter_table())
      if (reads_parameter(p, info.id)) params[info.name] = to_exact_string(v.setup.parameters[info.id]);
    replay["parameters"] = params;
    add_custom_model_fields(replay, v.setup.parameters);
    replay["principle"] = principle_info(p.principle).name;
    replay["obligation"] = v.obligation;
    replay["step"] = v.step;
    if (p.principle == PrincipleId::maximum_speed) replay["constraints"] = names(p.options.maximum_speed_constraints);
    if (model_info(v.setup.model, v.setup.parameters).has_disturbance) {
      replay["dawdle"] = to_exact_string(v.setup.dawdle);
      json changes = json::array();
      for (const auto& c : v.setup.dawdle_changes) changes.push_back({{"step", c.step}, {"dawdle", to_exact_string(c.dawdle)}});
      replay["dawdle_changes"] = changes;
    }
    if (v.obligation != "defined") {
      violation["lhs"] = bounds_json(v.lhs);
      violation["relation"] = v.relation;
      violation["rhs"] = bounds_json(v.rhs);
    }
    if (!v.parameter_point.empty()) {
      json at = json::object();
      for (const auto& [id, value] : v.parameter_point) at[parameter_info(id).name] = to_exact_string(value);
      violation["parameter_point"] = at;
    }
        if (!a.trace_csv.empty()) violation["trace_csv"] = a.trace_csv;
    out["violation"] = violation;
  }
  if (a.metrics) out["metrics"] = summary_to_json(*a.metrics);
  else if (!a.metrics_note.empty()) out["metrics_note"] = a.metrics_note;
  return out;
}
}  // namespace

json all_time_json(const CertifyProblem& problem, const AllTimeReport& report) { return all_time_to_json(problem, report); }

std::string all_time_detail(const AllTimeReport& report) {
  const AllTimeResult& r = report.result;
  std::string detail;
  if (r.violation) {
    const TraceViolation& v = *r.violation;
    for (const auto& [id, value] : v.parameter_point) detail += std::string(parameter_info(id).name) + " = " + short_text(value) + ", ";
    detail += "from v = " + short_text(v.v0) + " m/s, z = " + short_text(v.z0) + " m: at t = " + short_text(v.time) +
             " s (step " + std::to_string(v.step) + ") " + v.formula + " fails";
    if (v.obligation != "defined") {
      const auto [left, right] = readable_apart(v.lhs, v.rhs);
      detail += ": " + violated_sides(left, v.relation, right, readable(trace_margin(v.lhs, v.relation, v.rhs)));
    }
  } else if (r.verdict == Verdict::certified && r.grid) {
    const GridResult& g = *r.grid;
    if (r.lead_in)
      detail = "proved trace of " + std::to_string(r.lead_in->steps) + " steps (" +
               short_text(r.lead_in->e * Rational(static_cast<long>(r.lead_in->steps))) + " s), then ";
    if (!r.tubes.empty()) {
      std::uint64_t steps = 0;
      for (const LeadIn& l : r.tubes) steps += l.steps;
      detail = std::to_string(r.tubes.size()) + " proved tubes from the line (" + std::to_string(steps) + " steps), then ";
    }
    detail += std::to_string(g.invariant.size()) + " of " + std::to_string(g.leaves) + " cells of v in [" +
              short_text(g.v.lo) + ", " + short_text(g.v.hi) + "] m/s, z in [" + short_text(g.z.lo) + ", " +
              short_text(g.z.hi) + "] m" +
              (g.leader_axis ? ", v_L in [" + short_text(g.leader->lo) + ", " + short_text(g.leader->hi) + "] m/s" : "") +
              " invariant";
  } else if (r.verdict == Verdict::certified && r.method == "defined everywhere") {
    detail = "the update is defined at every state, wherever the trajectories go";
  } else if (r.verdict == Verdict::certified) {
    detail = r.relaxed.any() ? "invariant: every state" : "invariant: domain";
    for (PrincipleId id : r.invariant_premises) detail += std::string(" & ") + principle_info(id).premise_form;
    for (const auto& t : r.templates) detail += " & " + to_string(t);
    if (r.reached_after) detail += ", entered after one step";
    if (r.relaxed.any()) detail += ", unbounded in v and z";
    if (r.core) detail += ", or " + to_string(*r.core);
  } else if (!r.notes.empty()) {
    detail = r.notes.back();
  }
  return detail;
}

std::string all_time_table(const std::vector<CertifyProblem>& problems, const std::vector<AllTimeReport>& all_time) {
  std::ostringstream out;
  out << std::left << std::setw(24) << "principle" << std::setw(14) << "for all time" << std::setw(28) << "method"
      << std::right << std::setw(9) << "time" << "  detail\n";
  for (std::size_t i = 0; i < problems.size() && i < all_time.size(); ++i) {
    const AllTimeResult& r = all_time[i].result;
    std::ostringstream time;
    time << std::fixed << std::setprecision(3) << r.seconds << " s";
    const std::string detail = all_time_detail(all_time[i]);
    out << std::left << std::setw(24) << principle_info(problems[i].principle).name << std::setw(14)
        << to_string(r.verdict) << std::setw(28) << (r.method.empty() ? "-" : r.method) << std::right << std::setw(9)
        << time.str() << "  " << detail << "\n";
  }
  return out.str();
}

json certify_report(const Spec& spec, const CertifyBudget& budget, const std::vector<CertifyProblem>& problems,
                    const std::vector<CertifyResult>& results, const std::vector<AllTimeReport>& all_time) {
  json principles = json::array();
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyProblem& p = problems[i];
    const CertifyResult& r = results[i];
    const PrincipleInfo& info = principle_info(p.principle);
    json obligations = json::array();
    for (const auto& o : r.obligations)
      obligations.push_back({{"name", o.name}, {"formula", o.formula}, {"verdict", to_string(o.verdict)},
                             {"stats", stats_to_json(o.stats)}});
    json one_step = {{"verdict", to_string(r.verdict)},
                     {"vacuous", r.vacuous},
                     {"obligations", obligations},
                     {"stats", stats_to_json(r.stats)}};
    if (r.counterexample) one_step["counterexample"] = counterexample_to_json(p, *r.counterexample);
    if (r.verdict == Verdict::inconclusive) {
      json boxes = json::array();
      for (const auto& u : r.unresolved) boxes.push_back({{"box", box_to_json(p, u.box)}, {"reason", u.reason}});
      one_step["unresolved"] = boxes;
      one_step["unresolved_total"] = r.unresolved_total;
    }
    json entry = {{"id", info.name},
                  {"formula", info.formula},
                  {"equation", info.equation},
                  {"order", info.order},
                  {"premises", names(p.premises)},
                  {"domain", box_to_json(p, p.domain)},
                  {"one_step", one_step}};
    if (p.principle == PrincipleId::maximum_speed) entry["constraints"] = names(p.options.maximum_speed_constraints);
    // An open end: the domain's end there is the search's window.
    if (p.unbounded.any()) entry["unbounded"] = unbounded_json(p.unbounded);
    if (i < all_time.size()) entry["all_time"] = all_time_to_json(p, all_time[i]);
    principles.push_back(entry);
  }
  const Verdict v = overall_verdict(results, all_time);
  const int exit_code = v == Verdict::certified ? 0 : v == Verdict::violated ? 1 : 3;
  json out = format_header(certify_report_format);
  out.update(json{{"spec", spec_to_json(spec)},
          {"budget", {{"max_boxes", budget.max_boxes}, {"max_depth", budget.max_depth},
                      {"time_limit", budget.time_limit}}},
          {"verdict", to_string(v)},
          {"exit_code", exit_code},
          {"principles", principles}});
  return out;
}

std::string counterexample_line(const CertifyProblem& p, const Counterexample& cx) {
  std::ostringstream out;
  const auto free = free_variables(p);
  bool first = true;
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    if (i == static_cast<int>(Var::z)) out << (first ? "" : ", ") << "z = " << short_text(spacing_at(p, cx.point)) << " m";
    else out << (first ? "" : ", ") << variable_name(p, i) << " = " << short_text(cx.point[i]) << unit_suffix(variable_unit(p, i).c_str());
    // A custom model's input: the value the dawdle variable stands for.
    const CustomModel* m = p.parameters.custom();
    if (m && m->source.input && !m->unit_input && (i == static_cast<int>(Var::dawdle) || i == static_cast<int>(Var::dawdle2)))
      out << " (" << m->source.input->name << " = "
          << short_text(m->source.input->min + (m->source.input->max - m->source.input->min) * cx.point[i]) << ")";
    first = false;
  }
  const PointCheck& c = cx.check;
  out << ": " << cx.formula;
  if (cx.obligation == "defined") {
    out << (certainly_not(c.defined) ? " fails (" + std::string(to_string(c.issue)) + ")"
            : certainly(c.defined)   ? " holds: the update is defined there"
                                     : " is undecided there");
    return out.str();
  }
  if (!certainly(c.defined)) return out.str() + " is not decided: the update is not certainly defined there (" + to_string(c.issue) + ")";
  const auto [left, right] = readable_apart(c.lhs, c.rhs);
  if (certainly_not(c.holds))
    out << " fails: " << violated_sides(left, c.relation, right, value_text(c.margin));
  else if (certainly(c.holds))
    out << " holds: left " << left << " " << c.relation << " right " << right << " (margin " << value_text(c.margin) << ")";
  else
    out << " is undecided: left " << left << ", right " << right << " (margin " << value_text(c.margin) << ")";
  if (!certainly(c.premises)) out << "; its premises " << (certainly_not(c.premises) ? "do not hold" : "are undecided");
  return out.str();
}

std::string one_step_detail(const CertifyProblem& problem, const CertifyResult& r) {
  std::string detail;
  if (r.counterexample) {
    detail = counterexample_line(problem, *r.counterexample);
  } else if (r.verdict == Verdict::inconclusive) {
    detail = count_of(r.unresolved_total, "box", "boxes") + " unresolved";
    if (!r.unresolved.empty()) {
      const auto& u = r.unresolved.front();
      detail += "; smallest: ";
      const auto free = free_variables(problem);
      bool first = true;
      for (int k = 0; k < var_count; ++k) {
        if (!free[static_cast<std::size_t>(k)]) continue;
        detail += std::string(first ? "" : ", ") + variable_name(problem, k) + " " + range_text(u.box[k]);
        first = false;
      }
      detail += " (" + u.reason + ")";
    }
  } else if (r.vacuous) {
    detail = "vacuous: the premises leave no state in the domain";
  } else if (r.stats.undefined && !r.stats.partly_undefined && !r.stats.proved && !r.stats.discarded) {
    // Every box wholly undefined: true of no state at all.
    detail = "vacuous: the model is defined nowhere in the domain";
  } else if (r.stats.partly_undefined || r.stats.undefined) {
    detail = "where the model is defined (" + count_of(r.stats.undefined + r.stats.partly_undefined, "box", "boxes") +
             " wholly or partly undefined)";
  }
  return detail;
}

std::string verdict_table(const std::vector<CertifyProblem>& problems, const std::vector<CertifyResult>& results) {
  std::ostringstream out;
  out << std::left << std::setw(24) << "principle" << std::setw(14) << "verdict" << std::right << std::setw(9)
      << "boxes" << std::setw(10) << "time" << "  detail\n";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const CertifyResult& r = results[i];
    std::ostringstream time;
    time << std::fixed << std::setprecision(3) << r.stats.seconds << " s";
    const std::string detail = one_step_detail(problems[i], r);
    out << std::left << std::setw(24) << principle_info(problems[i].principle).name << std::setw(14)
        << to_string(r.verdict) << std::right << std::setw(9) << r.stats.boxes << std::setw(10) << time.str()
        << "  " << detail << "\n";
  }
  return out.str();
}

namespace {

const json& member(const ExactJson& doc, const json& node, const std::string& path, const char* key,
                   const char* expected) {
  if (!node.is_object()) throw InputError(doc.source, path.empty() ? "/" : path, "an object", describe_json(node));
  if (!node.contains(key))
    throw InputError(doc.source, child_pointer(path, key), expected, "nothing (the key is missing)");
  return node[key];
}

std::string string_at(const ExactJson& doc, const json& node, const std::string& path) {
  if (!node.is_string()) throw InputError(doc.source, path, "a string", describe_json(node));
  return node.get<std::string>();
}

Rational exact_at(const ExactJson& doc, const json& node, const std::string& path) {
  // A value object {"exact": ...} or a bare number/string.
  if (node.is_object()) return exact_number(doc, member(doc, node, path, "exact", "an exact number"), path + "/exact");
  return exact_number(doc, node, path);
}

// A value as a report writes it: {"exact"} or {"lower", "upper"}.
RationalInterval claimed_value(const ExactJson& doc, const json& node, const std::string& path) {
  if (node.is_object() && node.contains("exact")) return RationalInterval(exact_at(doc, node, path));
  if (!node.is_object()) throw InputError(doc.source, path, "a value {\"exact\"} or {\"lower\", \"upper\"}", describe_json(node));
  const Rational lo = exact_number(doc, member(doc, node, path, "lower", "a lower end"), path + "/lower");
  const Rational hi = exact_number(doc, member(doc, node, path, "upper", "an upper end"), path + "/upper");
  if (hi < lo) throw InputError(doc.source, path, "lower <= upper", to_exact_string(lo) + " > " + to_exact_string(hi));
  return RationalInterval(lo, hi);
}

// A "decimal" text, as a double.
double decimal_at(const ExactJson& doc, const json& node, const std::string& path) {
  const std::string text = string_at(doc, node, path);
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || std::isnan(d))
    throw InputError(doc.source, path, "a decimal number", "\"" + text.substr(0, 40) + "\"");
  return d;
}

}  // namespace

LeaderAssumption leader_from_json(const ExactJson& doc, const json& leader, const std::string& lpath) {
  LeaderAssumption l;
  const std::string type = string_at(doc, member(doc, leader, lpath, "type", "a leader type"), lpath + "/type");
  bool found = false;
  for (LeaderClass k : {LeaderClass::stationary, LeaderClass::constant, LeaderClass::braking, LeaderClass::bounded})
    if (type == to_string(k)) l.kind = k, found = true;
  if (!found) throw InputError(doc.source, lpath + "/type", "stationary, constant, braking or bounded", "\"" + type + "\"");
  // Decelerations, accelerations and speed bounds are positive, as a spec's are.
  auto positive = [&](const json& node, const std::string& path) {
    const Rational q = exact_number(doc, node, path);
    if (!(Rational(0) < q) || Rational(1000) < q) throw InputError(doc.source, path, "a number in (0, 1000]", to_exact_string(q));
    return q;
  };
  if (l.kind == LeaderClass::braking) l.decel = positive(member(doc, leader, lpath, "decel", "a deceleration"), lpath + "/decel");
  if (l.kind == LeaderClass::bounded) {
    l.max_speed = positive(member(doc, leader, lpath, "max_speed", "a speed"), lpath + "/max_speed");
    if (leader.contains("max_accel")) l.max_accel = positive(leader["max_accel"], lpath + "/max_accel");
    if (leader.contains("max_decel")) l.max_decel = positive(leader["max_decel"], lpath + "/max_decel");
  }
  return l;
}

namespace {

// The parts a one-step counterexample and a trace's replay share.
ModelId model_at(const ExactJson& doc, const json& node, const std::string& path) {
  const std::string model = string_at(doc, member(doc, node, path, "model", "a model name"), path + "/model");
  const ModelInfo* m = find_model(model);
  return m ? m->id : ModelId::custom;  // parameters_at reads its definition
}

ParameterSet parameters_at(const ExactJson& doc, const json& node, const std::string& path) {
  ParameterSet out;
  const json& params = member(doc, node, path, "parameters", "an object of parameters");
  if (!params.is_object()) throw InputError(doc.source, path + "/parameters", "an object", describe_json(params));
  for (const auto& item : params.items()) {
    const std::string ppath = child_pointer(path + "/parameters", item.key());
    const ParameterInfo* info = find_parameter(item.key());
    if (!info) throw InputError(doc.source, ppath, "a parameter name", "\"" + item.key() + "\"");
    const Rational q = exact_number(doc, item.value(), ppath);
    if (auto expected = check_parameter(*info, q)) throw InputError(doc.source, ppath, *expected, to_exact_string(q));
    out.set(info->id, q);
  }
  const ModelInfo* builtin = find_model(string_at(doc, member(doc, node, path, "model", "a model name"), path + "/model"));
  if (!builtin) read_custom_model_fields(doc, node, path, out);
  else refuse_definition_beside_builtin(doc, node, path);
  // As a spec: zeta_min <= zeta only where the model reads both.
  const ModelInfo& m = builtin ? *builtin : model_info(ModelId::custom, out);
  const auto uses = [&](ParameterId id) { return std::find(m.parameters.begin(), m.parameters.end(), id) != m.parameters.end(); };
  if (uses(ParameterId::zeta) && uses(ParameterId::zeta_min) && out[ParameterId::zeta] < out[ParameterId::zeta_min])
    throw InputError(doc.source, path + "/parameters/zeta_min", "zeta_min <= zeta (" + to_exact_string(out[ParameterId::zeta]) + " m)",
                     to_exact_string(out[ParameterId::zeta_min]));
  return out;
}

std::vector<PrincipleId> constraints_at(const ExactJson& doc, const json& cs, const std::string& path) {
  if (!cs.is_array()) throw InputError(doc.source, path + "/constraints", "an array", describe_json(cs));
  std::vector<PrincipleId> out;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const std::string ipath = path + "/constraints/" + std::to_string(i);
    out.push_back(parse_principle_name(doc.source, ipath, string_at(doc, cs[i], ipath)));
  }
  return out;
}

// A counterexample's or trace's parameter_point (over a range: the values it used).
void read_parameter_point(const ExactJson& doc, const json& v, const std::string& path, ReplayClaims& claims) {
  if (!v.contains("parameter_point")) return;
  const std::string ppath = path + "/parameter_point";
  if (!v["parameter_point"].is_object())
    throw InputError(doc.source, ppath, "an object of parameter values", describe_json(v["parameter_point"]));
  for (const auto& item : v["parameter_point"].items()) {
    const ParameterInfo* info = find_parameter(item.key());
    if (!info) throw InputError(doc.source, ppath, "a parameter name", "\"" + item.key() + "\"");
    claims.parameter_point.push_back({info->id, exact_at(doc, item.value(), child_pointer(ppath, item.key()))});
  }
}

ReplayCase read_case(const ExactJson& doc, const json& cx, const std::string& path) {
  ReplayCase c;
  c.where = path.empty() ? "/" : path;
  CertifyProblem& p = c.problem;
  const std::string principle = string_at(doc, member(doc, cx, path, "principle", "a principle name"), path + "/principle");
  p.principle = parse_principle_name(doc.source, path + "/principle", principle);
  c.obligation = string_at(doc, member(doc, cx, path, "obligation", "an obligation name"), path + "/obligation");
  const auto names_ok = obligation_names(p.principle);
  if (std::find(names_ok.begin(), names_ok.end(), c.obligation) == names_ok.end()) {
    std::string list;
    for (const auto& n : names_ok) list += (list.empty() ? "" : ", ") + n;
    throw InputError(doc.source, path + "/obligation", "an obligation of " + principle + " (" + list + ")",
                     "\"" + c.obligation + "\"");
  }
  p.model = model_at(doc, cx, path);
  p.parameters = parameters_at(doc, cx, path);
  p.leader = leader_from_json(doc, member(doc, cx, path, "leader", "a leader object"), path + "/leader");
  const json& premises = member(doc, cx, path, "premises", "an array of principle names");
  if (!premises.is_array()) throw InputError(doc.source, path + "/premises", "an array", describe_json(premises));
  for (std::size_t i = 0; i < premises.size(); ++i) {
    const std::string ipath = path + "/premises/" + std::to_string(i);
    const PrincipleId id = parse_principle_name(doc.source, ipath, string_at(doc, premises[i], ipath));
    if (!principle_info(id).premise_form)
      throw InputError(doc.source, ipath, "a principle usable as a premise (one with a premise form)",
                       std::string("\"") + principle_info(id).name + "\"");
    p.premises.push_back(id);
  }
  if (cx.contains("constraints")) p.options.maximum_speed_constraints = constraints_at(doc, cx["constraints"], path);
  const json& point = member(doc, cx, path, "point", "an object of variable values");
  const auto free = free_variables(p);
  for (auto& q : c.point) q = Rational(0);
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const char* name = var_name(static_cast<Var>(i));
    c.point[i] = exact_at(doc, member(doc, point, path + "/point", name, "an exact number"),
                          child_pointer(path + "/point", name));
  }
  for (int i = 0; i < var_count; ++i) p.domain[i] = {c.point[i], c.point[i]};
  // A step is in [0, 100] s (a spec's domain may reach e = 0) and a
  // dawdling in [0, 1], as in a spec.
  const Rational& e = c.point[static_cast<int>(Var::e)];
  if (free[static_cast<std::size_t>(Var::e)] && (e < Rational(0) || Rational(100) < e))
    throw InputError(doc.source, path + "/point/e", "a step in [0, 100] s", to_exact_string(e));
  for (Var d : {Var::dawdle, Var::dawdle2}) {
    const Rational& x = c.point[static_cast<int>(d)];
    if (free[static_cast<std::size_t>(d)] && (x < Rational(0) || Rational(1) < x))
      throw InputError(doc.source, path + "/point/" + var_name(d), "a dawdling in [0, 1]", to_exact_string(x));
  }
  // What it claims, for replay to compare with what it recomputes.
  ReplayClaims& claims = c.claims;
  if (cx.contains("formula")) claims.formula = string_at(doc, cx["formula"], path + "/formula");
  if (cx.contains("relation")) claims.relation = string_at(doc, cx["relation"], path + "/relation");
  if (cx.contains("defined")) {
    if (!cx["defined"].is_boolean()) throw InputError(doc.source, path + "/defined", "true or false", describe_json(cx["defined"]));
    claims.defined = cx["defined"].get<bool>();
  }
  for (int i = 0; i < var_count; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    const char* name = var_name(static_cast<Var>(i));
    const json& x = point[name];
    if (x.is_object() && x.contains("decimal"))
      claims.decimals.push_back({std::string("point/") + name,
                                 {decimal_at(doc, x["decimal"], child_pointer(path + "/point", name) + "/decimal"),
                                  RationalInterval(c.point[i])}});
  }
  if (cx.contains("values")) {
    const json& values = cx["values"];
    if (!values.is_object()) throw InputError(doc.source, path + "/values", "an object", describe_json(values));
    for (const auto& [key, node] : values.items()) {
      const std::string vpath = child_pointer(path + "/values", key);
      const RationalInterval x = claimed_value(doc, node, vpath);
      claims.values.push_back({key, x});
      if (node.contains("decimal")) claims.decimals.push_back({"values/" + key, {decimal_at(doc, node["decimal"], vpath + "/decimal"), x}});
    }
  }
  read_parameter_point(doc, cx, path, claims);
  return c;
}

}  // namespace

namespace {

// What a for-all-time violation object says besides its replay object.
void read_trace_claims(const ExactJson& doc, const json& v, const std::string& path, ReplayClaims& claims) {
  if (v.contains("step")) {
    if (!v["step"].is_number_unsigned()) throw InputError(doc.source, path + "/step", "a whole number >= 0", describe_json(v["step"]));
    claims.step = v["step"].get<std::uint64_t>();
  }
  if (v.contains("obligation")) claims.obligation = string_at(doc, v["obligation"], path + "/obligation");
  if (v.contains("formula")) claims.formula = string_at(doc, v["formula"], path + "/formula");
  if (v.contains("relation")) claims.relation = string_at(doc, v["relation"], path + "/relation");
  auto bounds = [&](const char* key) {
    const std::string bpath = path + "/" + key;
    const RationalInterval x = claimed_value(doc, v[key], bpath);
    return Bounds{enclosing_doubles(x.lower()).first, enclosing_doubles(x.upper()).second};
  };
  if (v.contains("lhs")) claims.lhs = bounds("lhs");
  if (v.contains("rhs")) claims.rhs = bounds("rhs");
  if (v.contains("initial_state")) {
    const json& s = v["initial_state"];
    const std::string spath = path + "/initial_state";
    claims.v0 = exact_at(doc, member(doc, s, spath, "v", "the initial speed"), spath + "/v");
    claims.z0 = exact_at(doc, member(doc, s, spath, "z", "the initial spacing"), spath + "/z");
  }
  if (v.contains("time")) claims.time = exact_at(doc, v["time"], path + "/time");
  read_parameter_point(doc, v, path, claims);
}

// A for-all-time violation's replay object (certify_report's
// all_time/violation/replay).
ReplayCase read_trace_case(const ExactJson& doc, const json& r, const std::string& path) {
  ReplayCase c;
  c.where = path;
  TraceReplay t;
  auto text = [&](const char* key, const char* what) {
    return string_at(doc, member(doc, r, path, key, what), path + "/" + key);
  };
  const std::string principle = text("principle", "a principle name");
  t.principle = parse_principle_name(doc.source, path + "/principle", principle);
  t.obligation = text("obligation", "an obligation name");
  const auto names_ok = obligation_names(t.principle);
  if (std::find(names_ok.begin(), names_ok.end(), t.obligation) == names_ok.end())
    throw InputError(doc.source, path + "/obligation", "an obligation of " + principle, "\"" + t.obligation + "\"");
  SimulationSetup& s = t.setup;
  s.model = model_at(doc, r, path);
  s.parameters = parameters_at(doc, r, path);
  auto number = [&](const char* key) { return exact_number(doc, member(doc, r, path, key, "an exact number"), path + "/" + key); };
  s.dt = number("dt");
  if (!(Rational(0) < s.dt)) throw InputError(doc.source, path + "/dt", "a step > 0", to_exact_string(s.dt));
  s.v0 = number("v0");
  s.z0 = number("z0");
  const json& step = member(doc, r, path, "step", "a step number");
  if (!step.is_number_unsigned()) throw InputError(doc.source, path + "/step", "a whole number >= 0", describe_json(step));
  t.step = step.get<std::uint64_t>();
  if (t.step > max_simulation_steps) throw InputError(doc.source, path + "/step", "at most 1e9", std::to_string(t.step));
  const std::string lpath = path + "/leader";
  const json& leader = member(doc, r, path, "leader", "a leader object");
  if (!leader.is_object()) throw InputError(doc.source, lpath, "an object", describe_json(leader));
  const std::string kind = string_at(doc, member(doc, leader, lpath, "type", "a leader type"), lpath + "/type");
  if (kind == "stationary") s.leader.kind = LeaderKind::stationary;
  else if (kind == "constant") s.leader.kind = LeaderKind::constant;
  else if (kind == "braking") s.leader.kind = LeaderKind::braking;
  else throw InputError(doc.source, lpath + "/type", "stationary, constant or braking", "\"" + kind + "\"");
  if (s.leader.kind != LeaderKind::stationary)
    s.leader.speed = exact_number(doc, member(doc, leader, lpath, "speed", "a speed"), lpath + "/speed");
  if (s.leader.kind == LeaderKind::braking) {
    s.leader.decel = exact_number(doc, member(doc, leader, lpath, "decel", "a deceleration"), lpath + "/decel");
    if (!(Rational(0) < s.leader.decel))
      throw InputError(doc.source, lpath + "/decel", "a deceleration > 0", to_exact_string(s.leader.decel));
  }
  if (r.contains("constraints")) t.options.maximum_speed_constraints = constraints_at(doc, r["constraints"], path);
  auto dawdling = [&](const json& node, const std::string& where) {
    const Rational d = exact_number(doc, node, where);
    if (d < Rational(0) || Rational(1) < d) throw InputError(doc.source, where, "a dawdling in [0, 1]", to_exact_string(d));
    return d;
  };
  if (!model_info(s.model, s.parameters).has_disturbance && (r.contains("dawdle") || r.contains("dawdle_changes")))
    throw InputError(doc.source, path + (r.contains("dawdle") ? "/dawdle" : "/dawdle_changes"),
                     std::string("no dawdling for ") + model_info(s.model, s.parameters).name + ", which has no disturbance", "some");
  if (r.contains("dawdle")) s.dawdle = dawdling(r["dawdle"], path + "/dawdle");
  if (r.contains("dawdle_changes")) {
    const json& cs = r["dawdle_changes"];
    const std::string cpath = path + "/dawdle_changes";
    if (!cs.is_array()) throw InputError(doc.source, cpath, "an array", describe_json(cs));
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string ipath = cpath + "/" + std::to_string(i);
      const json& at = member(doc, cs[i], ipath, "step", "a step number");
      if (!at.is_number_unsigned()) throw InputError(doc.source, ipath + "/step", "a whole number >= 0", describe_json(at));
      const std::uint64_t k = at.get<std::uint64_t>();
      if (!s.dawdle_changes.empty() && k <= s.dawdle_changes.back().step)
        throw InputError(doc.source, ipath + "/step", "steps in increasing order", std::to_string(k));
      s.dawdle_changes.push_back({k, dawdling(member(doc, cs[i], ipath, "dawdle", "a dawdling"), ipath + "/dawdle")});
    }
  }
  c.trace = t;
  return c;
}

}  // namespace

std::vector<ReplayCase> read_replay_file(const std::string& path) {
  const ExactJson doc = read_exact_json_file(path);
  std::vector<ReplayCase> out;
  if (doc.value.is_object() && doc.value.contains("principles")) {
    const json& principles = doc.value["principles"];
    if (!principles.is_array())
      throw InputError(doc.source, "/principles", "an array of principle results", describe_json(principles));
    for (std::size_t i = 0; i < principles.size(); ++i) {
      const std::string p = "/principles/" + std::to_string(i);
      const json& entry = principles[i];
      if (!entry.is_object() || !entry.contains("one_step")) continue;
      // A violated verdict names what violates it: without it there is
      // nothing to confirm, and the report proves nothing.
      auto violated = [](const json& result) {
        return result.is_object() && result.contains("verdict") && result["verdict"] == "violated";
      };
      const json& one = entry["one_step"];
      if (one.is_object() && one.contains("counterexample"))
        out.push_back(read_case(doc, one["counterexample"], p + "/one_step/counterexample"));
      else if (violated(one))
        throw InputError(doc.source, p + "/one_step/counterexample", "the counterexample of the violated verdict",
                         "nothing (the key is missing)");
      const json* at = entry.contains("all_time") ? &entry["all_time"] : nullptr;
      if (at && at->is_object() && at->contains("violation")) {
        const json& v = (*at)["violation"];
        const std::string vpath = p + "/all_time/violation";
        ReplayCase c = read_trace_case(doc, member(doc, v, vpath, "replay", "the violation's replay object"), vpath + "/replay");
        read_trace_claims(doc, v, vpath, c.claims);
        out.push_back(std::move(c));
      } else if (at && violated(*at)) {
        throw InputError(doc.source, p + "/all_time/violation", "the violating trace of the violated verdict",
                         "nothing (the key is missing)");
      }
    }
    return out;
  }
  // One replay object: a trace's (it has a step and dt) or a counterexample.
  if (doc.value.is_object() && doc.value.contains("step") && doc.value.contains("dt"))
    out.push_back(read_trace_case(doc, doc.value, ""));
  else
    out.push_back(read_case(doc, doc.value, ""));
  return out;
}

}  // namespace cfcert
