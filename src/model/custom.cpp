#include "cfcert/model/custom.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <nlohmann/json.hpp>

namespace cfcert {

namespace {

bool identifier(const std::string& s) {
  if (s.empty() || s.size() > 64 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Names a formula cannot redefine: functions and words of the grammar.
const std::vector<std::string> reserved = {"sqrt", "abs", "exp", "log", "tanh", "min", "max", "if",
                                           "and",  "or",  "not", "v_next"};

void check_new_name(const std::string& pointer, const std::string& name, const std::vector<std::string>& taken) {
  if (!identifier(name))
    throw CustomModelError(pointer, "a name of letters, digits and _ (not starting with a digit, at most 64)",
                           "\"" + name + "\"");
  if (std::find(reserved.begin(), reserved.end(), name) != reserved.end() ||
      std::find(taken.begin(), taken.end(), name) != taken.end())
    throw CustomModelError(pointer, "a name not already taken by a variable, a parameter, a function or a definition",
                           "\"" + name + "\"");
}

// A formula error as a model error at `pointer`.
[[noreturn]] void rethrow(const std::string& pointer, const formula::FormulaError& e) {
  const std::string what = e.what();
  const auto nl = what.find('\n');
  throw CustomModelError(pointer, e.expected(), e.found(), e.column(), nl == std::string::npos ? "" : what.substr(nl + 1));
}

void collect_leaves(const formula::Formula& f, int node, std::vector<int>& out) {
  const formula::Node& n = f.nodes[static_cast<std::size_t>(node)];
  if (n.op == formula::Op::min || n.op == formula::Op::max) {
    for (int a : n.args) collect_leaves(f, a, out);
  } else if (n.op == formula::Op::if_then_else) {
    collect_leaves(f, n.args[1], out);
    collect_leaves(f, n.args[2], out);
  } else {
    out.push_back(node);
  }
}

// Cases of a min/max nest: a leaf is the value where it wins its min/max
// and that node wins its parent's, up to the root. False (no cases) when
// the nest holds an if (a jump) or more than max_cases leaves.
constexpr std::size_t max_cases = 16;
bool collect_cases(const formula::Formula& f, int node, std::vector<std::pair<int, int>> path,
                   std::vector<CustomModel::Case>& out) {
  const formula::Node& n = f.nodes[static_cast<std::size_t>(node)];
  if (n.op == formula::Op::if_then_else) return false;
  if (n.op != formula::Op::min && n.op != formula::Op::max) {
    if (out.size() >= max_cases) return false;
    out.push_back({node, std::move(path)});
    return true;
  }
  for (std::size_t i = 0; i < n.args.size(); ++i) {
    auto p = path;
    for (std::size_t j = 0; j < n.args.size(); ++j)
      if (j != i)
        p.push_back(n.op == formula::Op::min ? std::make_pair(n.args[j], n.args[i]) : std::make_pair(n.args[i], n.args[j]));
    if (!collect_cases(f, n.args[i], std::move(p), out)) return false;
  }
  return true;
}

std::string canonical_text(const CustomModelSource& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["description"] = s.description;
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : s.parameters) {
    nlohmann::json q = {{"name", p.name}, {"unit", p.unit}, {"default", to_exact_string(p.default_value)}};
    if (p.min) q["min"] = to_exact_string(*p.min);
    if (p.max) q["max"] = to_exact_string(*p.max);
    params.push_back(q);
  }
  j["parameters"] = params;
  nlohmann::json lets = nlohmann::json::array();
  for (const auto& d : s.lets) lets.push_back({d.name, d.text});
  j["let"] = lets;
  j["update"] = s.update;
  j["defined_when"] = s.defined_when;
  if (s.input) j["input"] = {{"name", s.input->name}, {"min", to_exact_string(s.input->min)}, {"max", to_exact_string(s.input->max)}};
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& [name, text] : s.phases) phases.push_back({name, text});
  j["phases"] = phases;
  return j.dump();
}

}  // namespace

std::pair<Rational, Rational> custom_input_range(const CustomModel& m) {
  if (!m.source.input) return {Rational(0), Rational(1)};
  return {m.source.input->min, m.source.input->max};
}

void use_custom_model(ParameterSet& parameters, std::shared_ptr<const CustomModel> model) {
  std::vector<Rational> defaults;
  for (const auto& p : model->source.parameters) defaults.push_back(p.default_value);
  parameters.set_custom(std::move(model), std::move(defaults));
}

std::shared_ptr<CustomModel> compile_custom_model(CustomModelSource source) {
  auto m = std::make_shared<CustomModel>();
  if (source.name.empty() || source.name.size() > 64 ||
      source.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
    throw CustomModelError("/name", "a model name of letters, digits, _ and - (at most 64)", "\"" + source.name + "\"");
  std::vector<std::string> names = {"v", "z", "v_L", "e"};
  for (const auto& info : parameter_table()) names.push_back(info.name);
  if (source.parameters.size() > max_custom_parameters)
    throw CustomModelError("/parameters", "at most " + std::to_string(max_custom_parameters) + " parameters",
                           std::to_string(source.parameters.size()));
  for (const auto& p : source.parameters) {
    const std::string at = "/parameters/" + p.name;
    check_new_name(at, p.name, names);
    if (p.min && p.max && *p.max < *p.min)
      throw CustomModelError(at + "/range", "min <= max", to_exact_string(*p.min) + " > " + to_exact_string(*p.max));
    if ((p.min && p.default_value < *p.min) || (p.max && *p.max < p.default_value))
      throw CustomModelError(at + "/default", "a default inside the parameter's range", to_exact_string(p.default_value));
    names.push_back(p.name);
  }
  if (source.input) {
    const std::string at = "/inputs/" + source.input->name;
    check_new_name(at, source.input->name, names);
    if (source.input->max < source.input->min)
      throw CustomModelError(at, "min <= max", to_exact_string(source.input->min) + " > " + to_exact_string(source.input->max));
    names.push_back(source.input->name);
  }
  if (source.lets.size() > formula::max_let_definitions)
    throw CustomModelError("/let", "at most " + std::to_string(formula::max_let_definitions) + " definitions",
                           std::to_string(source.lets.size()));
  // Each definition parsed alone first, so an error names its definition.
  std::vector<std::string> with_lets = names;
  for (const auto& d : source.lets) {
    check_new_name("/let/" + d.name, d.name, with_lets);
    with_lets.push_back(d.name);
  }
  for (const auto& d : source.lets) {
    try {
      formula::parse(d.text, with_lets);
    } catch (const formula::FormulaError& e) {
      rethrow("/let/" + d.name, e);
    }
  }
  try {
    m->lets = formula::parse_definitions(source.lets, names);
  } catch (const formula::FormulaError& e) {
    // A cycle: found() is "the cycle a -> b -> a".
    std::string first = e.found().substr(std::min(e.found().size(), std::string("the cycle ").size()));
    first = first.substr(0, first.find(' '));
    throw CustomModelError("/let/" + first, e.expected(), e.found());
  }
  if (!source.defined_when.empty()) {
    try {
      m->defined_when = formula::parse_condition(source.defined_when, names);
    } catch (const formula::FormulaError& e) {
      rethrow("/defined_when", e);
    }
  }
  std::vector<std::string> all = names;
  for (const auto& n : m->lets.order) all.push_back(n);
  try {
    m->update = formula::parse(source.update, all);
  } catch (const formula::FormulaError& e) {
    rethrow("/update", e);
  }
  if (source.phases.size() + 1 > max_custom_phases)
    throw CustomModelError("/phases", "at most " + std::to_string(max_custom_phases - 1) + " named phases",
                           std::to_string(source.phases.size()));
  all.push_back("v_next");
  std::vector<std::string> phase_names;
  for (const auto& [name, text] : source.phases) {
    if (!identifier(name) && name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
      throw CustomModelError("/phases/" + name, "a phase name of letters, digits, _ and -", "\"" + name + "\"");
    if (std::find(phase_names.begin(), phase_names.end(), name) != phase_names.end() || name == "otherwise")
      throw CustomModelError("/phases/" + name, "a phase name not already used (nor \"otherwise\")", "\"" + name + "\"");
    try {
      m->phase_conditions.push_back(formula::parse_condition(text, all));
    } catch (const formula::FormulaError& e) {
      rethrow("/phases/" + name, e);
    }
    phase_names.push_back(name);
  }
  if (!source.phases.empty()) {
    phase_names.push_back("otherwise");
  } else {
    collect_leaves(m->update, m->update.root(), m->leaves);
    if (m->leaves.size() == 1) {
      phase_names.push_back("update");
    } else {
      for (std::size_t k = 0; k < std::min(m->leaves.size(), max_custom_phases); ++k)
        phase_names.push_back("branch-" + std::to_string(k + 1) +
                              (k + 1 == max_custom_phases && m->leaves.size() > max_custom_phases ? "+" : ""));
    }
  }
  m->phase_names = phase_names;
  // The one node array: defined_when, the lets, the update, the phases.
  std::vector<int> let_roots;
  auto append = [&](const formula::Formula& f) {
    const int offset = static_cast<int>(m->program.nodes.size());
    for (formula::Node n : f.nodes) {
      for (int& a : n.args) a += offset;
      if (n.op == formula::Op::name && n.slot >= static_cast<int>(names.size())) {
        const std::size_t k = static_cast<std::size_t>(n.slot) - names.size();
        n.slot = -1 - (k < let_roots.size() ? let_roots[k] : m->update_root);  // a let, or v_next
      }
      m->program.nodes.push_back(std::move(n));
    }
    return static_cast<int>(m->program.nodes.size()) - 1;
  };
  if (m->defined_when) m->domain_root = append(*m->defined_when);
  m->domain_end = m->program.nodes.size();
  for (const auto& f : m->lets.formulas) let_roots.push_back(append(f));
  const int update_offset = static_cast<int>(m->program.nodes.size());
  m->update_root = append(m->update);
  m->update_end = m->program.nodes.size();
  for (const auto& f : m->phase_conditions) m->phase_roots.push_back(append(f));
  const formula::Op root_op = m->update.nodes.back().op;
  if ((root_op == formula::Op::min || root_op == formula::Op::max) &&
      !collect_cases(m->update, m->update.root(), {}, m->cases))
    m->cases.clear();
  // Leaves and cases as nodes of the one array.
  for (int& leaf : m->leaves) leaf += update_offset;
  for (auto& c : m->cases) {
    c.leaf += update_offset;
    for (auto& [a, b] : c.when) a += update_offset, b += update_offset;
  }
  m->names = names;
  // The row: principle parameters read, phases, disturbance.
  std::vector<bool> reads(parameter_count, false);
  auto mark = [&](const formula::Formula& f) {
    for (const auto& n : f.nodes)
      if (n.op == formula::Op::name && n.slot >= static_cast<int>(custom_detail::state_slots) &&
          n.slot < static_cast<int>(custom_detail::state_slots + parameter_count))
        reads[static_cast<std::size_t>(n.slot) - custom_detail::state_slots] = true;
  };
  for (const auto& f : m->lets.formulas) mark(f);
  mark(m->update);
  if (m->defined_when) mark(*m->defined_when);
  for (const auto& f : m->phase_conditions) mark(f);
  m->source = std::move(source);
  m->canonical = canonical_text(m->source);
  m->title = m->source.description.empty() ? "custom model " + m->source.name : m->source.description;
  m->info.id = ModelId::custom;
  m->info.name = m->source.name.c_str();
  m->info.title = m->title.c_str();
  m->info.equation = m->source.update.c_str();
  for (const auto& info : parameter_table())
    if (reads[static_cast<std::size_t>(info.id)]) m->info.parameters.push_back(info.id);
  for (std::size_t k = 0; k < m->phase_names.size(); ++k)
    m->info.phases.push_back(static_cast<Phase>(first_custom_phase_bit + k));
  m->info.has_disturbance = m->source.input.has_value();
  m->unit_input = m->source.input && m->source.input->min == Rational(0) && m->source.input->max == Rational(1);
  static std::atomic<std::uint64_t> serials{0};
  m->serial = ++serials;
  return m;
}

}  // namespace cfcert
