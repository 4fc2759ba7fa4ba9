#pragma once
// The spec file: model, parameters, step, leader and simulation settings
// (docs/spec.md). Every number is read exactly.
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/simulate.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/model/models.hpp"

namespace cfcert {

// A closed range of rationals; a single value has lo == hi.
struct RationalRange {
  Rational lo, hi;
  bool is_value() const { return lo == hi; }
};

// A principle to certify, with its premises and options.
struct PrincipleSelection {
  PrincipleId id;
  std::vector<PrincipleId> premises;  // default: itself (if it has a premise form) and forward-travel
  PrincipleOptions options;
};

struct Spec {
  std::string source;       // file name, or "command line"
  std::string description;  // free text
  ModelId model = ModelId::newell;
  ParameterSet parameters;
  std::set<ParameterId> given;      // parameters the spec set
  // Parameters given as a range {"min", "max"} (docs/regions.md): their
  // value in `parameters` is the range's min; one-step certify proves for
  // every value in the range.
  std::map<ParameterId, RationalRange> parameter_ranges;
  // `cfcert region`: the width below which a ranging parameter's side is
  // not split (default: its range / 64).
  std::map<ParameterId, Rational> resolution;
  std::set<std::string> given_own;  // a custom model's own parameters the spec set
  std::string model_file;           // "model" named a model file (as written), else empty
  std::optional<RationalRange> dt;  // s
  LeaderScript leader;
  // Simulation settings (defaults from the settings table when absent).
  std::optional<Rational> v0, z0, duration, dawdle, stop_speed;
  // Certification settings (docs/spec.md).
  std::map<Var, RationalRange> domain;        // ranges the spec gave
  // Ends of v and z the spec left open ({"min": 7}: z reaches to
  // +infinity); their value in `domain` is unset, the window is
  // certify_domain()'s.
  Unbounded domain_unbounded;
  std::vector<PrincipleSelection> principles;  // empty: every principle, defaults
  CertifyBudget budget;
  // For-all-time settings (docs/all-time.md): with an initial set, certify
  // also answers for all time.
  std::optional<InitialSet> initial;
  std::optional<Rational> horizon;  // s of simulated time per trace
  // A grid invariant over a region (docs/grid.md): tried after the one-step
  // invariants when given.
  struct GridSetting {
    std::optional<Range> v, z;  // default: the domain's
    unsigned cells = 16;        // per side of the coarsest grid
    unsigned depth = 6;         // halvings
    std::uint64_t max_cells = 100000;
  };
  std::optional<GridSetting> grid;
  // The fundamental diagram the spec asks for (`cfcert diagram`, and what
  // `cfcert check --spec` requires of a diagram certificate): one steady
  // speed for every spacing in [zeta, z_max] (m).
  struct DiagramSetting {
    Rational z_max{200};
  };
  std::optional<DiagramSetting> diagram;
};

// The for-all-time options a spec sets (horizon, grid).
AllTimeOptions all_time_options(const Spec& spec);

// Settings that --set accepts besides parameters, one table (name, unit,
// range, meaning) that also feeds --help.
struct SettingInfo {
  const char* name;
  const char* unit;
  const char* default_text;
  const char* min_text;  // valid range [min, max], or (min, max] if min_open
  bool min_open;
  const char* max_text;
  const char* meaning;
};
const std::vector<SettingInfo>& setting_table();
// "(0, 100]"; empty for a setting that is not a number (leader).
std::string setting_range_text(const SettingInfo& info);

// Reads and validates a spec. Throws InputError (file, JSON path, what was
// expected) on unknown keys, wrong types, bad or out-of-range values.
Spec read_spec_file(const std::string& path);
Spec parse_spec(const ExactJson& doc);

// A spec with only a model and defaults (for --model NAME).
Spec default_spec(const std::string& model_name, const std::string& source = "command line");

// Applies one `name=value` assignment (a parameter or a setting). Throws
// InputError naming the assignment.
void apply_assignment(Spec& spec, const std::string& assignment);

// Checks the cross-parameter constraints (zeta_min <= zeta where both are
// used) and the leader script; throws InputError.
void validate_spec(const Spec& spec);

// The simulation described by a spec; throws InputError if dt is a range
// or the run would exceed the step limit.
SimulationSetup simulation_setup(const Spec& spec);

// The step of single-step commands (diagram, equilibria): the spec's dt,
// the largest of a range, or 1/1000 s without one.
Rational single_step(const Spec& spec);

// The principles to certify: the spec's selection, or every principle with
// its default premises.
std::vector<PrincipleSelection> selected_principles(const Spec& spec);
// Default premises of a principle: itself where it has a premise form, and
// forward travel.
std::vector<PrincipleId> default_premises(PrincipleId id);

// The domain of the free variables, spec ranges over the defaults:
// v in [0, mu], z in [0, zeta + mu tau + 2 B(mu)], the leader's speeds in
// [0, mu] (or the leader's speed, or [0, max_speed]), e = dt, dawdling in
// [0, 1].
Box certify_domain(const Spec& spec);

// One problem per selected principle. Throws InputError for a leader that
// certify cannot read.
std::vector<CertifyProblem> certify_problems(const Spec& spec);
// Throws InputError at the first ranging parameter: `what` (a command, or
// "for all time") needs one value per parameter.
void require_parameter_values(const Spec& spec, const std::string& what);

// Reads a principle name; throws InputError listing the names.
PrincipleId parse_principle_name(const std::string& source, const std::string& path, const std::string& name);

// The spec as read, with every number as exact text.
nlohmann::json spec_to_json(const Spec& spec);
// A custom model's object (docs/custom-models.md) at `pointer` of doc, its
// formulas compiled and its hash set; throws InputError.
std::shared_ptr<const CustomModel> read_custom_model(const ExactJson& doc, const nlohmann::json& node,
                                                     const std::string& pointer);
// A custom model in a certificate or a replay: model_definition,
// model_sha256 and model_parameters beside "model" (nothing for a
// built-in). Reading re-compiles the definition, checks its hash and the
// parameters' ranges, and sets them in ps; throws InputError.
void add_custom_model_fields(nlohmann::json& out, const ParameterSet& ps);
// A built-in model's name with a custom model's fields beside it: exit 2,
// naming the field (an InputError).
void refuse_definition_beside_builtin(const ExactJson& doc, const nlohmann::json& parent, const std::string& path);
void read_custom_model_fields(const ExactJson& doc, const nlohmann::json& parent, const std::string& path,
                              ParameterSet& ps);
// A custom model's object as a spec writes it (numbers as exact strings).
nlohmann::json custom_model_json(const CustomModel& model);

inline constexpr std::uint64_t max_simulation_steps = 1'000'000'000;

}  // namespace cfcert
