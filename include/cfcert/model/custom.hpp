#pragma once
// A custom model: a car-following update written as a formula in the spec
// (docs/custom-models.md). Compiled once into formula trees, it runs on
// every number type the built-in models do, sym::Expr included, so every
// engine takes it unchanged.
//
// Formula names (slots, in this order): the state v, z, v_L, the step e;
// every parameter of the table (zeta, tau, mu, ...); the model's own
// parameters; its bounded input, if it declares one; its `let`
// definitions. Phase conditions may also read v_next, the update's value.
//
// Edge cases:
//  - the input ranges over [min, max]; the engines' dawdle variable d in
//    [0, 1] stands for the input min + d (max - min);
//  - a branch not named is numbered: the leaves of the update's outermost
//    min/max/if nest are branch-1, branch-2, ... (past max_custom_phases
//    they share the last number);
//  - named phases are tried in the order written; a state none of them
//    holds at is in "otherwise".
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cfcert/formula/evaluate.hpp"
#include "cfcert/formula/formula.hpp"
#include "cfcert/model/model_info.hpp"

namespace cfcert {

inline constexpr std::size_t max_custom_parameters = 32;
inline constexpr std::size_t max_custom_phases = 20;  // PhaseSet bits past the built-ins'
inline constexpr unsigned first_custom_phase_bit = phase_count;
static_assert(phase_count + max_custom_phases <= 32, "PhaseSet holds 32 bits");

struct CustomParameter {
  std::string name, unit, description;
  Rational default_value;
  std::optional<Rational> min, max;  // the valid range, both ends included
};

struct CustomInput {
  std::string name;
  Rational min, max;
};

// The definition as written.
struct CustomModelSource {
  std::string name, description;
  std::vector<CustomParameter> parameters;
  std::vector<formula::Definition> lets;
  std::string update;
  std::string defined_when;  // a condition on state and parameters; empty: everywhere
  std::optional<CustomInput> input;
  std::vector<std::pair<std::string, std::string>> phases;  // name, condition; in the order written
};

// A definition that cannot be compiled: where in the model's object (a
// JSON pointer relative to it, such as "/update" or "/let/a") and why;
// column > 0 when a formula's text is at fault (what() then has its caret).
class CustomModelError : public std::runtime_error {
 public:
  CustomModelError(std::string pointer, std::string expected, std::string found, std::size_t column = 0,
                   std::string caret = {})
      : std::runtime_error(expected), pointer_(std::move(pointer)), expected_(std::move(expected)),
        found_(std::move(found)), column_(column), caret_(std::move(caret)) {}
  const std::string& pointer() const { return pointer_; }
  const std::string& expected() const { return expected_; }
  const std::string& found() const { return found_; }
  std::size_t column() const { return column_; }
  const std::string& caret() const { return caret_; }  // the text and a caret under the column

