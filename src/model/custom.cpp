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
const std::vector<std::string> reserved = {"sqrt", "abs", "exp", "log", "tanh", "floor", "min", "max", "if",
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

// The program as a tape for doubles (CustomModel::tape): operations only.
// Values live in one array: the slots, then the constants, then each
// operation's result; a name or a number node is its place there.
void build_tape(CustomModel& m) {
  using Op = CustomModel::TapeOp;
  const auto& nodes = m.program.nodes;
  m.tape.clear();
  m.tape_args.clear();
  m.tape_constants.clear();
  m.tape_place.assign(nodes.size(), 0);
  const int slots = static_cast<int>(m.names.size());  // the input's included
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].op == formula::Op::number) {
      m.tape_place[i] = slots + static_cast<int>(m.tape_constants.size());
      m.tape_constants.push_back(num::lift<double>(nodes[i].value));
    }
  m.tape_base = slots + static_cast<int>(m.tape_constants.size());
  // Operations of parameters and constants alone come first: a run with
  // the parameters of the last one skips them.
  std::vector<bool> invariant(nodes.size(), false);
  const int parameter_slots_end = static_cast<int>(m.names.size()) - (m.source.input ? 1 : 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const formula::Node& n = nodes[i];
    if (n.op == formula::Op::number) invariant[i] = true;
    else if (n.op == formula::Op::name)
      invariant[i] = n.slot >= 0 ? n.slot >= static_cast<int>(custom_detail::state_slots) && n.slot < parameter_slots_end
                                 : invariant[static_cast<std::size_t>(-1 - n.slot)];
    else
      invariant[i] = std::all_of(n.args.begin(), n.args.end(), [&](int a) { return invariant[static_cast<std::size_t>(a)]; });
  }
  std::vector<std::size_t> order;
  for (const bool first : {true, false})
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].op != formula::Op::number && nodes[i].op != formula::Op::name && invariant[i] == first) order.push_back(i);
  // Names take their places in node order, after the operations they name.
  for (std::size_t k = 0; k < order.size(); ++k) m.tape_place[order[k]] = m.tape_base + static_cast<int>(k);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].op == formula::Op::name)
      m.tape_place[i] = nodes[i].slot >= 0 ? nodes[i].slot : m.tape_place[static_cast<std::size_t>(-1 - nodes[i].slot)];
  for (const std::size_t i : order) {
    const formula::Node& n = nodes[i];
    CustomModel::TapeNode t;
    const auto arg = [&](std::size_t k) { return k < n.args.size() ? m.tape_place[static_cast<std::size_t>(n.args[k])] : 0; };
    t.a = arg(0), t.b = arg(1), t.c = arg(2);
    switch (n.op) {
      case formula::Op::number:
      case formula::Op::name: break;
      case formula::Op::neg: t.op = Op::neg; break;
      case formula::Op::add: t.op = Op::add; break;
      case formula::Op::sub: t.op = Op::sub; break;
      case formula::Op::mul: t.op = Op::mul; break;
      case formula::Op::div: t.op = Op::div; break;
      case formula::Op::pow_int: t.op = n.exponent == 2 ? Op::square : Op::pow_int, t.exponent = n.exponent; break;
      case formula::Op::sqrt: t.op = Op::sqrt; break;
      case formula::Op::abs: t.op = Op::abs; break;
      case formula::Op::exp: t.op = Op::exp; break;
      case formula::Op::log: t.op = Op::log; break;
      case formula::Op::tanh: t.op = Op::tanh; break;
      case formula::Op::floor: t.op = Op::floor; break;
      case formula::Op::min:
      case formula::Op::max:
        t.op = n.op == formula::Op::min ? Op::min : Op::max;
        t.extra_begin = static_cast<int>(m.tape_args.size());
        for (std::size_t k = 2; k < n.args.size(); ++k) m.tape_args.push_back(arg(k));
        t.extra_end = static_cast<int>(m.tape_args.size());
        break;
      case formula::Op::if_then_else: t.op = Op::if_then_else; break;
      case formula::Op::less: t.op = Op::less; break;
      case formula::Op::less_equal: t.op = Op::less_equal; break;
      case formula::Op::greater: t.op = Op::less, t.a = arg(1), t.b = arg(0); break;
      case formula::Op::greater_equal: t.op = Op::less_equal, t.a = arg(1), t.b = arg(0); break;
      case formula::Op::logical_and: t.op = Op::logical_and; break;
      case formula::Op::logical_or: t.op = Op::logical_or; break;
      case formula::Op::logical_not: t.op = Op::logical_not; break;
    }
    m.tape.push_back(t);
  }
  m.tape_invariant_end = 0;
  for (const std::size_t i : order) m.tape_invariant_end += invariant[i];
  // The rest in three stretches: the domain's, the update's, the phases'.
  const auto tape_end = [&](std::size_t program_end) {
    std::size_t k = m.tape_invariant_end;
    for (std::size_t i = 0; i < program_end; ++i)
      k += nodes[i].op != formula::Op::number && nodes[i].op != formula::Op::name && !invariant[i];
    return k;
  };
  m.tape_domain_end = tape_end(m.domain_end);
  m.tape_update_end = tape_end(m.update_end);
  // Which stretches can run eagerly, and the invariant results they read.
  const auto stretch = [&](std::size_t lo, std::size_t hi, int root) {
    CustomModel::Stretch out;
    if (root < 0) return out;
    std::vector<bool> reached(nodes.size(), false);
    std::vector<int> todo{root};
    while (!todo.empty()) {
      const auto k = static_cast<std::size_t>(todo.back());
      todo.pop_back();
      if (reached[k]) continue;
      reached[k] = true;
      for (const int a : nodes[k].args) todo.push_back(a);
      if (nodes[k].op == formula::Op::name && nodes[k].slot < 0) todo.push_back(-1 - nodes[k].slot);
    }
    const int invariant_lo = m.tape_base, invariant_hi = m.tape_base + static_cast<int>(m.tape_invariant_end);
    const auto read = [&](int place) {
      if (place >= invariant_lo && place < invariant_hi && std::find(out.reads.begin(), out.reads.end(), place) == out.reads.end())
        out.reads.push_back(place);
    };
    out.eager = true;
    for (std::size_t i = lo; i < hi; ++i) {
      const formula::Node& n = nodes[i];
      if (n.op == formula::Op::number || n.op == formula::Op::name || invariant[i]) continue;
      if (!reached[i] || n.op == formula::Op::if_then_else || n.op == formula::Op::logical_and ||
          n.op == formula::Op::logical_or)
        out.eager = false;
      for (const int a : n.args) read(m.tape_place[static_cast<std::size_t>(a)]);
    }
    read(m.tape_place[static_cast<std::size_t>(root)]);
    return out;
  };
  m.tape_domain = stretch(0, m.domain_end, m.domain_root);
  m.tape_update = stretch(m.domain_end, m.update_end, m.update_root);
  m.leaf_index.assign(nodes.size(), -1);
  for (std::size_t k = m.leaves.size(); k-- > 0;)  // the first occurrence wins
    m.leaf_index[static_cast<std::size_t>(m.leaves[k])] =
        static_cast<int>(std::min<std::size_t>(k, max_custom_phases - 1));
}

}  // namespace

