#include "cfcert/model/parameters.hpp"

#include <stdexcept>

#include "cfcert/util/table.hpp"

namespace cfcert {

namespace {
using P = ParameterId;
// Defaults: the paper's Section 2 (Treiber 2000 Table 1, ISO 15622); Gipps's
// original tau_1 = 2/3 s; Krauss's sigma = 0.5 (SUMO's default); the jerk
// bound 2.5 m/s^3 is ISO 15622's figure for ACC above 20 m/s.
const std::array<ParameterInfo, parameter_count> table = {{
    {P::zeta, "zeta", "zeta", "m", "7", "0", false, "1000", true, false,
     "comfort jam spacing"},
    {P::zeta_min, "zeta_min", "zeta'", "m", "5", "0", false, "1000", true, false,
     "minimum jam spacing (zeta_min <= zeta)"},
    {P::tau, "tau", "tau", "s", "1.6", "0", false, "100", true, false, "minimum time gap"},
    {P::tau_reaction, "tau_reaction", "tau'", "s", "1", "0", false, "100", true, false,
     "reaction time for safe stopping"},
    {P::mu, "mu", "mu", "m/s", "30", "0", false, "1000", true, false, "speed limit"},
    {P::alpha, "alpha", "alpha", "m/s^2", "0.73", "0", false, "100", true, false,
     "comfort acceleration bound"},
    {P::beta, "beta", "beta", "m/s^2", "1.67", "0", false, "100", true, false,
     "comfort deceleration bound"},
    {P::delta, "delta", "delta", "1", "4", "1", true, "16", true, true,
     "IDM acceleration exponent"},
    {P::tau_1, "tau_1", "tau_1", "s", "2/3", "0", false, "100", true, false,
     "Gipps's planning time tau_1"},
    {P::alpha_prime, "alpha_prime", "alpha'", "m/s^2", "0.73", "0", false, "100", true, false,
     "Gipps's maximum acceleration"},
    {P::sigma, "sigma", "sigma", "1", "0.5", "0", true, "1", true, false,
     "Krauss's dawdling factor"},
    {P::jerk_max, "jerk_max", "j_max", "m/s^3", "2.5", "0", false, "1000", true, false,
     "jerk bound of the bounded-jerk principle (ISO 15622)"},
}};

Rational constant(const char* text) {
  auto q = parse_rational(text);
  if (!q) throw std::logic_error(std::string("bad constant in parameter table: ") + text);
  return *q;
}
}  // namespace

const std::array<ParameterInfo, parameter_count>& parameter_table() { return table; }

const ParameterInfo& parameter_info(ParameterId id) {
  return table[static_cast<std::size_t>(id)];
}

const ParameterInfo* find_parameter(std::string_view name) { return find_row_by_name(table, name); }

std::string range_text(const ParameterInfo& info) {
  std::string s = std::string(info.min_inclusive ? "[" : "(") + info.min_text + ", " +
                  info.max_text + (info.max_inclusive ? "]" : ")");
  if (info.integer) s += " (integer)";
  return s;
}

std::optional<std::string> check_parameter(const ParameterInfo& info, const Rational& value) {
  const Rational lo = constant(info.min_text), hi = constant(info.max_text);
  const bool above = info.min_inclusive ? !(value < lo) : lo < value;
  const bool below = info.max_inclusive ? !(hi < value) : value < hi;
  const bool integral = !info.integer || value.denominator() == 1;
  if (above && below && integral) return std::nullopt;
  return std::string(info.integer ? "an integer" : "a number") + " in " + range_text(info) +
         " " + info.unit;
}

ParameterSet::ParameterSet() {
  for (const auto& info : table) values_[index(info.id)] = constant(info.default_text);
}

}  // namespace cfcert
