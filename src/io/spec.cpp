#include "cfcert/io/spec.hpp"

#include "cfcert/io/csv.hpp"
#include "cfcert/model/sumo_models.hpp"
#include "cfcert/io/simulation_report.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/html_report.hpp"

namespace cfcert {

using nlohmann::json;

namespace {

constexpr std::size_t max_trajectory_rows = 100000000;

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
  for (LeaderKind k : {LeaderKind::stationary, LeaderKind::constant, LeaderKind::braking, LeaderKind::bounded,
                       LeaderKind::trajectory})
    if (text == to_string(k)) return k;
  throw InputError(source, path, "one of \"stationary\", \"constant\", \"braking\", \"bounded\", \"trajectory\"",
                   "\"" + text + "\"");
}

// A trajectory leader's CSV (docs/spec.md): a header naming t, x and v
// (other columns ignored), then one row per step, numbers read exactly.
std::vector<LeaderScript::Sample> read_leader_trajectory(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw IoError("cannot read " + file);
  std::string line;
  std::size_t line_number = 0;
  int t_col = -1, x_col = -1, v_col = -1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const auto cells = csv_cells(line);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i] == "t") t_col = static_cast<int>(i);
      if (cells[i] == "x") x_col = static_cast<int>(i);
      if (cells[i] == "v") v_col = static_cast<int>(i);
    }
    break;
  }
  if (t_col < 0 || x_col < 0 || v_col < 0)
    throw InputError(file, "line " + std::to_string(line_number), "a header naming the columns t, x and v",
                     line_number ? "\"" + line + "\"" : "an empty file");
  std::vector<LeaderScript::Sample> out;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    const auto cells = csv_cells(line);
    const std::string where = "line " + std::to_string(line_number);
    LeaderScript::Sample s;
    for (auto [col, name, target] : {std::tuple{t_col, "t", &s.t}, std::tuple{x_col, "x", &s.x}, std::tuple{v_col, "v", &s.v}}) {
      const auto q = static_cast<std::size_t>(col) < cells.size() ? parse_rational(cells[static_cast<std::size_t>(col)])
                                                                  : std::nullopt;
      if (!q)
        throw InputError(file, where + ", column " + name, "a decimal number",
                         static_cast<std::size_t>(col) < cells.size() ? "\"" + cells[static_cast<std::size_t>(col)] + "\""
                                                                      : "nothing");
      *target = *q;
    }
    if (s.v < Rational(0)) throw InputError(file, where + ", column v", "a speed >= 0 m/s", to_exact_string(s.v));
    if (out.size() >= max_trajectory_rows)
      throw InputError(file, where, "at most " + std::to_string(max_trajectory_rows) + " rows", "more");
    out.push_back(s);
  }
  if (out.size() < 2) throw InputError(file, "line " + std::to_string(line_number), "at least two rows (t = 0 and t = dt)", std::to_string(out.size()) + " rows");
  return out;
}

const ModelInfo& parse_model_name(const std::string& source, const std::string& path, const std::string& name) {
  if (const ModelInfo* m = find_model(name)) return *m;
  std::string names;
  for (const auto& m : model_table()) names += std::string(names.empty() ? "" : ", ") + m.name;
  for (const auto& m : sumo_model_names()) names += ", " + m;
  throw InputError(source, path, "a model name (" + names + ")", "\"" + name + "\"");
}

bool model_uses(const ModelInfo& m, ParameterId id) {
  return std::find(m.parameters.begin(), m.parameters.end(), id) != m.parameters.end();
}

// The model reads it, or a principle does (those are settable for every model).
bool spec_reads(const ModelInfo& m, ParameterId id) {
  const auto& pp = principle_parameters();
  return model_uses(m, id) || std::find(pp.begin(), pp.end(), id) != pp.end();
}

void set_parameter(Spec& spec, const ParameterInfo& info, const Rational& value, const std::string& path) {
  const ModelInfo& m = model_info(spec.model, spec.parameters);
  if (!spec_reads(m, info.id)) {
    std::string used;
    for (const auto& p : parameter_table())
      if (spec_reads(m, p.id)) used += std::string(used.empty() ? "" : ", ") + p.name;
    throw InputError(spec.source, path,
                     std::string("a parameter of model ") + m.name + " or of the principles (" + used + ")",
                     std::string("\"") + info.name + "\"");
  }
  if (auto expected = check_parameter(info, value))
    throw InputError(spec.source, path, *expected, to_exact_string(value));
  spec.parameters.set(info.id, value);
  spec.given.insert(info.id);
}

// A custom model's own parameter: false if `name` is none of them.
template <class Value>
bool set_own_parameter(Spec& spec, const std::string& name, Value value_of, const std::string& path) {
  const CustomModel* m = spec.parameters.custom();
  if (!m) return false;
  for (std::size_t i = 0; i < m->source.parameters.size(); ++i) {
    const CustomParameter& p = m->source.parameters[i];
    if (p.name != name) continue;
    const Rational q = value_of();
    if ((p.min && q < *p.min) || (p.max && *p.max < q))
      throw InputError(spec.source, path,
                       "a number in [" + (p.min ? to_exact_string(*p.min) : std::string("-inf")) + ", " +
                           (p.max ? to_exact_string(*p.max) : std::string("inf")) + "]" + (p.unit.empty() ? "" : " " + p.unit),
                       to_exact_string(q));
    spec.parameters.set_own(i, q);
    spec.given_own.insert(name);
    return true;
  }
  return false;
}