 private:
  std::string pointer_, expected_, found_;
  std::size_t column_;
  std::string caret_;
};

struct CustomModel {
  CustomModel() = default;
  CustomModel(const CustomModel&) = delete;  // info points into it
  CustomModel& operator=(const CustomModel&) = delete;
  CustomModelSource source;
  std::vector<std::string> names;       // slots before the lets
  formula::ParsedDefinitions lets;      // dependencies first
  formula::Formula update;
  std::optional<formula::Formula> defined_when;
  std::vector<formula::Formula> phase_conditions;  // named phases, in order
  std::vector<std::string> phase_names;            // every phase bit's name, from first_custom_phase_bit
  // Everything in one node array, evaluated in one pass: defined_when's
  // nodes [0, domain_end), the lets' and the update's [domain_end,
  // update_end), the phase conditions' after. Names of lets (and v_next)
  // refer to their nodes (slot -1 - node).
  formula::Formula program;
  std::size_t domain_end = 0, update_end = 0;
  int domain_root = -1, update_root = -1;
  std::vector<int> phase_roots;
  std::vector<int> leaves;              // numbered branches: the update's leaf nodes (in program)
  // When the update's outer nest is min/max only (continuous): each leaf
  // and the conditions value[first] >= value[second] under which it is the
  // update's value (Update::cases); nodes of program.
  struct Case {
    int leaf;
    std::vector<std::pair<int, int>> when;
    // A condition sqrt(A) - K >= x among `when` (a Gipps-type safe speed
    // above the value): nodes of A, K and x. The case is then given twice,
    // where x + K >= 0 with the squared form (x + K)^2 <= A over 2 beta
    // (what a braking template's margin cancels against, as the built-in
    // Gipps model gives it), and where x + K <= 0.
    int root_argument = -1, root_offset = -1, below_root = -1;
  };
  std::vector<Case> cases;
  // The same program for double precision (simulation's hot loop): its
  // operations only, arguments inline (places in one value array: slots,
  // constants, then results), definedness and truth as flags.
  enum class TapeOp : std::uint8_t {
    neg, add, sub, mul, div, square, pow_int, sqrt, abs, exp, log, tanh, floor, min, max,
    if_then_else, less, less_equal, logical_and, logical_or, logical_not,
  };
  struct TapeNode {
    TapeOp op = TapeOp::neg;
    int a = 0, b = 0, c = 0;             // argument places
    int extra_begin = 0, extra_end = 0;  // min/max arguments past the second, in tape_args
    long exponent = 0;
  };
  std::vector<TapeNode> tape;
  std::vector<int> tape_args;
  std::vector<double> tape_constants;   // the number nodes, nearest doubles
  std::vector<int> tape_place;          // per program node: its place
  int tape_base = 0;                    // the first result's place
  // Operations [0, tape_invariant_end) read parameters and constants only;
  // then come the domain's, the update's and the phases' others.
  std::size_t tape_invariant_end = 0, tape_domain_end = 0, tape_update_end = 0;
  // A stretch without if/and/or whose root uses every operation is defined
  // where all its partial operations are and the invariant results it
  // reads (eager: no definedness per node).
  struct Stretch {
    bool eager = false;
    std::vector<int> reads;  // places of invariant operations read
  };
  Stretch tape_domain, tape_update;
  std::vector<int> leaf_index;          // per program node: its branch number, or -1
  bool unit_input = false;              // the input's range is [0, 1]: it is the dawdle variable itself
  std::uint64_t serial = 0;             // unique per compiled model (caches of lifted constants)
  std::string canonical;                // the definition as canonical JSON text (certificates)
  std::string hash;                     // SHA-256 of canonical, hex (set by the reader)
  ModelInfo info;                       // its row (name, title and equation point into source)
  std::string title;
};

// Parses every formula; throws CustomModelError.
std::shared_ptr<CustomModel> compile_custom_model(CustomModelSource source);

// The index of the model's own parameter `name` (in source.parameters and
// ParameterSet::own()), if it has one.
std::optional<std::size_t> own_parameter_index(const CustomModel& model, std::string_view name);

// Makes `model` the parameter set's, its own parameters at their defaults.
void use_custom_model(ParameterSet& parameters, std::shared_ptr<const CustomModel> model);

namespace custom_detail {
inline constexpr std::size_t state_slots = 4;  // v, z, v_L, e

// custom_update on doubles, through the model's tape.
Update<double> update_double(const Params<double>& p, const State<double>& s, double e, double dawdle);

// The leaves of the update's outermost min/max/if nest that may give its
// value at these node values, as phase bits.
template <class N>
void active_leaves(const CustomModel& m, const formula::NodeValues<N>& nv, int node, PhaseSet& out) {
  const formula::Node& n = m.program.nodes[static_cast<std::size_t>(node)];
  const auto value = [&](int k) -> const N& { return nv.value[static_cast<std::size_t>(n.args[static_cast<std::size_t>(k)])]; };
  if (n.op == formula::Op::if_then_else) {
    const Tri c = nv.truth[static_cast<std::size_t>(n.args[0])];
    if (!certainly_not(c)) active_leaves(m, nv, n.args[1], out);
    if (!certainly(c)) active_leaves(m, nv, n.args[2], out);
    return;
  }
  if (n.op == formula::Op::min || n.op == formula::Op::max) {
    const bool is_min = n.op == formula::Op::min;
    const int count = static_cast<int>(n.args.size());
    for (int i = 0; i < count; ++i) {
      // Argument i gives the value unless another certainly beats it (an
      // earlier one winning ties).
      bool beaten = false;
      for (int j = 0; j < count && !beaten; ++j) {
        if (j == i) continue;
        const Tri better = is_min ? (j < i ? Tri(value(j) <= value(i)) : Tri(value(j) < value(i)))
                                  : (j < i ? Tri(value(j) >= value(i)) : Tri(value(j) > value(i)));
        beaten = certainly(better);
      }
      if (!beaten) active_leaves(m, nv, n.args[static_cast<std::size_t>(i)], out);
    }
    return;
  }
  const auto it = std::find(m.leaves.begin(), m.leaves.end(), node);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - m.leaves.begin()), max_custom_phases - 1);
  out.add(static_cast<Phase>(first_custom_phase_bit + k));
}
}  // namespace custom_detail