std::pair<Rational, Rational> custom_input_range(const CustomModel& m) {
  if (!m.source.input) return {Rational(0), Rational(1)};
  return {m.source.input->min, m.source.input->max};
}

std::optional<std::size_t> own_parameter_index(const CustomModel& model, std::string_view name) {
  for (std::size_t i = 0; i < model.source.parameters.size(); ++i)
    if (model.source.parameters[i].name == name) return i;
  return std::nullopt;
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
  {
    std::vector<int> roots = m->phase_roots;
    roots.push_back(m->domain_root);
    roots.push_back(m->update_root);
    formula::mark_guarded_divisions(m->program, roots);
  }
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
  // A condition sqrt(A) - K >= x (through lets' names): its nodes, for the
  // squared form (CustomModel::Case).
  {
    const auto& nodes = m->program.nodes;
    auto through = [&](int i) {
      while (nodes[static_cast<std::size_t>(i)].op == formula::Op::name && nodes[static_cast<std::size_t>(i)].slot < 0)
        i = -1 - nodes[static_cast<std::size_t>(i)].slot;
      return i;
    };
    for (auto& c : m->cases)
      for (const auto& [a, b] : c.when) {
        const int s = through(a);
        const formula::Node& n = nodes[static_cast<std::size_t>(s)];
        if (n.op != formula::Op::sub) continue;
        const int r = through(n.args[0]);
        if (nodes[static_cast<std::size_t>(r)].op != formula::Op::sqrt) continue;
        c.root_argument = nodes[static_cast<std::size_t>(r)].args[0];
        c.root_offset = n.args[1];
        c.below_root = b;
        break;
      }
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
  build_tape(*m);
  static std::atomic<std::uint64_t> serials{0};
  m->serial = ++serials;
  return m;
}

namespace custom_detail {

namespace {
constexpr std::uint8_t truth_flag = 1, defined_flag = 2;

// The phase bits of the leaves that give the update's value (doubles
// decide every comparison: one leaf).
void active_leaf_double(const CustomModel& m, const double* value, const std::uint8_t* flags, int node, PhaseSet& out) {
  const auto place = [&](int k) { return m.tape_place[static_cast<std::size_t>(k)]; };
  for (;;) {
    const formula::Node& n = m.program.nodes[static_cast<std::size_t>(node)];
    if (n.op == formula::Op::if_then_else) {
      node = (flags[place(n.args[0])] & truth_flag) ? n.args[1] : n.args[2];
      continue;
    }
    if (n.op == formula::Op::min || n.op == formula::Op::max) {
      // The first argument attaining the extremum (as in active_leaves).
      int best = n.args[0];
      for (std::size_t k = 1; k < n.args.size(); ++k) {
        const double x = value[place(n.args[k])], y = value[place(best)];
        if (n.op == formula::Op::min ? x < y : x > y) best = n.args[k];
      }
      node = best;
      continue;
    }
    const int k = m.leaf_index[static_cast<std::size_t>(node)];
    out.add(static_cast<Phase>(first_custom_phase_bit + static_cast<unsigned>(k < 0 ? 0 : k)));
    return;
  }
}

// Operations [begin, end) of the tape. Lazy: a result is defined where
// its arguments are, as evaluate_into has it (an if only through the
// branch it takes, and/or only where the right operand is evaluated).
// Eager (a stretch without if/and/or whose every operation the root
// uses): no definedness per node; returns whether every partial
// operation was defined.
template <bool lazy>
bool run_tape(const CustomModel& m, double* value, std::uint8_t* flags, std::size_t begin, std::size_t end) {
  using Op = CustomModel::TapeOp;
  const CustomModel::TapeNode* tape = m.tape.data();
  double* out = value + m.tape_base;
  std::uint8_t* out_flags = flags + m.tape_base;
  bool all_defined = true;
  for (std::size_t i = begin; i < end; ++i) {
    const CustomModel::TapeNode& n = tape[i];
    const double a = value[n.a], b = value[n.b];
    const bool ta = flags[n.a] & truth_flag, tb = flags[n.b] & truth_flag;
    bool da = true, db = true;
    if constexpr (lazy) da = flags[n.a] & defined_flag, db = flags[n.b] & defined_flag;
    double x = 0;
    bool defined = da, truth = true, partial = true;
    switch (n.op) {
      case Op::neg: x = 0.0 - a; break;
      case Op::add: x = a + b; defined = da && db; break;
      case Op::sub: x = a - b; defined = da && db; break;
      case Op::mul: x = a * b; defined = da && db; break;
      case Op::div: partial = b != 0; defined = da && db; x = b == 0 ? 0.0 : a / b; break;
      case Op::square: x = a * a; break;
      case Op::pow_int: {
        const double p = num::pow_int(a, static_cast<unsigned>(n.exponent < 0 ? -n.exponent : n.exponent));
        if (n.exponent >= 0) {
          x = p;
        } else {
          partial = p != 0;
          x = p == 0 ? 0.0 : 1.0 / p;
        }
        break;
      }
      case Op::sqrt: {
        const auto r = num::sqrt_checked(a);
        x = r.root;
        partial = certainly(r.defined);
        break;
      }
      case Op::abs: x = num::abs(a); break;
      case Op::exp: x = num::increasing(num::Increasing::exp, a); break;
      case Op::tanh: x = num::increasing(num::Increasing::tanh, a); break;
      case Op::floor: x = num::floor(a); break;
      case Op::log:
        partial = a > 0;
        x = a > 0 ? num::increasing(num::Increasing::log, a) : 0.0;
        break;
      case Op::min:
      case Op::max: {
        x = n.op == Op::min ? num::min(a, b) : num::max(a, b);
        defined = da && db;
        for (int k = n.extra_begin; k < n.extra_end; ++k) {
          const int arg = m.tape_args[static_cast<std::size_t>(k)];
          x = n.op == Op::min ? num::min(x, value[arg]) : num::max(x, value[arg]);
          if constexpr (lazy) defined = defined && (flags[arg] & defined_flag);
        }
        break;
      }
      case Op::if_then_else:
        x = ta ? b : value[n.c];
        if constexpr (lazy) defined = da && (ta ? db : (flags[n.c] & defined_flag) != 0);
        break;
      case Op::less: truth = a < b; defined = da && db; break;
      case Op::less_equal: truth = a <= b; defined = da && db; break;
      case Op::logical_and: truth = ta && tb; defined = da && (!ta || db); break;
      case Op::logical_or: truth = ta || tb; defined = da && (ta || db); break;
      case Op::logical_not: truth = !ta; break;
    }
    out[i] = x;
    if constexpr (lazy) {
      out_flags[i] = static_cast<std::uint8_t>((truth ? truth_flag : 0) | (defined && partial ? defined_flag : 0));
    } else {
      out_flags[i] = static_cast<std::uint8_t>((truth ? truth_flag : 0) | defined_flag);
      all_defined = all_defined && partial;
    }
  }
  return all_defined;
}

// Is a stretch, evaluated eagerly, defined? Its own partial operations
// and the invariant results it reads.
bool eager_defined(bool partials, const std::vector<int>& reads, const std::uint8_t* flags) {
  for (const int place : reads) partials = partials && (flags[place] & defined_flag);
  return partials;
}
}  // namespace

Update<double> update_double(const Params<double>& p, const State<double>& s, double e, double dawdle) {
  const CustomModel& m = *p.custom;
  thread_local std::vector<double> values, parameters;
  thread_local std::vector<std::uint8_t> flag_values;
  thread_local std::uint64_t last_serial = 0;
  const std::size_t size = static_cast<std::size_t>(m.tape_base) + m.tape.size();
  if (values.size() < size) values.resize(size), flag_values.resize(size);
  double* const value = values.data();
  std::uint8_t* const flags = flag_values.data();
  value[0] = s.v, value[1] = s.z, value[2] = s.v_leader, value[3] = e;
  if (m.source.input) value[m.names.size() - 1] = m.unit_input ? dawdle : p.input_lo + p.input_width * dawdle;
  // The parameters' slots, and what depends on them alone, only when they
  // or the model differ from the last call's on this thread.
  double* slot = value + state_slots;
  *slot++ = p.zeta, *slot++ = p.zeta_min, *slot++ = p.tau, *slot++ = p.tau_reaction, *slot++ = p.mu;
  *slot++ = p.alpha, *slot++ = p.beta, *slot++ = static_cast<double>(p.delta);
  *slot++ = p.tau_1, *slot++ = p.alpha_prime, *slot++ = p.sigma, *slot++ = p.jerk_max;
  for (const double x : p.own) *slot++ = x;
  const std::size_t parameter_count = static_cast<std::size_t>(slot - (value + state_slots));
  bool same = last_serial == m.serial && parameters.size() == parameter_count;
  for (std::size_t k = 0; same && k < parameter_count; ++k) same = parameters[k] == value[state_slots + k];
  if (!same) {
    parameters.assign(value + state_slots, slot);
    std::copy(m.tape_constants.begin(), m.tape_constants.end(), value + m.tape_base - m.tape_constants.size());
    std::fill(flags, flags + m.tape_base, static_cast<std::uint8_t>(truth_flag | defined_flag));
    run_tape<true>(m, value, flags, 0, m.tape_invariant_end);
    last_serial = m.serial;
  }
  const auto at = [&](int node) { return static_cast<std::size_t>(m.tape_place[static_cast<std::size_t>(node)]); };
  Update<double> u;
  if (m.domain_root >= 0) {
    const CustomModel::Stretch& d = m.tape_domain;
    bool defined = false;
    if (d.eager) {
      defined = eager_defined(run_tape<false>(m, value, flags, m.tape_invariant_end, m.tape_domain_end), d.reads, flags);
    } else {
      run_tape<true>(m, value, flags, m.tape_invariant_end, m.tape_domain_end);
      defined = flags[at(m.domain_root)] & defined_flag;
    }
    u.defined = Tri(defined && (flags[at(m.domain_root)] & truth_flag));
    if (!certainly(u.defined)) {
      u.issue = DomainIssue::formula_undefined;
      return u;
    }
  }
  // The update's stretch, then the phases' (whose definedness no one reads).
  if (m.tape_update.eager) {
    u.defined = Tri(eager_defined(run_tape<false>(m, value, flags, m.tape_domain_end, m.tape_update_end),
                                  m.tape_update.reads, flags));
  } else {
    run_tape<true>(m, value, flags, m.tape_domain_end, m.tape_update_end);
    u.defined = Tri(static_cast<bool>(flags[at(m.update_root)] & defined_flag));
  }
  run_tape<false>(m, value, flags, m.tape_update_end, m.tape.size());
  u.v_next = value[at(m.update_root)];
  if (!certainly(u.defined)) u.issue = DomainIssue::formula_undefined;
  if (m.phase_roots.empty()) {
    active_leaf_double(m, value, flags, m.update_root, u.phases);
  } else {
    PhaseClassifier c;
    for (std::size_t k = 0; k < m.phase_roots.size(); ++k)
      c.when(static_cast<Phase>(first_custom_phase_bit + k), Tri(static_cast<bool>(flags[at(m.phase_roots[k])] & truth_flag)));
    c.when(static_cast<Phase>(first_custom_phase_bit + m.phase_roots.size()), Tri(true));
    u.phases = c.result();
  }
  return u;
}

}  // namespace custom_detail

}  // namespace cfcert