// Applies a numeric setting after checking it against its table row.
void set_setting(Spec& spec, const std::string& name, const Rational& q, const std::string& path) {
  check_setting(spec.source, path, setting(name), q);
  if (name == "dt") spec.dt = RationalRange{q, q};
  else if (name == "T") spec.duration = q;
  else if (name == "v0") spec.v0 = q;
  else if (name == "z0") spec.z0 = q;
  else if (name == "leader_speed") spec.leader.speed = q, spec.leader.speed_given = true;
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

PrincipleId parse_principle_name(const std::string& source, const std::string& path, const std::string& name) {
  if (const PrincipleInfo* p = find_principle(name)) return p->id;
  std::string names;
  for (const auto& p : principle_table()) names += std::string(names.empty() ? "" : ", ") + p.name;
  throw InputError(source, path, "a principle name (" + names + ")", "\"" + name + "\"");
}

namespace {

// A range: a number, or {"min": n, "max": n} with min <= max.
RationalRange parse_range(const ExactJson& doc, const json& node, const std::string& path) {
  if (node.is_object()) {
    reject_unknown_keys(doc, node, path, {"min", "max"});
    for (const char* k : {"min", "max"})
      if (!node.contains(k))
        throw InputError(doc.source, path + "/" + k, "a number", "nothing (the key is missing)");
    const Rational lo = exact_number(doc, node["min"], path + "/min"), hi = exact_number(doc, node["max"], path + "/max");
    if (hi < lo)
      throw InputError(doc.source, path, "min <= max", to_exact_string(lo) + " > " + to_exact_string(hi));
    return {lo, hi};
  }
  const Rational q = exact_number(doc, node, path);
  return {q, q};
}

// A custom model's object (docs/custom-models.md) at `pointer` of doc.
std::shared_ptr<CustomModel> parse_custom_model(const ExactJson& doc, const json& node, const std::string& pointer) {
  require_object(doc, node, pointer);
  reject_unknown_keys(doc, node, pointer, {"name", "description", "parameters", "let", "update", "defined_when", "inputs", "phases"});
  auto need = [&](const char* key, const char* what) -> const json& {
    if (!node.contains(key)) throw InputError(doc.source, pointer + "/" + key, what, "nothing (the key is missing)");
    return node[key];
  };
  CustomModelSource src;
  src.name = require_string(doc, need("name", "a model name"), pointer + "/name");
  if (find_model(src.name))
    throw InputError(doc.source, pointer + "/name", "a name other than a built-in model's", "\"" + src.name + "\"");
  if (node.contains("description")) src.description = require_string(doc, node["description"], pointer + "/description");
  if (node.contains("parameters")) {
    const std::string pp = pointer + "/parameters";
    for (const auto& item : require_object(doc, node["parameters"], pp).items()) {
      const std::string at = child_pointer(pp, item.key());
      require_object(doc, item.value(), at);
      reject_unknown_keys(doc, item.value(), at, {"default", "unit", "description", "range"});
      // --set NAME=... must mean one thing: a setting's name is not a parameter's.
      for (const auto& setting : settings)
        if (item.key() == setting.name)
          throw InputError(doc.source, at, "a parameter name that is not a setting's (--set " + item.key() + " sets the setting)",
                           "\"" + item.key() + "\"");
      CustomParameter cp;
      cp.name = item.key();
      if (!item.value().contains("default"))
        throw InputError(doc.source, at + "/default", "the parameter's default value", "nothing (the key is missing)");
      cp.default_value = exact_number(doc, item.value()["default"], at + "/default");
      if (item.value().contains("unit")) cp.unit = require_string(doc, item.value()["unit"], at + "/unit");
      if (item.value().contains("description"))
        cp.description = require_string(doc, item.value()["description"], at + "/description");
      if (item.value().contains("range")) {
        const json& r = require_object(doc, item.value()["range"], at + "/range");
        reject_unknown_keys(doc, r, at + "/range", {"min", "max"});
        if (r.contains("min")) cp.min = exact_number(doc, r["min"], at + "/range/min");
        if (r.contains("max")) cp.max = exact_number(doc, r["max"], at + "/range/max");
      }
      src.parameters.push_back(std::move(cp));
    }
  }
  if (node.contains("let"))
    for (const auto& item : require_object(doc, node["let"], pointer + "/let").items())
      src.lets.push_back({item.key(), require_string(doc, item.value(), child_pointer(pointer + "/let", item.key()))});
  src.update = require_string(doc, need("update", "the update v(t+e) as a formula"), pointer + "/update");
  if (node.contains("defined_when")) src.defined_when = require_string(doc, node["defined_when"], pointer + "/defined_when");
  if (node.contains("inputs")) {
    const json& in = require_object(doc, node["inputs"], pointer + "/inputs");
    if (in.size() > 1)
      throw InputError(doc.source, pointer + "/inputs", "at most one bounded input (the engines range over one disturbance)",
                       std::to_string(in.size()) + " inputs");
    for (const auto& item : in.items()) {
      const RationalRange r = parse_range(doc, item.value(), child_pointer(pointer + "/inputs", item.key()));
      src.input = CustomInput{item.key(), r.lo, r.hi};
    }
  }
  if (node.contains("phases") && node["phases"].is_array()) {
    // [[name, condition], ...]: the order kept by any JSON writer.
    const std::string pp = pointer + "/phases";
    const json& ph = node["phases"];
    for (std::size_t i = 0; i < ph.size(); ++i) {
      const std::string ip = pp + "/" + std::to_string(i);
      if (!ph[i].is_array() || ph[i].size() != 2)
        throw InputError(doc.source, ip, "a pair [name, condition]", describe_json(ph[i]));
      src.phases.push_back({require_string(doc, ph[i][0], ip + "/0"), require_string(doc, ph[i][1], ip + "/1")});
    }
  } else if (node.contains("phases")) {
    const std::string pp = pointer + "/phases";
    const json& ph = require_object(doc, node["phases"], pp);
    const auto order = doc.key_order.find(pp);
    std::vector<std::string> keys;
    if (order != doc.key_order.end()) keys = order->second;
    else for (const auto& item : ph.items()) keys.push_back(item.key());
    for (const auto& k : keys) src.phases.push_back({k, require_string(doc, ph[k], child_pointer(pp, k))});
  }
  try {
    auto m = compile_custom_model(std::move(src));
    m->hash = text_sha256(m->canonical);
    return m;
  } catch (const CustomModelError& e) {
    std::string path = pointer + e.pointer();
    if (e.column() > 0) path += ", column " + std::to_string(e.column());
    throw InputError(doc.source, path, e.expected(), e.found(), e.caret());
  }
}

// "model": a built-in's name, a custom model's object, or the path of a
// JSON file holding one (relative to the spec's folder).
}  // namespace

std::shared_ptr<const CustomModel> read_custom_model(const ExactJson& doc, const nlohmann::json& node,
                                                     const std::string& pointer) {
  return parse_custom_model(doc, node, pointer);
}

namespace {

void sync_sumo_substeps(Spec& spec);

// A SUMO model (docs/sumo.md): its formula, and SUMO's defaults for the
// table parameters it maps a vType onto. False for another name.
bool use_sumo_model(Spec& spec, const std::string& name) {
  const char* text = sumo_model_text(name);
  if (!text) return false;
  const ExactJson model_doc = parse_exact_json(text, "model " + name);
  spec.model = ModelId::custom;
  use_custom_model(spec.parameters, parse_custom_model(model_doc, model_doc.value, ""));
  for (const auto& [parameter, value] : sumo_table_defaults(name))
    spec.parameters.set(find_parameter(parameter)->id, *parse_rational(value));
  sync_sumo_substeps(spec);
  return true;
}

// A SUMO model's sub-step count follows from dt and stepping as SUMO
// computes it; a dt range must keep it one number.
void sync_sumo_substeps(Spec& spec) {
  const CustomModel* m = spec.parameters.custom();
  if (!m || !sumo_model_text(m->source.name)) return;
  const auto stepping = own_parameter_index(*m, "stepping"), substeps = own_parameter_index(*m, "substeps");
  if (!stepping || !substeps) return;
  const Rational st = spec.parameters.own()[*stepping];
  const RationalRange dt = spec.dt ? *spec.dt : RationalRange{Rational(1, 1000), Rational(1, 1000)};
  // Whether the count is one number within its bounds is validate_spec's
  // question, asked once every --set is in.
  spec.parameters.set_own(*substeps, Rational(std::min(sumo_idm_substeps(dt.hi, st), 1000000L)));
}

// SUMO's IDM runs one number of sub-steps over the spec's dt, at most as
// many as the formula carries.
void check_sumo_substeps(const Spec& spec) {
  const CustomModel* m = spec.parameters.custom();
  if (!m || !sumo_model_text(m->source.name)) return;
  const auto stepping = own_parameter_index(*m, "stepping");
  if (!stepping) return;
  const Rational st = spec.parameters.own()[*stepping];
  const RationalRange dt = spec.dt ? *spec.dt : RationalRange{Rational(1, 1000), Rational(1, 1000)};
  const long lo = dt.lo == Rational(0) ? 1 : sumo_idm_substeps(dt.lo, st), hi = sumo_idm_substeps(dt.hi, st);
  const std::string dt_text =
      dt.is_value() ? to_exact_string(dt.lo) : "[" + to_exact_string(dt.lo) + ", " + to_exact_string(dt.hi) + "]";
  if (lo != hi)
    throw InputError(spec.source, "/dt",
                     "a step range within which SUMO runs one number of IDM sub-steps (stepping " + to_exact_string(st) +
                         " s: " + std::to_string(lo) + " at its min, " + std::to_string(hi) + " at its max)",
                     dt_text);
  if (hi > sumo_idm_max_substeps)
    throw InputError(spec.source, "/dt",
                     "a step that SUMO's IDM runs in at most " + std::to_string(sumo_idm_max_substeps) + " sub-steps (stepping " +
                         to_exact_string(st) + " s gives " + std::to_string(hi) + ")",
                     dt_text);
}

bool is_derived_sumo_parameter(const Spec& spec, const std::string& name) {
  const CustomModel* m = spec.parameters.custom();
  return m && sumo_model_text(m->source.name) && name == "substeps" && own_parameter_index(*m, "substeps");
}

void parse_model(const ExactJson& doc, const json& node, Spec& spec) {
  if (node.is_object()) {
    auto m = parse_custom_model(doc, node, "/model");
    spec.model = ModelId::custom;
    use_custom_model(spec.parameters, std::move(m));
    return;
  }
  const std::string name = require_string(doc, node, "/model");
  if (const ModelInfo* m = find_model(name)) {
    spec.model = m->id;
    return;
  }
  if (use_sumo_model(spec, name)) return;
  if (name.size() < 5 || name.substr(name.size() - 5) != ".json") parse_model_name(doc.source, "/model", name);
  namespace fs = std::filesystem;
  fs::path file(name);
  if (file.is_relative() && doc.source != "command line") file = fs::path(doc.source).parent_path() / file;
  if (!fs::is_regular_file(file))
    throw InputError(doc.source, "/model", "a model name or the path of a model file (relative to the spec's folder)",
                     "\"" + name + "\" (no file " + file.string() + ")");
  const ExactJson model_doc = read_exact_json_file(file.string());
  auto m = parse_custom_model(model_doc, model_doc.value, "");
  spec.model = ModelId::custom;
  use_custom_model(spec.parameters, std::move(m));
  spec.model_file = name;
}

struct DomainKey {
  const char* key;
  Var var;
  const char* lo;  // valid range of the variable
  const char* hi;
};
const DomainKey domain_keys[] = {
    {"v", Var::v, "-1000", "1000"},
    {"z", Var::z, "-1000000", "1000000"},
    {"v_leader", Var::v_leader, "0", "1000"},
    {"v_leader_next", Var::v_leader_next, "0", "1000"},
    {"dawdle", Var::dawdle, "0", "1"},
};

void parse_domain(const ExactJson& doc, const json& node, Spec& spec) {
  require_object(doc, node, "/domain");
  std::vector<std::string> keys;
  for (const auto& k : domain_keys) keys.emplace_back(k.key);
  reject_unknown_keys(doc, node, "/domain", keys);
  for (const auto& k : domain_keys) {
    if (!node.contains(k.key)) continue;
    const std::string path = std::string("/domain/") + k.key;
    const json& value = node[k.key];
    const Rational lo = *parse_rational(k.lo), hi = *parse_rational(k.hi);
    // v and z may leave one end open: {"min": 7} reaches to +infinity.
    if ((k.var == Var::v || k.var == Var::z) && value.is_object() && (value.contains("min") != value.contains("max"))) {
      reject_unknown_keys(doc, value, path, {"min", "max"});
      const bool has_min = value.contains("min");
      const std::string end_path = path + (has_min ? "/min" : "/max");
      const Rational end = exact_number(doc, value[has_min ? "min" : "max"], end_path);
      if (end < lo || hi < end)
        throw InputError(doc.source, end_path, std::string("a number within [") + k.lo + ", " + k.hi + "] " + var_unit(k.var),
                         to_exact_string(end));
      const auto i = static_cast<std::size_t>(k.var);
      (has_min ? spec.domain_unbounded.above : spec.domain_unbounded.below)[i] = true;
      spec.domain[k.var] = {end, end};  // the open end is set by certify_domain()
      continue;
    }
    const RationalRange r = parse_range(doc, value, path);
    if (r.lo < lo || hi < r.hi)
      throw InputError(doc.source, path, std::string("a range within [") + k.lo + ", " + k.hi + "] " +
                                             var_unit(k.var),
                       "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]");
    spec.domain[k.var] = r;
  }
}

std::vector<PrincipleId> parse_principle_list(const ExactJson& doc, const json& node, const std::string& path,
                                              bool premises) {
  if (!node.is_array()) throw InputError(doc.source, path, "an array of principle names", describe_json(node));
  std::vector<PrincipleId> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item = path + "/" + std::to_string(i);
    const PrincipleId id = parse_principle_name(doc.source, item, require_string(doc, node[i], item));
    if (premises && !principle_info(id).premise_form)
      throw InputError(doc.source, item, "a principle with a premise form at t (comfort-jam-spacing, "
                       "minimum-jam-spacing, forward-travel, speed-limit, minimum-time-gap, safe-stopping-distance)",
                       std::string("\"") + principle_info(id).name + "\"");
    if (std::find(out.begin(), out.end(), id) != out.end())
      throw InputError(doc.source, item, "each principle once", std::string("\"") + principle_info(id).name + "\" again");
    out.push_back(id);
  }
  return out;
}

void parse_principles(const ExactJson& doc, const json& node, Spec& spec) {
  spec.principles.clear();
  if (node.is_array()) {
    for (PrincipleId id : parse_principle_list(doc, node, "/principles", false))
      spec.principles.push_back({id, default_premises(id), {}});
  } else if (node.is_object()) {
    // Table order, whatever the key order.
    for (const auto& item : node.items())
      parse_principle_name(doc.source, child_pointer("/principles", item.key()), item.key());
    for (const auto& info : principle_table()) {
      if (!node.contains(info.name)) continue;
      const std::string path = child_pointer("/principles", info.name);
      const json& options = require_object(doc, node[info.name], path);
      std::vector<std::string> allowed = {"premises"};
      if (info.id == PrincipleId::maximum_speed) allowed.push_back("constraints");
      reject_unknown_keys(doc, options, path, allowed);
      PrincipleSelection sel{info.id, default_premises(info.id), {}};
      if (options.contains("premises")) sel.premises = parse_principle_list(doc, options["premises"], path + "/premises", true);
      if (options.contains("constraints")) {
        const std::string cpath = path + "/constraints";
        sel.options.maximum_speed_constraints = parse_principle_list(doc, options["constraints"], cpath, false);
        const auto& cs = sel.options.maximum_speed_constraints;
        for (std::size_t i = 0; i < cs.size(); ++i)
          if (cs[i] != PrincipleId::speed_limit && cs[i] != PrincipleId::minimum_time_gap &&
              cs[i] != PrincipleId::bounded_acceleration)
            throw InputError(doc.source, cpath + "/" + std::to_string(i),
                             "an upper bound on v(t+e): speed-limit, minimum-time-gap or bounded-acceleration",
                             std::string("\"") + principle_info(cs[i]).name + "\"");
        if (cs.empty()) throw InputError(doc.source, cpath, "at least one constraint", "an empty array");
      }
      spec.principles.push_back(std::move(sel));
    }
  } else {
    throw InputError(doc.source, "/principles", "an array of principle names or an object of principle options",
                     describe_json(node));
  }
  if (spec.principles.empty())
    throw InputError(doc.source, "/principles", "at least one principle", "none");
}

void parse_budget(const ExactJson& doc, const json& node, Spec& spec) {
  require_object(doc, node, "/budget");
  reject_unknown_keys(doc, node, "/budget", {"max_boxes", "max_depth", "time_limit"});
  auto integer = [&](const char* key, long lo, long hi) {
    const std::string path = std::string("/budget/") + key;
    const Rational q = exact_number(doc, node[key], path);
    if (q.denominator() != 1 || q < Rational(lo) || Rational(hi) < q)
      throw InputError(doc.source, path, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                       to_exact_string(q));
    return floor_to_long(q);
  };
  if (node.contains("max_boxes")) spec.budget.max_boxes = static_cast<std::uint64_t>(integer("max_boxes", 1, 1000000000));
  if (node.contains("max_depth")) spec.budget.max_depth = static_cast<int>(integer("max_depth", 0, 1000));
  if (node.contains("time_limit")) {
    const Rational q = exact_number(doc, node["time_limit"], "/budget/time_limit");
    if (q < Rational(0) || Rational(86400) < q)
      throw InputError(doc.source, "/budget/time_limit", "a number of seconds in [0, 86400] (0: none)", to_exact_string(q));
    spec.budget.time_limit = to_nearest_double(q);
  }
}

void parse_initial(const ExactJson& doc, const json& node, Spec& spec) {
  require_object(doc, node, "/initial");
  if (!node.contains("type"))
    throw InputError(doc.source, "/initial/type", "an initial-set type", "nothing (the key is missing)");
  const std::string type = require_string(doc, node["type"], "/initial/type");
  InitialSet init;
  if (type == "box") {
    init.kind = InitialKind::box;
    reject_unknown_keys(doc, node, "/initial", {"type", "v", "z", "v_leader"});
  } else if (type == "equilibrium") {
    init.kind = InitialKind::equilibrium;
    reject_unknown_keys(doc, node, "/initial", {"type", "v", "v_leader"});
  } else if (type == "premises") {
    init.kind = InitialKind::premises;
    reject_unknown_keys(doc, node, "/initial", {"type"});
  } else {
    throw InputError(doc.source, "/initial/type", "one of \"box\", \"equilibrium\", \"premises\"", "\"" + type + "\"");
  }
  auto range = [&](const char* key) -> std::optional<Range> {
    const std::string path = std::string("/initial/") + key;
    if (!node.contains(key)) return std::nullopt;
    const RationalRange r = parse_range(doc, node[key], path);
    return Range{r.lo, r.hi};
  };
  auto required = [&](const char* key) {
    if (auto r = range(key)) return *r;
    throw InputError(doc.source, std::string("/initial/") + key, "a number or {\"min\", \"max\"}",
                     "nothing (the key is missing)");
  };
  if (init.kind != InitialKind::premises) {
    init.v = required("v");
    if (init.kind == InitialKind::box) init.z = required("z");
    init.v_leader = range("v_leader");
  }
  spec.initial = init;
}

}  // namespace