// The custom model's update through the formula evaluator, on any number
// type. Buffers are kept per thread and number type: a step allocates
// nothing once they are large enough.
template <class N> Update<N> custom_update_evaluated(const Params<N>& p, const State<N>& s, const N& e, const N& dawdle) {
  const CustomModel& m = *p.custom;
  thread_local std::vector<N> slots;
  thread_local formula::NodeValues<N> nv;
  // The program's number nodes lifted into N once per model and thread
  // (not for sym::Expr, whose constants belong to the current Program).
  thread_local std::uint64_t lifted_for = 0;
  thread_local std::vector<N> constants;
  const std::vector<N>* lifted = nullptr;
  if constexpr (!std::is_same_v<N, sym::Expr>) {
    if (lifted_for != m.serial) {
      constants.assign(m.program.nodes.size(), N(0));
      for (std::size_t i = 0; i < m.program.nodes.size(); ++i)
        if (m.program.nodes[i].op == formula::Op::number) constants[i] = num::lift<N>(m.program.nodes[i].value);
      lifted_for = m.serial;
    }
    lifted = &constants;
  }
  slots.clear();
  for (const N* x : {&s.v, &s.z, &s.v_leader, &e}) slots.push_back(*x);
  for (const N* x : {&p.zeta, &p.zeta_min, &p.tau, &p.tau_reaction, &p.mu, &p.alpha, &p.beta}) slots.push_back(*x);
  slots.push_back(num::from_count<N>(static_cast<long>(p.delta)));
  for (const N* x : {&p.tau_1, &p.alpha_prime, &p.sigma, &p.jerk_max}) slots.push_back(*x);
  for (const N& x : p.own) slots.push_back(x);
  if (m.source.input) {
    slots.push_back(m.unit_input ? dawdle : p.input_lo + p.input_width * dawdle);
  }
  Update<N> u;
  try {
    if (m.domain_root >= 0) {
      formula::evaluate_into(m.program, slots, nv, 0, m.domain_end, lifted);
      u.defined = nv.truth[static_cast<std::size_t>(m.domain_root)] & nv.def[static_cast<std::size_t>(m.domain_root)];
      if (!certainly(u.defined)) u.issue = DomainIssue::formula_undefined;
      // Exact enclosures cannot hold the unbounded values past the domain's edge.
      if (certainly_not(u.defined) || (std::is_same_v<N, RationalInterval> && !certainly(u.defined))) return u;
    }
    formula::evaluate_into(m.program, slots, nv, m.domain_end, m.update_end, lifted);
  } catch (const std::domain_error&) {
    // An exact enclosure across a division by 0 or a log's 0: possibly
    // undefined, and no value.
    u.defined = u.defined & tri_unknown();
    u.issue = DomainIssue::formula_undefined;
    return u;
  }
  u.defined = u.defined & nv.def[static_cast<std::size_t>(m.update_root)];
  u.v_next = nv.value[static_cast<std::size_t>(m.update_root)];
  if (!certainly(u.defined)) u.issue = DomainIssue::formula_undefined;
  // Cases serve the certify engine (symbolic and enclosures), not simulation.
  if constexpr (!std::is_same_v<N, double> && !std::is_same_v<N, FastInterval>) {
    for (const auto& c : m.cases) {
      UpdateCase<N> uc{nv.value[static_cast<std::size_t>(c.leaf)], {}};
      for (const auto& [a, b] : c.when) uc.when.push_back({nv.value[static_cast<std::size_t>(a)], nv.value[static_cast<std::size_t>(b)]});
      if (c.root_argument < 0) {
        u.cases.push_back(std::move(uc));
        continue;
      }
      const N& arg = nv.value[static_cast<std::size_t>(c.root_argument)];
      const N shifted = nv.value[static_cast<std::size_t>(c.below_root)] + nv.value[static_cast<std::size_t>(c.root_offset)];
      UpdateCase<N> low = uc;
      uc.when.push_back({shifted, N(0)});
      uc.when.push_back({arg / (N(2) * p.beta), num::square(shifted) / (N(2) * p.beta)});
      low.when.push_back({N(0), shifted});
      u.cases.push_back(std::move(uc));
      u.cases.push_back(std::move(low));
    }
  }
  if constexpr (!std::is_same_v<N, sym::Expr>) {
    if (m.phase_roots.empty()) {
      custom_detail::active_leaves(m, nv, m.update_root, u.phases);
    } else {
      try {
        formula::evaluate_into(m.program, slots, nv, m.update_end, m.program.nodes.size(), lifted);
        PhaseClassifier c;
        for (std::size_t k = 0; k < m.phase_roots.size(); ++k)
          c.when(static_cast<Phase>(first_custom_phase_bit + k), nv.truth[static_cast<std::size_t>(m.phase_roots[k])]);
        c.when(static_cast<Phase>(first_custom_phase_bit + m.phase_roots.size()), Tri(true));
        u.phases = c.result();
      } catch (const std::domain_error&) {
        for (std::size_t k = 0; k <= m.phase_roots.size(); ++k) u.phases.add(static_cast<Phase>(first_custom_phase_bit + k));
      }
      u.defined = u.defined & Tri(true);
    }
  }
  return u;
}

// The custom model's update: dawdle in [0, 1] is its input's position in
// its range. Doubles run the model's tape (the same operations in the same
// order, so the same result bit for bit).
template <class N> Update<N> custom_update(const Params<N>& p, const State<N>& s, const N& e, const N& dawdle) {
  if constexpr (std::is_same_v<N, double>) {
    return custom_detail::update_double(p, s, e, dawdle);
  } else {
    return custom_update_evaluated(p, s, e, dawdle);
  }
}

}  // namespace cfcert
