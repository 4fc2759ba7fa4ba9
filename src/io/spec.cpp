#include "cfcert/io/spec.hpp"

#include <algorithm>

#include "cfcert/io/errors.hpp"

namespace cfcert {

using nlohmann::json;

namespace {

const std::vector<SettingInfo> settings = {
    {"dt", "s", "0.001", "0", true, "100", "time step e"},
    {"T", "s", "125", "0", false, "1000000", "simulated time (at most 1e9 steps)"},
    {"v0", "m/s", "0", "-1000", false, "1000", "follower's initial speed"},
    {"z0", "m", "2500", "-1000000", false, "1000000", "initial spacing X_L - X"},
    {"leader", "", "stationary", "", false, "", "leader script: stationary, constant or braking"},
    {"leader_speed", "m/s", "0", "0", false, "1000", "leader's initial speed"},
    {"leader_decel", "m/s^2", "none", "0", true, "100", "leader's deceleration when braking"},
    {"dawdle", "1", "0", "0", false, "1", "Krauss's dawdling eta (the disturbance's value)"},
    {"stop_speed", "m/s", "0.01", "0", false, "1000", "speed counted as stopped in the summary"},
};

const SettingInfo& setting(const std::string& name) {
  for (const auto& s : settings)
    if (name == s.name) return s;
  throw std::logic_error("no setting " + name);
}

// Range check against the settings table; throws InputError.
void check_setting(const std::string& source, const std::string& path, const SettingInfo& info,
                   const Rational& q) {
  const Rational lo = *parse_rational(info.min_text), hi = *parse_rational(info.max_text);
  if ((info.min_open ? lo < q : !(q < lo)) && !(hi < q)) return;
  throw InputError(source, path, "a number in " + setting_range_text(info) + " " + info.unit, to_exact_string(q));
}

}  // namespace

std::string setting_range_text(const SettingInfo& info) {
  if (!*info.min_text) return "";
  return std::string(info.min_open ? "(" : "[") + info.min_text + ", " + info.max_text + "]";
}

namespace {

LeaderKind parse_leader_kind(const std::string& source, const std::string& path, const std::string& text) {
  for (LeaderKind k : {LeaderKind::stationary, LeaderKind::constant, LeaderKind::braking})
    if (text == to_string(k)) return k;
  throw InputError(source, path, "one of \"stationary\", \"constant\", \"braking\"", "\"" + text + "\"");
}

const ModelInfo& parse_model_name(const std::string& source, const std::string& path, const std::string& name) {
  if (const ModelInfo* m = find_model(name)) return *m;
  std::string names;
  for (const auto& m : model_table()) names += std::string(names.empty() ? "" : ", ") + m.name;
  throw InputError(source, path, "a model name (" + names + ")", "\"" + name + "\"");
}

bool model_uses(const ModelInfo& m, ParameterId id) {
  return std::find(m.parameters.begin(), m.parameters.end(), id) != m.parameters.end();
}

void set_parameter(Spec& spec, const ParameterInfo& info, const Rational& value, const std::string& path) {
  const ModelInfo& m = model_info(spec.model);
  if (!model_uses(m, info.id)) {
    std::string used;
    for (ParameterId id : m.parameters) used += std::string(used.empty() ? "" : ", ") + parameter_info(id).name;
    throw InputError(spec.source, path, std::string("a parameter of model ") + m.name + " (" + used + ")",
                     std::string("\"") + info.name + "\"");
  }
  if (auto expected = check_parameter(info, value))
    throw InputError(spec.source, path, *expected, to_exact_string(value));
  spec.parameters.set(info.id, value);
  spec.given.insert(info.id);
}

// Applies a numeric setting after checking it against its table row.
void set_setting(Spec& spec, const std::string& name, const Rational& q, const std::string& path) {
  check_setting(spec.source, path, setting(name), q);
  if (name == "dt") spec.dt = RationalRange{q, q};
  else if (name == "T") spec.duration = q;
  else if (name == "v0") spec.v0 = q;
  else if (name == "z0") spec.z0 = q;
  else if (name == "leader_speed") spec.leader.speed = q;
  else if (name == "leader_decel") spec.leader.decel = q;
  else if (name == "dawdle") spec.dawdle = q;
  else if (name == "stop_speed") spec.stop_speed = q;
  else throw std::logic_error("set_setting: " + name);
}

void reject_unknown_keys(const ExactJson& doc, const json& node, const std::string& pointer,
                         const std::vector<std::string>& allowed) {
  for (const auto& item : node.items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw InputError(doc.source, child_pointer(pointer, item.key()), "one of the keys " + list,
                       "an unknown key \"" + item.key() + "\"");
    }
  }
}

const json& require_object(const ExactJson& doc, const json& node, const std::string& pointer) {
  if (!node.is_object()) throw InputError(doc.source, pointer.empty() ? "/" : pointer, "an object", describe_json(node));
  return node;
}

std::string require_string(const ExactJson& doc, const json& node, const std::string& pointer) {
  if (!node.is_string()) throw InputError(doc.source, pointer, "a string", describe_json(node));
  return node.get<std::string>();
}

}  // namespace

