#pragma once
// The one table of model parameters: name (the paper's symbol), unit,
// default and valid range. It feeds validation, --help and `cfcert models`.
#include <array>
#include <optional>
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

// A full parameter set as exact rationals.
class ParameterSet {
 public:
  ParameterSet();  // the defaults of the table
  const Rational& operator[](ParameterId id) const { return values_[index(id)]; }
  void set(ParameterId id, const Rational& value) { values_[index(id)] = value; }

 private:
  static std::size_t index(ParameterId id) { return static_cast<std::size_t>(id); }
  std::array<Rational, parameter_count> values_;
};

// The parameters lifted into a number type, with derived constants.
template <class N> struct Params {
  N zeta, zeta_min, tau, tau_reaction, mu, alpha, beta, tau_1, alpha_prime, sigma, jerk_max;
  unsigned delta = 4;
  N sqrt_alpha_beta;  // sqrt(alpha beta), m/s^2 (IDM)
};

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
  return p;
}

}  // namespace cfcert
