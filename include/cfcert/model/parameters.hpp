#pragma once
// The one table of model parameters: name (the paper's symbol), unit,
// default and valid range. It feeds validation, --help and `cfcert models`.
#include <array>
#include <memory>
#include <optional>
#include <utility>
#include <vector>
#include <string>
#include <string_view>

#include "cfcert/number/ops.hpp"
#include "cfcert/number/rational.hpp"

namespace cfcert {

enum class ParameterId {
  zeta,          // comfort jam spacing, m
  zeta_min,      // minimum jam spacing zeta', m
  tau,           // minimum time gap, s
  tau_reaction,  // reaction time for safe stopping tau', s
  mu,            // speed limit, m/s
  alpha,         // comfort acceleration bound, m/s^2
  beta,          // comfort deceleration bound, m/s^2
  delta,         // IDM acceleration exponent (integer)
  tau_1,         // Gipps's tau_1, s
  alpha_prime,   // Gipps's maximum acceleration alpha', m/s^2
  sigma,         // Krauss's dawdling factor
  jerk_max,      // jerk bound of the bounded-jerk principle, m/s^3
};
inline constexpr std::size_t parameter_count = 12;

struct ParameterInfo {
  ParameterId id;
  const char* name;         // spec and --set name
  const char* symbol;       // the paper's symbol
  const char* unit;         // "m", "m/s", "s", "m/s^2" or "1"
  const char* default_text; // exact decimal or fraction
  const char* min_text;     // lower end of the valid range
  bool min_inclusive;
  const char* max_text;     // upper end of the valid range
  bool max_inclusive;
  bool integer;             // must be an integer (delta)
  const char* description;
};

const std::array<ParameterInfo, parameter_count>& parameter_table();
const ParameterInfo& parameter_info(ParameterId id);
const ParameterInfo* find_parameter(std::string_view name);

// "(0, 20]", "[1, 16] (integer)".
std::string range_text(const ParameterInfo& info);
// nullopt if value is valid, else what was expected ("a value in (0, 20]").
std::optional<std::string> check_parameter(const ParameterInfo& info, const Rational& value);

struct CustomModel;  // model/custom.hpp
// A custom model's bounded input range [min, max] (the dawdle variable in
// [0, 1] maps onto it).
std::pair<Rational, Rational> custom_input_range(const CustomModel& model);

// A full parameter set as exact rationals; with a custom model (a formula
// in the spec), also the model and the values of its own parameters.
class ParameterSet {
 public:
  ParameterSet();  // the defaults of the table
  const Rational& operator[](ParameterId id) const { return values_[index(id)]; }
  void set(ParameterId id, const Rational& value) { values_[index(id)] = value; }

  const CustomModel* custom() const { return custom_.get(); }
  const std::shared_ptr<const CustomModel>& custom_shared() const { return custom_; }
  // Sets the model and its own parameters to their defaults.
  void set_custom(std::shared_ptr<const CustomModel> model, std::vector<Rational> defaults) {
    custom_ = std::move(model);
    own_ = std::move(defaults);
  }
  const std::vector<Rational>& own() const { return own_; }
  void set_own(std::size_t i, const Rational& value) { own_.at(i) = value; }

 private:
  static std::size_t index(ParameterId id) { return static_cast<std::size_t>(id); }
  std::array<Rational, parameter_count> values_;
  std::shared_ptr<const CustomModel> custom_;
  std::vector<Rational> own_;
};

// The parameters lifted into a number type, with derived constants.
template <class N> struct Params {
  N zeta, zeta_min, tau, tau_reaction, mu, alpha, beta, tau_1, alpha_prime, sigma, jerk_max;
  unsigned delta = 4;
  N sqrt_alpha_beta;  // sqrt(alpha beta), m/s^2 (IDM)
  // A custom model: its definition, its own parameters, its input's range.
  const CustomModel* custom = nullptr;
  std::vector<N> own;
  N input_lo{}, input_width{};
};

// One parameter of a lifted set (delta, an integer exponent, has no lifted
// value and cannot be set here); the derived sqrt(alpha beta) is then
// recomputed by refresh_derived.
template <class N> bool set_parameter(Params<N>& p, ParameterId id, const N& value) {
  switch (id) {
    case ParameterId::zeta: p.zeta = value; return true;
    case ParameterId::zeta_min: p.zeta_min = value; return true;
    case ParameterId::tau: p.tau = value; return true;
    case ParameterId::tau_reaction: p.tau_reaction = value; return true;
    case ParameterId::mu: p.mu = value; return true;
    case ParameterId::alpha: p.alpha = value; return true;
    case ParameterId::beta: p.beta = value; return true;
    case ParameterId::tau_1: p.tau_1 = value; return true;
    case ParameterId::alpha_prime: p.alpha_prime = value; return true;
    case ParameterId::sigma: p.sigma = value; return true;
    case ParameterId::jerk_max: p.jerk_max = value; return true;
    case ParameterId::delta: return false;
  }
  return false;
}
// alpha, beta > 0 by validation (over their ranges too), so the root is defined.
template <class N> void refresh_derived(Params<N>& p) { p.sqrt_alpha_beta = num::sqrt_checked(p.alpha * p.beta).root; }

template <class N> Params<N> lift_params(const ParameterSet& set) {
  using P = ParameterId;
  Params<N> p;
  p.zeta = num::lift<N>(set[P::zeta]);
  p.zeta_min = num::lift<N>(set[P::zeta_min]);
  p.tau = num::lift<N>(set[P::tau]);
  p.tau_reaction = num::lift<N>(set[P::tau_reaction]);
  p.mu = num::lift<N>(set[P::mu]);
  p.alpha = num::lift<N>(set[P::alpha]);
  p.beta = num::lift<N>(set[P::beta]);
  p.tau_1 = num::lift<N>(set[P::tau_1]);
  p.alpha_prime = num::lift<N>(set[P::alpha_prime]);
  p.sigma = num::lift<N>(set[P::sigma]);
  p.jerk_max = num::lift<N>(set[P::jerk_max]);
  p.delta = static_cast<unsigned>(floor_to_long(set[P::delta]));
  // alpha, beta > 0 by validation, so the root is defined.
  p.sqrt_alpha_beta = num::sqrt_checked(num::lift<N>(set[P::alpha] * set[P::beta])).root;
  if (const CustomModel* m = set.custom()) {
    p.custom = m;
    for (const Rational& q : set.own()) p.own.push_back(num::lift<N>(q));
    const auto [lo, hi] = custom_input_range(*m);
    p.input_lo = num::lift<N>(lo);
    p.input_width = num::lift<N>(hi - lo);
  }
  return p;
}

}  // namespace cfcert
