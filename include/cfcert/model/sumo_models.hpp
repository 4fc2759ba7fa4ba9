#pragma once
// SUMO's car-following models as SUMO 1.15 runs them (docs/sumo.md), written
// as custom models (docs/custom-models.md) so that every engine, the
// certificate and the checker treat them as any formula: nothing here is
// trusted beyond the text it returns.
#include <string>
#include <string_view>
#include <utility>

#include "cfcert/number/rational.hpp"
#include <vector>

namespace cfcert {

// The most IDM sub-steps a sumo-idm formula carries (at SUMO's default
// stepping 0.25 s, steps up to 1.125 s); beyond, the formula is undefined.
inline constexpr int sumo_idm_max_substeps = 4;

// SUMO's sub-step count for a step e and a stepping, computed as SUMO does
// in doubles (0.3 / 0.2 + 0.5 is 1.9999999999999998 there: one sub-step).
long sumo_idm_substeps(const Rational& e, const Rational& stepping);

// The definition's JSON text of a SUMO model, or nullptr for another name.
const char* sumo_model_text(std::string_view name);

// The SUMO models' names, in the order `cfcert models` lists them.
const std::vector<std::string>& sumo_model_names();

// Values of the parameter table a SUMO model takes by default (SUMO's own
// defaults for a passenger car, where they differ from the paper's), as
// (parameter name, exact decimal).
const std::vector<std::pair<std::string, std::string>>& sumo_table_defaults(std::string_view name);

}  // namespace cfcert