AllTimeOptions all_time_options(const Spec& spec) {
  AllTimeOptions o;
  if (spec.horizon) o.horizon = *spec.horizon;
  if (spec.grid) {
    GridOptions g;
    g.cells = spec.grid->cells;
    g.max_depth = spec.grid->depth;
    g.max_leaves = spec.grid->max_cells;
    o.region_grid = g;
    o.grid_v = spec.grid->v, o.grid_z = spec.grid->z;
  }
  return o;
}

std::vector<PrincipleId> default_premises(PrincipleId id) {
  std::vector<PrincipleId> out;
  if (principle_info(id).premise_form) out.push_back(id);
  if (id != PrincipleId::forward_travel) out.push_back(PrincipleId::forward_travel);
  return out;
}

std::vector<PrincipleSelection> selected_principles(const Spec& spec) {
  if (!spec.principles.empty()) return spec.principles;
  std::vector<PrincipleSelection> all;
  for (const auto& info : principle_table()) all.push_back({info.id, default_premises(info.id), {}});
  return all;
}

Box certify_domain(const Spec& spec) {
  const ParameterSet& p = spec.parameters;
  const Rational mu = p[ParameterId::mu], beta = p[ParameterId::beta];
  const Rational stop = mu * p[ParameterId::tau_reaction] + mu * mu / (Rational(2) * beta);
  Box box;
  for (auto& r : box) r = {Rational(0), Rational(0)};
  auto set = [&](Var x, const Rational& lo, const Rational& hi) { box[static_cast<int>(x)] = {lo, hi}; };
  set(Var::v, Rational(0), mu);
  set(Var::z, Rational(0), p[ParameterId::zeta] + mu * p[ParameterId::tau] + Rational(2) * stop);
  const Rational leader_max = spec.leader.max_speed ? *spec.leader.max_speed : mu;
  if (spec.leader.kind == LeaderKind::bounded) {
    set(Var::v_leader, Rational(0), leader_max);
  } else if (spec.leader.kind != LeaderKind::stationary) {
    if (spec.leader.speed_given) set(Var::v_leader, spec.leader.speed, spec.leader.speed);
    else set(Var::v_leader, Rational(0), mu);
  }
  set(Var::v_leader_next, Rational(0), spec.leader.kind == LeaderKind::bounded ? leader_max : Rational(0));
  set(Var::v_leader_next2, Rational(0), spec.leader.kind == LeaderKind::bounded ? leader_max : Rational(0));
  const RationalRange dt = spec.dt ? *spec.dt : RationalRange{Rational(1, 1000), Rational(1, 1000)};
  set(Var::e, dt.lo, dt.hi);
  set(Var::dawdle, Rational(0), Rational(1));
  set(Var::dawdle2, Rational(0), Rational(1));
  for (const auto& [var, r] : spec.domain) {
    const auto i = static_cast<std::size_t>(var);
    Range range{r.lo, r.hi};
    // An open end: the search's window ends at the default's end, or one
    // unit (or the end's own size) past the given end when that lies beyond.
    auto reach = [](const Rational& q) { return q < Rational(-1) ? -q : Rational(1) < q ? q : Rational(1); };
    if (spec.domain_unbounded.above[i]) {
      const Rational& d = box[i].hi;
      range.hi = r.lo < d ? d : r.lo + reach(r.lo);
    }
    if (spec.domain_unbounded.below[i]) {
      const Rational& d = box[i].lo;
      range.lo = d < r.hi ? d : r.hi - reach(r.hi);
    }
    box[i] = range;
    if (var == Var::v_leader_next) box[static_cast<int>(Var::v_leader_next2)] = range;
    if (var == Var::dawdle) box[static_cast<int>(Var::dawdle2)] = range;
  }
  return box;
}