const std::vector<SettingInfo>& setting_table() { return settings; }

Spec default_spec(const std::string& model_name, const std::string& source) {
  Spec spec;
  spec.source = source;
  spec.model = parse_model_name(source, "--model", model_name).id;
  return spec;
}

Spec parse_spec(const ExactJson& doc) {
  Spec spec;
  spec.source = doc.source;
  const json& root = require_object(doc, doc.value, "");
  reject_unknown_keys(doc, root, "", {"description", "model", "parameters", "dt", "leader", "simulation"});
  if (!root.contains("model")) throw InputError(doc.source, "/model", "a model name", "nothing (the key is missing)");
  spec.model = parse_model_name(doc.source, "/model", require_string(doc, root["model"], "/model")).id;
  if (root.contains("description"))
    spec.description = require_string(doc, root["description"], "/description");

  if (root.contains("parameters")) {
    const json& params = require_object(doc, root["parameters"], "/parameters");
    for (const auto& item : params.items()) {
      const std::string path = child_pointer("/parameters", item.key());
      const ParameterInfo* info = find_parameter(item.key());
      if (!info) {
        std::string names;
        for (const auto& p : parameter_table()) names += std::string(names.empty() ? "" : ", ") + p.name;
        throw InputError(doc.source, path, "a parameter name (" + names + ")", "\"" + item.key() + "\"");
      }
      set_parameter(spec, *info, exact_number(doc, item.value(), path), path);
    }
  }

  if (root.contains("dt")) {
    const json& dt = root["dt"];
    if (dt.is_object()) {
      reject_unknown_keys(doc, dt, "/dt", {"min", "max"});
      for (const char* k : {"min", "max"})
        if (!dt.contains(k))
          throw InputError(doc.source, std::string("/dt/") + k, "a number", "nothing (the key is missing)");
      const Rational lo = exact_number(doc, dt["min"], "/dt/min"), hi = exact_number(doc, dt["max"], "/dt/max");
      // A range may start at 0 (every e in (0, max]); its ends are otherwise dt's.
      if (!(lo == Rational(0))) check_setting(doc.source, "/dt/min", setting("dt"), lo);
      check_setting(doc.source, "/dt/max", setting("dt"), hi);
      if (hi < lo)
        throw InputError(doc.source, "/dt", "min <= max", to_exact_string(lo) + " > " + to_exact_string(hi));
      spec.dt = RationalRange{lo, hi};
    } else {
      set_setting(spec, "dt", exact_number(doc, dt, "/dt"), "/dt");
    }
  }

  if (root.contains("leader")) {
    const json& leader = require_object(doc, root["leader"], "/leader");
    reject_unknown_keys(doc, leader, "/leader", {"type", "speed", "decel"});
    if (!leader.contains("type"))
      throw InputError(doc.source, "/leader/type", "a leader type", "nothing (the key is missing)");
    spec.leader.kind = parse_leader_kind(doc.source, "/leader/type", require_string(doc, leader["type"], "/leader/type"));
    if (leader.contains("speed")) set_setting(spec, "leader_speed", exact_number(doc, leader["speed"], "/leader/speed"), "/leader/speed");
    if (leader.contains("decel")) set_setting(spec, "leader_decel", exact_number(doc, leader["decel"], "/leader/decel"), "/leader/decel");
  }

  if (root.contains("simulation")) {
    const json& sim = require_object(doc, root["simulation"], "/simulation");
    reject_unknown_keys(doc, sim, "/simulation", {"v0", "z0", "T", "dawdle", "stop_speed"});
    for (const auto& item : sim.items()) {
      const std::string path = child_pointer("/simulation", item.key());
      set_setting(spec, item.key(), exact_number(doc, item.value(), path), path);
    }
  }
  validate_spec(spec);
  return spec;
}

Spec read_spec_file(const std::string& path) { return parse_spec(read_exact_json_file(path)); }