Rational single_step(const Spec& spec) { return spec.dt ? spec.dt->hi : Rational(1, 1000); }

std::vector<CertifyProblem> certify_problems(const Spec& spec) {
  LeaderAssumption leader;
  switch (spec.leader.kind) {
    case LeaderKind::stationary: leader.kind = LeaderClass::stationary; break;
    case LeaderKind::constant: leader.kind = LeaderClass::constant; break;
    case LeaderKind::braking:
      leader.kind = LeaderClass::braking;
      leader.decel = spec.leader.decel;
      break;
    case LeaderKind::trajectory:
      throw InputError(spec.source, "/leader/type", "a leader certify can range over (stationary, constant, braking or bounded)",
                       "\"trajectory\" (a recorded leader, for simulate)");
    case LeaderKind::bounded:
      leader.kind = LeaderClass::bounded;
      leader.max_speed = spec.leader.max_speed ? *spec.leader.max_speed : spec.parameters[ParameterId::mu];
      leader.max_accel = spec.leader.max_accel;
      leader.max_decel = spec.leader.max_decel;
      break;
  }
  Box domain = certify_domain(spec);
  std::vector<ParameterId> ranged;
  for (const auto& [id, r] : spec.parameter_ranges) {  // the table's order (map by ParameterId)
    domain[static_cast<std::size_t>(first_parameter_var) + ranged.size()] = {r.lo, r.hi};
    ranged.push_back(id);
  }
  std::vector<CertifyProblem> out;
  for (const auto& sel : selected_principles(spec)) {
    CertifyProblem p;
    p.model = spec.model;
    p.parameters = spec.parameters;
    p.principle = sel.id;
    p.premises = sel.premises;
    p.options = sel.options;
    p.leader = leader;
    p.domain = domain;
    p.unbounded = spec.domain_unbounded;
    p.ranged = ranged;
    // A ranging jam spacing the premises assume: z becomes the gap from it.
    const auto assumes = [&](PrincipleId id) { return std::find(p.premises.begin(), p.premises.end(), id) != p.premises.end(); };
    for (const auto& [jam, premise] : {std::pair{ParameterId::zeta, PrincipleId::comfort_jam_spacing},
                                       std::pair{ParameterId::zeta_min, PrincipleId::minimum_jam_spacing}}) {
      const auto r = spec.parameter_ranges.find(jam);
      if (p.gap_from || r == spec.parameter_ranges.end() || !assumes(premise)) continue;
      if (p.unbounded.below[static_cast<int>(Var::z)] || p.unbounded.above[static_cast<int>(Var::z)])
        throw InputError(spec.source, "/domain/z",
                         "both ends of z where a ranging jam spacing is assumed (z is then held as the gap from it)",
                         "an open end");
      Range& z = p.domain[static_cast<int>(Var::z)];
      p.gap_from = jam;
      p.z_range = z;
      const Rational lo = z.lo - r->second.hi;
      z = {lo < Rational(0) ? Rational(0) : lo, z.hi - r->second.lo};  // gap >= 0: the premise
      if (z.hi < z.lo) z.hi = z.lo;  // no spacing of the range reaches the jam spacing: the premises leave nothing
    }
    out.push_back(std::move(p));
  }
  return out;
}

void require_parameter_values(const Spec& spec, const std::string& what) {
  if (spec.parameter_ranges.empty()) return;
  const ParameterId id = spec.parameter_ranges.begin()->first;
  throw InputError(spec.source, std::string("/parameters/") + parameter_info(id).name,
                   "one value: " + what + " takes one value per parameter (ranges are for certify, region and check, docs/regions.md)",
                   "a range");
}

Spec default_spec(const std::string& model_name, const std::string& source) {
  Spec spec;
  spec.source = source;
  if (use_sumo_model(spec, model_name)) return spec;
  spec.model = parse_model_name(source, "--model", model_name).id;
  return spec;
}

Spec parse_spec(const ExactJson& doc) {
  Spec spec;
  spec.source = doc.source;
  const json& root = require_object(doc, doc.value, "");
  reject_unknown_keys(doc, root, "", {"description", "model", "parameters", "dt", "leader", "simulation",
                                      "domain", "principles", "budget", "initial", "horizon", "grid", "diagram",
                                      "resolution"});
  if (!root.contains("model")) throw InputError(doc.source, "/model", "a model name", "nothing (the key is missing)");
  parse_model(doc, root["model"], spec);
  if (root.contains("description"))
    spec.description = require_string(doc, root["description"], "/description");

  if (root.contains("parameters")) {
    const json& params = require_object(doc, root["parameters"], "/parameters");
    for (const auto& item : params.items()) {
      const std::string path = child_pointer("/parameters", item.key());
      if (is_derived_sumo_parameter(spec, item.key()))
        throw InputError(doc.source, path, "no substeps: SUMO's sub-steps follow from dt and stepping", describe_json(item.value()));
      if (set_own_parameter(spec, item.key(), [&] { return exact_number(doc, item.value(), path); }, path)) continue;
      const ParameterInfo* info = find_parameter(item.key());
      if (!info) {
        std::string names;
        for (const auto& p : parameter_table()) names += std::string(names.empty() ? "" : ", ") + p.name;
        if (const CustomModel* cm = spec.parameters.custom())
          for (const auto& p : cm->source.parameters) names += ", " + p.name;
        throw InputError(doc.source, path, "a parameter name (" + names + ")", "\"" + item.key() + "\"");
      }
      if (item.value().is_object()) {
        // A range: every value in it (one-step certify, docs/regions.md).
        const RationalRange r = parse_range(doc, item.value(), path);
        if (info->integer)
          throw InputError(doc.source, path, std::string("one value: ") + info->name + " is an integer and cannot range", "a range");
        set_parameter(spec, *info, r.hi, path + "/max");
        set_parameter(spec, *info, r.lo, path + "/min");
        if (r.lo < r.hi) {
          if (spec.parameter_ranges.size() >= max_ranged_parameters)
            throw InputError(doc.source, path, "at most " + std::to_string(max_ranged_parameters) + " parameters that range",
                             "a range");
          spec.parameter_ranges[info->id] = r;
        }
        continue;
      }
      set_parameter(spec, *info, exact_number(doc, item.value(), path), path);
    }
  }
  sync_sumo_substeps(spec);

  if (root.contains("resolution")) {
    const json& res = require_object(doc, root["resolution"], "/resolution");
    for (const auto& item : res.items()) {
      const std::string path = child_pointer("/resolution", item.key());
      const ParameterInfo* info = find_parameter(item.key());
      if (!info || !spec.parameter_ranges.count(info->id))
        throw InputError(doc.source, path, "the name of a parameter that ranges in /parameters", "\"" + item.key() + "\"");
      const Rational w = exact_number(doc, item.value(), path);
      if (!(Rational(0) < w)) throw InputError(doc.source, path, "a width > 0", to_exact_string(w));
      spec.resolution[info->id] = w;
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

  sync_sumo_substeps(spec);
  if (root.contains("leader")) {
    const json& leader = require_object(doc, root["leader"], "/leader");
    reject_unknown_keys(doc, leader, "/leader", {"type", "speed", "decel", "max_speed", "max_accel", "max_decel", "file"});
    if (!leader.contains("type"))
      throw InputError(doc.source, "/leader/type", "a leader type", "nothing (the key is missing)");
    spec.leader.kind = parse_leader_kind(doc.source, "/leader/type", require_string(doc, leader["type"], "/leader/type"));
    if (spec.leader.kind == LeaderKind::trajectory) {
      if (!leader.contains("file"))
        throw InputError(doc.source, "/leader/file", "the path of the leader's CSV (t,x,v), relative to the spec's folder",
                         "nothing (the key is missing)");
      spec.leader.file = require_string(doc, leader["file"], "/leader/file");
      std::filesystem::path file(spec.leader.file);
      if (file.is_relative() && doc.source != "command line") file = std::filesystem::path(doc.source).parent_path() / file;
      spec.leader.trajectory = read_leader_trajectory(file.string());
    } else if (leader.contains("file")) {
      throw InputError(doc.source, "/leader/file", "no file except for a \"trajectory\" leader",
                       std::string("a ") + to_string(spec.leader.kind) + " leader");
    }
    if (leader.contains("speed")) set_setting(spec, "leader_speed", exact_number(doc, leader["speed"], "/leader/speed"), "/leader/speed");
    if (leader.contains("decel")) set_setting(spec, "leader_decel", exact_number(doc, leader["decel"], "/leader/decel"), "/leader/decel");
    const std::pair<const char*, std::optional<Rational>*> bounds[] = {
        {"max_speed", &spec.leader.max_speed}, {"max_accel", &spec.leader.max_accel}, {"max_decel", &spec.leader.max_decel}};
    for (const auto& [key, target] : bounds) {
      if (!leader.contains(key)) continue;
      const std::string path = std::string("/leader/") + key;
      if (spec.leader.kind != LeaderKind::bounded)
        throw InputError(doc.source, path, "no " + std::string(key) + " except for a \"bounded\" leader",
                         std::string("a ") + to_string(spec.leader.kind) + " leader");
      const Rational q = exact_number(doc, leader[key], path);
      if (!(Rational(0) < q) || Rational(1000) < q)
        throw InputError(doc.source, path, "a number in (0, 1000]", to_exact_string(q));
      *target = q;
    }
  }
  if (root.contains("domain")) parse_domain(doc, root["domain"], spec);
  if (root.contains("principles")) parse_principles(doc, root["principles"], spec);
  if (root.contains("budget")) parse_budget(doc, root["budget"], spec);
  if (root.contains("initial")) parse_initial(doc, root["initial"], spec);
  if (root.contains("horizon")) {
    const Rational h = exact_number(doc, root["horizon"], "/horizon");
    if (!(Rational(0) < h) || Rational(100000) < h)
      throw InputError(doc.source, "/horizon", "a number of seconds in (0, 100000]", to_exact_string(h));
    spec.horizon = h;
  }
  if (root.contains("grid")) {
    const json& g = require_object(doc, root["grid"], "/grid");
    reject_unknown_keys(doc, g, "/grid", {"v", "z", "cells", "depth", "max_cells"});
    Spec::GridSetting grid;
    for (const char* key : {"v", "z"}) {
      if (!g.contains(key)) continue;
      const std::string path = std::string("/grid/") + key;
      const RationalRange r = parse_range(doc, g[key], path);
      if (!(r.lo < r.hi)) throw InputError(doc.source, path, "{\"min\", \"max\"} with min < max", to_exact_string(r.lo));
      (std::string(key) == "v" ? grid.v : grid.z) = Range{r.lo, r.hi};
    }
    auto count = [&](const char* key, long lo, long hi, auto& target) {
      if (!g.contains(key)) return;
      const std::string path = std::string("/grid/") + key;
      const json& n = g[key];
      if (!n.is_number_integer() || n.get<long>() < lo || n.get<long>() > hi)
        throw InputError(doc.source, path, "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]",
                         describe_json(n));
      target = static_cast<std::remove_reference_t<decltype(target)>>(n.get<long>());
    };
    count("cells", 1, 1024, grid.cells);
    count("depth", 0, 12, grid.depth);
    count("max_cells", 1, 10000000, grid.max_cells);
    spec.grid = grid;
  }

  if (root.contains("diagram")) {
    const json& d = require_object(doc, root["diagram"], "/diagram");
    reject_unknown_keys(doc, d, "/diagram", {"z_max"});
    Spec::DiagramSetting diagram;
    if (d.contains("z_max")) {
      diagram.z_max = exact_number(doc, d["z_max"], "/diagram/z_max");
      if (!(spec.parameters[ParameterId::zeta] < diagram.z_max) || Rational(100000) < diagram.z_max)
        throw InputError(doc.source, "/diagram/z_max", "a spacing in (zeta, 100000] m", to_exact_string(diagram.z_max));
    }
    spec.diagram = diagram;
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
    const auto exact = [&] {
      const auto q = parse_rational(text);
      if (!q)
        throw InputError("command line", where, "a decimal number such as 0.73 or a fraction such as 100/3",
                         "\"" + text + "\"");
      return *q;
    };
    if (is_derived_sumo_parameter(spec, name))
      throw InputError("command line", where, "no substeps: SUMO's sub-steps follow from dt and stepping", text);
    if (!is_setting && !info && set_own_parameter(spec, name, exact, where)) {
      sync_sumo_substeps(spec);
      spec.source = saved_source;
      return;
    }
    if (!is_setting && !info) {
      std::string names;
      for (const auto& p : parameter_table()) names += std::string(names.empty() ? "" : ", ") + p.name;
      for (const auto& s : settings) names += std::string(", ") + s.name;
      if (const CustomModel* cm = spec.parameters.custom())
        for (const auto& p : cm->source.parameters) names += ", " + p.name;
      throw InputError("command line", where, "a parameter or setting name (" + names + ")", "\"" + name + "\"");
    }
    const auto q = parse_rational(text);
    if (!q)
      throw InputError("command line", where, "a decimal number such as 0.73 or a fraction such as 100/3",
                       "\"" + text + "\"");
    if (info) {
      set_parameter(spec, *info, *q, where);
      spec.parameter_ranges.erase(info->id);  // one value now
      spec.resolution.erase(info->id);
    }
    else set_setting(spec, name, *q, where);
  }
  sync_sumo_substeps(spec);
  spec.source = saved_source;
}

void validate_spec(const Spec& spec) {
  check_sumo_substeps(spec);
  const ModelInfo& m = model_info(spec.model, spec.parameters);
  const auto lowest = [&](ParameterId id) {
    const auto r = spec.parameter_ranges.find(id);
    return r == spec.parameter_ranges.end() ? spec.parameters[id] : r->second.lo;
  };
  const auto highest = [&](ParameterId id) {
    const auto r = spec.parameter_ranges.find(id);
    return r == spec.parameter_ranges.end() ? spec.parameters[id] : r->second.hi;
  };
  if (model_uses(m, ParameterId::zeta) && model_uses(m, ParameterId::zeta_min) &&
      lowest(ParameterId::zeta) < highest(ParameterId::zeta_min))
    throw InputError(spec.source, "/parameters/zeta_min", "zeta_min <= zeta (" +
                     to_exact_string(lowest(ParameterId::zeta)) + " m)" +
                     (spec.parameter_ranges.empty() ? "" : " for every value in their ranges"),
                     to_exact_string(highest(ParameterId::zeta_min)));
  // The domain's defaults derive from these; with a range they are no one
  // value, so the spec must give the ranges itself.
  for (const ParameterId id : {ParameterId::zeta, ParameterId::tau, ParameterId::tau_reaction, ParameterId::mu, ParameterId::beta}) {
    if (!spec.parameter_ranges.count(id)) continue;
    const std::string because = std::string(" (its default derives from ") + parameter_info(id).name + ", which ranges)";
    for (const Var x : {Var::v, Var::z})
      if (!spec.domain.count(x))
        throw InputError(spec.source, std::string("/domain/") + var_name(x), std::string("a range") + because,
                         "nothing (the key is missing)");
    if (id == ParameterId::mu && spec.leader.kind == LeaderKind::bounded && !spec.leader.max_speed)
      throw InputError(spec.source, "/leader/max_speed", "a bounded leader's maximum speed (its default is mu, which ranges)",
                       "nothing (the key is missing)");
    if (id == ParameterId::mu && spec.leader.kind != LeaderKind::stationary && spec.leader.kind != LeaderKind::bounded &&
        !spec.leader.speed_given && !spec.domain.count(Var::v_leader))
      throw InputError(spec.source, "/domain/v_leader", "a range (its default is [0, mu], and mu ranges)",
                       "nothing (the key is missing)");
  }
  if (spec.leader.kind == LeaderKind::braking && spec.leader.decel == Rational(0))
    throw InputError(spec.source, "/leader/decel", "a deceleration > 0 for a braking leader", "none");
  // Settings that the leader or the model would silently ignore.
  const char* kind = to_string(spec.leader.kind);
  if (spec.leader.kind == LeaderKind::stationary && spec.leader.speed_given)
    throw InputError(spec.source, "/leader/speed", "no speed for a stationary leader (or --set leader_speed)",
                     to_exact_string(spec.leader.speed));
  if (spec.leader.kind == LeaderKind::trajectory && spec.leader.speed_given)
    throw InputError(spec.source, "/leader/speed", "no speed for a trajectory leader (its file gives every speed)",
                     to_exact_string(spec.leader.speed));
  if (spec.leader.kind != LeaderKind::braking && spec.leader.decel != Rational(0))
    throw InputError(spec.source, "/leader/decel", std::string("no decel except for a braking leader, not a ") + kind + " one",
                     to_exact_string(spec.leader.decel));
  if (!m.has_disturbance && spec.dawdle)
    throw InputError(spec.source, "/simulation/dawdle",
                     std::string("no dawdle (or --set dawdle) for ") + m.name + ", which has no disturbance",
                     to_exact_string(*spec.dawdle));
  if (!m.has_disturbance && spec.domain.count(Var::dawdle))
    throw InputError(spec.source, "/domain/dawdle", std::string("no dawdle range for ") + m.name + ", which has no disturbance",
                     "a range");
  if (spec.initial) {
    const InitialSet& init = *spec.initial;
    if (init.v_leader && spec.leader.kind == LeaderKind::stationary)
      throw InputError(spec.source, "/initial/v_leader", "no leader speed behind a stationary leader", "a range");
    // A scripted leader starts at its speed: initial leader speeds that
    // leave it out describe another leader than the spec's.
    if (init.v_leader && spec.leader.speed_given &&
        (spec.leader.kind == LeaderKind::constant || spec.leader.kind == LeaderKind::braking) &&
        (spec.leader.speed < init.v_leader->lo || init.v_leader->hi < spec.leader.speed))
      throw InputError(spec.source, "/initial/v_leader",
                       std::string("leader speeds that include the ") + kind + " leader's own, " +
                           to_exact_string(spec.leader.speed) + " m/s",
                       "[" + to_exact_string(init.v_leader->lo) + ", " + to_exact_string(init.v_leader->hi) + "]");
    Box d = certify_domain(spec);
    // Past an open end of v or z anything lies inside.
    for (Var x : {Var::v, Var::z}) {
      const auto i = static_cast<std::size_t>(x);
      if (spec.domain_unbounded.below[i]) d[i].lo = Rational(-1000000000);
      if (spec.domain_unbounded.above[i]) d[i].hi = Rational(1000000000);
    }
    auto inside = [](const Range& a, const Range& b) { return !(a.lo < b.lo) && !(b.hi < a.hi); };
    const Range& dv = d[static_cast<int>(Var::v)];
    const Range& dz = d[static_cast<int>(Var::z)];
    auto text = [](const Range& r) { return "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]"; };
    if (init.kind != InitialKind::premises && !inside(init.v, dv))
      throw InputError(spec.source, "/initial/v", "speeds inside the domain's v " + text(dv), text(init.v));
    if (init.kind == InitialKind::box && !inside(init.z, dz))
      throw InputError(spec.source, "/initial/z", "spacings inside the domain's z " + text(dz), text(init.z));
    if (init.kind == InitialKind::equilibrium) {
      const Rational zeta = spec.parameters[ParameterId::zeta], tau = spec.parameters[ParameterId::tau];
      const Range z{zeta + tau * init.v.lo, zeta + tau * init.v.hi};
      if (!inside(z, dz))
        throw InputError(spec.source, "/initial/v", "equilibrium spacings zeta + tau v inside the domain's z " + text(dz),
                         text(z));
    }
    const Range& dl = d[static_cast<int>(Var::v_leader)];
    if (init.v_leader && spec.leader.kind != LeaderKind::stationary && !inside(*init.v_leader, dl))
      throw InputError(spec.source, "/initial/v_leader", "leader speeds inside the domain's v_leader " + text(dl),
                       text(*init.v_leader));
  }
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
  if (s.leader.kind == LeaderKind::bounded)
    throw InputError(spec.source, "/leader/type", "a scripted leader for simulate (stationary, constant, braking or trajectory)",
                     "\"bounded\" (a class of leaders, for certify)");
  if (s.leader.kind == LeaderKind::trajectory) {
    // Its rows at t = k dt: the record and the step must agree.
    for (std::size_t k = 0; k < s.leader.trajectory.size(); ++k)
      if (!(s.leader.trajectory[k].t == Rational(static_cast<long>(k)) * s.dt))
        throw InputError(s.leader.file, "row " + std::to_string(k + 1),
                         "t = " + to_exact_string(Rational(static_cast<long>(k)) * s.dt) + " s (row k at k dt, dt = " +
                             to_exact_string(s.dt) + " s)",
                         to_exact_string(s.leader.trajectory[k].t));
  }
  if (Rational(static_cast<long>(max_simulation_steps)) < s.duration / s.dt) {
    // Blame what the spec set: a tiny dt, or else a long T.
    const bool dt_given = spec.dt.has_value();
    const char* path = dt_given && !spec.duration ? "/dt" : spec.duration && !dt_given ? "/simulation/T" : "/dt and /simulation/T";
    throw InputError(spec.source, path,
                     "T / dt at most 1e9 steps (T = " + to_exact_string(s.duration) + " s, dt = " +
                         (to_exact_string(s.dt).size() > 30 ? "about " + format_double(to_nearest_double(s.dt))
                                                            : to_exact_string(s.dt)) + " s)",
                     "more steps");
  }
  return s;
}

void add_custom_model_fields(json& out, const ParameterSet& ps) {
  const CustomModel* m = ps.custom();
  if (!m) return;
  out["model_definition"] = custom_model_json(*m);
  out["model_sha256"] = m->hash;
  json own = json::object();
  for (std::size_t i = 0; i < m->source.parameters.size(); ++i)
    own[m->source.parameters[i].name] = to_exact_string(ps.own()[i]);
  out["model_parameters"] = own;
}

void refuse_definition_beside_builtin(const ExactJson& doc, const json& parent, const std::string& path) {
  // A built-in name would be checked as the built-in model, and the
  // definition beside it silently ignored.
  for (const char* key : {"model_definition", "model_sha256", "model_parameters"})
    if (parent.contains(key))
      throw InputError(doc.source, path + "/" + key,
                       "nothing beside the built-in model \"" + parent["model"].get<std::string>() + "\" (or the custom model's own name in /model)",
                       "a " + std::string(key));
}

void read_custom_model_fields(const ExactJson& doc, const json& parent, const std::string& path, ParameterSet& ps) {
  const std::string mp = path + "/model";
  if (!parent.contains("model") || !parent["model"].is_string())
    throw InputError(doc.source, mp, "a model name", "nothing or not a string");
  const std::string name = parent["model"].get<std::string>();
  if (!parent.contains("model_definition"))
    throw InputError(doc.source, mp, "a built-in model name (or a model_definition for a custom model)", "\"" + name + "\"");
  auto m = read_custom_model(doc, parent["model_definition"], path + "/model_definition");
  if (m->source.name != name)
    throw InputError(doc.source, mp, "the name of the model_definition, \"" + m->source.name + "\"", "\"" + name + "\"");
  if (!parent.contains("model_sha256") || !parent["model_sha256"].is_string())
    throw InputError(doc.source, path + "/model_sha256", "the definition's SHA-256", "nothing or not a string");
  const std::string hash = parent["model_sha256"].get<std::string>();
  if (hash != m->hash)
    throw InputError(doc.source, path + "/model_sha256", "the SHA-256 of the model_definition, " + m->hash, hash);
  const std::string op = path + "/model_parameters";
  if (!parent.contains("model_parameters") || !parent["model_parameters"].is_object())
    throw InputError(doc.source, op, "an object of the model's own parameters", "nothing or not an object");
  const json& own = parent["model_parameters"];
  std::vector<Rational> values;
  for (const auto& p : m->source.parameters) {
    const std::string ip = child_pointer(op, p.name);
    if (!own.contains(p.name)) throw InputError(doc.source, ip, "an exact number", "nothing (the key is missing)");
    const Rational q = exact_number(doc, own[p.name], ip);
    if ((p.min && q < *p.min) || (p.max && *p.max < q))
      throw InputError(doc.source, ip, "a value inside the parameter's range", to_exact_string(q));
    values.push_back(q);
  }
  if (own.size() != values.size())
    throw InputError(doc.source, op, "exactly the model's own parameters", std::to_string(own.size()) + " entries");
  ps.set_custom(std::move(m), std::move(values));
}

json custom_model_json(const CustomModel& m) {
  const CustomModelSource& s = m.source;
  json out = {{"name", s.name}, {"update", s.update}};
  if (!s.defined_when.empty()) out["defined_when"] = s.defined_when;
  if (!s.description.empty()) out["description"] = s.description;
  if (!s.parameters.empty()) {
    json params = json::object();
    for (const auto& p : s.parameters) {
      json q = {{"default", to_exact_string(p.default_value)}};
      if (!p.unit.empty()) q["unit"] = p.unit;
      if (!p.description.empty()) q["description"] = p.description;
      if (p.min || p.max) {
        q["range"] = json::object();
        if (p.min) q["range"]["min"] = to_exact_string(*p.min);
        if (p.max) q["range"]["max"] = to_exact_string(*p.max);
      }
      params[p.name] = q;
    }
    out["parameters"] = params;
  }
  if (!s.lets.empty()) {
    json lets = json::object();
    for (const auto& d : s.lets) lets[d.name] = d.text;
    out["let"] = lets;
  }
  if (s.input)
    out["inputs"] = {{s.input->name, {{"min", to_exact_string(s.input->min)}, {"max", to_exact_string(s.input->max)}}}};
  if (!s.phases.empty()) {
    json phases = json::array();  // pairs: JSON objects do not keep their order
    for (const auto& [name, text] : s.phases) phases.push_back({name, text});
    out["phases"] = phases;
  }
  return out;
}

json spec_to_json(const Spec& spec) {
  const ModelInfo& m = model_info(spec.model, spec.parameters);
  json out;
  out["model"] = m.name;
  if (const CustomModel* cm = spec.parameters.custom()) out["model"] = custom_model_json(*cm);
  if (!spec.description.empty()) out["description"] = spec.description;
  json params = json::object();
  for (const auto& info : parameter_table())
    if (model_uses(m, info.id) || spec.given.count(info.id)) {
      const auto r = spec.parameter_ranges.find(info.id);
      if (r == spec.parameter_ranges.end()) params[info.name] = to_exact_string(spec.parameters[info.id]);
      else params[info.name] = {{"min", to_exact_string(r->second.lo)}, {"max", to_exact_string(r->second.hi)}};
    }
  if (const CustomModel* cm = spec.parameters.custom())
    for (std::size_t i = 0; i < cm->source.parameters.size(); ++i)
      params[cm->source.parameters[i].name] = to_exact_string(spec.parameters.own()[i]);
  out["parameters"] = params;
  if (!spec.resolution.empty()) {
    json res = json::object();
    for (const auto& [id, w] : spec.resolution) res[parameter_info(id).name] = to_exact_string(w);
    out["resolution"] = res;
  }
  if (spec.dt) {
    if (spec.dt->is_value()) out["dt"] = to_exact_string(spec.dt->lo);
    else out["dt"] = {{"min", to_exact_string(spec.dt->lo)}, {"max", to_exact_string(spec.dt->hi)}};
  }
  json leader = {{"type", to_string(spec.leader.kind)}};
  if (spec.leader.kind == LeaderKind::trajectory) leader["file"] = spec.leader.file;
  else if (spec.leader.kind != LeaderKind::stationary) leader["speed"] = to_exact_string(spec.leader.speed);
  if (spec.leader.kind == LeaderKind::braking) leader["decel"] = to_exact_string(spec.leader.decel);
  if (spec.leader.max_speed) leader["max_speed"] = to_exact_string(*spec.leader.max_speed);
  if (spec.leader.max_accel) leader["max_accel"] = to_exact_string(*spec.leader.max_accel);
  if (spec.leader.max_decel) leader["max_decel"] = to_exact_string(*spec.leader.max_decel);
  out["leader"] = leader;
  if (!spec.domain.empty()) {
    json domain = json::object();
    for (const auto& [var, r] : spec.domain) {
      const auto i = static_cast<std::size_t>(var);
      if (spec.domain_unbounded.above[i] && spec.domain_unbounded.below[i]) domain[var_name(var)] = json::object();
      else if (spec.domain_unbounded.above[i]) domain[var_name(var)] = {{"min", to_exact_string(r.lo)}};
      else if (spec.domain_unbounded.below[i]) domain[var_name(var)] = {{"max", to_exact_string(r.hi)}};
      else if (r.is_value()) domain[var_name(var)] = to_exact_string(r.lo);
      else domain[var_name(var)] = {{"min", to_exact_string(r.lo)}, {"max", to_exact_string(r.hi)}};
    }
    out["domain"] = domain;
  }
  if (spec.initial) {
    json init = {{"type", to_string(spec.initial->kind)}};
    auto range = [](const Range& r) -> json {
      if (r.lo == r.hi) return to_exact_string(r.lo);
      return {{"min", to_exact_string(r.lo)}, {"max", to_exact_string(r.hi)}};
    };
    if (spec.initial->kind != InitialKind::premises) {
      init["v"] = range(spec.initial->v);
      if (spec.initial->kind == InitialKind::box) init["z"] = range(spec.initial->z);
      if (spec.leader.kind != LeaderKind::stationary && spec.initial->v_leader)
        init["v_leader"] = range(*spec.initial->v_leader);
    }
    out["initial"] = init;
  }
  if (spec.horizon) out["horizon"] = to_exact_string(*spec.horizon);
  if (spec.diagram) out["diagram"] = {{"z_max", to_exact_string(spec.diagram->z_max)}};
  if (spec.grid) {
    json g = {{"cells", spec.grid->cells}, {"depth", spec.grid->depth}, {"max_cells", spec.grid->max_cells}};
    for (const auto& [key, r] : {std::pair{"v", spec.grid->v}, std::pair{"z", spec.grid->z}})
      if (r) g[key] = {{"min", to_exact_string(r->lo)}, {"max", to_exact_string(r->hi)}};
    out["grid"] = g;
  }
  if (!spec.principles.empty()) {
    json principles = json::object();
    for (const auto& sel : spec.principles) {
      json entry = json::object();
      json premises = json::array();
      for (PrincipleId id : sel.premises) premises.push_back(principle_info(id).name);
      entry["premises"] = premises;
      if (sel.id == PrincipleId::maximum_speed) {
        json cs = json::array();
        for (PrincipleId id : sel.options.maximum_speed_constraints) cs.push_back(principle_info(id).name);
        entry["constraints"] = cs;
      }
      principles[principle_info(sel.id).name] = entry;
    }
    out["principles"] = principles;
  }
  json sim = json::object();
  const std::pair<const char*, const std::optional<Rational>*> fields[] = {
      {"v0", &spec.v0}, {"z0", &spec.z0}, {"T", &spec.duration}, {"dawdle", &spec.dawdle}, {"stop_speed", &spec.stop_speed}};
  for (const auto& [name, value] : fields)
    if (*value) sim[name] = to_exact_string(**value);
  if (!sim.empty()) out["simulation"] = sim;
  return out;
}

}  // namespace cfcert