void apply_assignment(Spec& spec, const std::string& assignment) {
  const std::string saved_source = spec.source;
  spec.source = "command line";
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("command line", "--set " + assignment, "name=value");
  const std::string name = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const std::string where = "--set " + name;
  if (name == "leader") {
    spec.leader.kind = parse_leader_kind("command line", where, text);
  } else {
    const bool is_setting = std::any_of(settings.begin(), settings.end(),
                                        [&](const SettingInfo& s) { return name == s.name; });
    const ParameterInfo* info = find_parameter(name);
    if (!is_setting && !info) {
      std::string names;
      for (const auto& p : parameter_table()) names += std::string(names.empty() ? "" : ", ") + p.name;
      for (const auto& s : settings) names += std::string(", ") + s.name;
      throw InputError("command line", where, "a parameter or setting name (" + names + ")", "\"" + name + "\"");
    }
    const auto q = parse_rational(text);
    if (!q)
      throw InputError("command line", where, "a decimal number such as 0.73 or a fraction such as 100/3",
                       "\"" + text + "\"");
    if (info) set_parameter(spec, *info, *q, where);
    else set_setting(spec, name, *q, where);
  }
  spec.source = saved_source;
}

void validate_spec(const Spec& spec) {
  const ModelInfo& m = model_info(spec.model);
  if (model_uses(m, ParameterId::zeta) && model_uses(m, ParameterId::zeta_min) &&
      spec.parameters[ParameterId::zeta] < spec.parameters[ParameterId::zeta_min])
    throw InputError(spec.source, "/parameters/zeta_min", "zeta_min <= zeta (" +
                     to_exact_string(spec.parameters[ParameterId::zeta]) + " m)",
                     to_exact_string(spec.parameters[ParameterId::zeta_min]));
  if (spec.leader.kind == LeaderKind::braking && spec.leader.decel == Rational(0))
    throw InputError(spec.source, "/leader/decel", "a deceleration > 0 for a braking leader", "none");
}

SimulationSetup simulation_setup(const Spec& spec) {
  validate_spec(spec);
  SimulationSetup s;
  s.model = spec.model;
  s.parameters = spec.parameters;
  if (spec.dt) {
    if (!spec.dt->is_value())
      throw InputError(spec.source, "/dt", "a single time step for simulate (give one with --set dt=...)",
                       "the range [" + to_exact_string(spec.dt->lo) + ", " + to_exact_string(spec.dt->hi) + "]");
    s.dt = spec.dt->lo;
  }
  if (spec.duration) s.duration = *spec.duration;
  if (spec.v0) s.v0 = *spec.v0;
  if (spec.z0) s.z0 = *spec.z0;
  if (spec.dawdle) s.dawdle = *spec.dawdle;
  if (spec.stop_speed) s.stop_speed = *spec.stop_speed;
  s.leader = spec.leader;
  if (Rational(static_cast<long>(max_simulation_steps)) < s.duration / s.dt)
    throw InputError(spec.source, "/simulation/T", "T / dt at most 1e9 steps",
                     to_exact_string(s.duration / s.dt) + " steps");
  return s;
}

json spec_to_json(const Spec& spec) {
  const ModelInfo& m = model_info(spec.model);
  json out;
  out["model"] = m.name;
  if (!spec.description.empty()) out["description"] = spec.description;
  json params = json::object();
  for (ParameterId id : m.parameters) params[parameter_info(id).name] = to_exact_string(spec.parameters[id]);
  out["parameters"] = params;
  if (spec.dt) {
    if (spec.dt->is_value()) out["dt"] = to_exact_string(spec.dt->lo);
    else out["dt"] = {{"min", to_exact_string(spec.dt->lo)}, {"max", to_exact_string(spec.dt->hi)}};
  }
  json leader = {{"type", to_string(spec.leader.kind)}};
  if (spec.leader.kind != LeaderKind::stationary) leader["speed"] = to_exact_string(spec.leader.speed);
  if (spec.leader.kind == LeaderKind::braking) leader["decel"] = to_exact_string(spec.leader.decel);
  out["leader"] = leader;
  json sim = json::object();
  const std::pair<const char*, const std::optional<Rational>*> fields[] = {
      {"v0", &spec.v0}, {"z0", &spec.z0}, {"T", &spec.duration}, {"dawdle", &spec.dawdle}, {"stop_speed", &spec.stop_speed}};
  for (const auto& [name, value] : fields)
    if (*value) sim[name] = to_exact_string(**value);
  if (!sim.empty()) out["simulation"] = sim;
  return out;
}

}  // namespace cfcert
