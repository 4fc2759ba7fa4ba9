#include "cfcert/model/builtin_formulas.hpp"

namespace cfcert {

namespace {
// The files specs/models/NAME.json hold the same text (tests/cli_test.sh).
const std::pair<ModelId, const char*> formulas[] = {
    {ModelId::newell, R"json({
  "name": "newell-formula",
  "description": "Newell's simplified model as a formula: v(t+e) = min(mu, (z - zeta) / tau)",
  "update": "min(mu, (z - zeta) / tau)"
}
)json"},
    {ModelId::ba_newell, R"json({
  "name": "ba-newell-formula",
  "description": "BA-Newell as a formula: the TWOPAS bound, the speed limit, the time gap",
  "update": "min(v + e * alpha * (1 - v / mu), mu, (z - zeta) / tau)",
  "phases": {
    "bounded-acceleration": "v + e * alpha * (1 - v / mu) <= min(mu, (z - zeta) / tau)",
    "equilibrium-cruising": "v <= min(mu, (z - zeta) / tau) and v >= min(mu, (z - zeta) / tau)",
    "equilibrium-acceleration": "v < min(mu, (z - zeta) / tau)",
    "equilibrium-deceleration": "v > min(mu, (z - zeta) / tau)"
  }
}
)json"},
    {ModelId::bda_newell, R"json({
  "name": "bda-newell-formula",
  "description": "BDA-Newell as a formula: BA-Newell bounded below by v - e beta",
  "let": {"v_star": "min(mu, (z - zeta) / tau)", "accel": "v + e * alpha * (1 - v / mu)"},
  "update": "max(v - e * beta, min(v + e * alpha * (1 - v / mu), mu, (z - zeta) / tau))",
  "phases": {
    "bounded-deceleration": "v - e * beta >= min(accel, v_star)",
    "bounded-acceleration": "accel <= v_star",
    "equilibrium-cruising": "v <= v_star and v >= v_star",
    "equilibrium-acceleration": "v < v_star",
    "equilibrium-deceleration": "v > v_star"
  }
}
)json"},
    {ModelId::idm, R"json({
  "name": "idm-formula",
  "description": "The IDM as a formula (delta = 4 written as the power ^4); undefined at z <= zeta_min as the built-in",
  "let": {
    "desired": "zeta - zeta_min + tau * v + v * (v - v_L) / (2 * sqrt(alpha * beta))",
    "a": "alpha * (1 - (v / mu)^4 - (desired / (z - zeta_min))^2)"
  },
  "defined_when": "z > zeta_min",
  "update": "v + e * a",
  "phases": {"accelerating": "a > 0", "cruising": "a >= 0", "decelerating": "a < 0"}
}
)json"},
    {ModelId::idm_2013, R"json({
  "name": "idm-2013-formula",
  "description": "The IDM book variant as a formula: the dynamic gap clamped at 0 (delta = 4 written as ^4)",
  "let": {
    "desired": "zeta - zeta_min + max(0, tau * v + v * (v - v_L) / (2 * sqrt(alpha * beta)))",
    "a": "alpha * (1 - (v / mu)^4 - (desired / (z - zeta_min))^2)"
  },
  "defined_when": "z > zeta_min",
  "update": "v + e * a",
  "phases": {"accelerating": "a > 0", "cruising": "a >= 0", "decelerating": "a < 0"}
}
)json"},
    {ModelId::gipps_simplified, R"json({
  "name": "gipps-simplified-formula",
  "description": "The simplified Gipps model as a formula: the TWOPAS bound and the safe-stopping speed (tau_1 = tau')",
  "let": {
    "accel": "v + e * alpha * (1 - v / mu)",
    "safe": "sqrt((beta * tau_reaction)^2 + 2 * beta * (z - zeta) + 2 * beta * (tau_reaction - tau_reaction) * v + v_L^2) - beta * tau_reaction"
  },
  "update": "min(accel, safe)",
  "phases": {"bounded-acceleration": "accel <= safe"}
}
)json"},
    {ModelId::gipps, R"json({
  "name": "gipps-formula",
  "description": "Gipps's model (1981) as a formula",
  "let": {
    "accel": "v + 2.5 * alpha_prime * e * (1 - v / mu) * sqrt(0.025 + v / mu)",
    "safe": "sqrt((beta * tau_1)^2 + 2 * beta * (z - zeta) + 2 * beta * (tau_1 - tau_reaction) * v + v_L^2) - beta * tau_1"
  },
  "update": "min(accel, safe)",
  "phases": {"bounded-acceleration": "accel <= safe"}
}
)json"},
    {ModelId::krauss, R"json({
  "name": "krauss-formula",
  "description": "The Krauss model as a formula, its dawdling eta a bounded input",
  "let": {
    "safe": "sqrt((tau * beta)^2 + v_L^2 + 2 * beta * (z - zeta)) - tau * beta",
    "accel": "v + alpha * e"
  },
  "inputs": {"eta": {"min": 0, "max": 1}},
  "update": "max(0, min(min(accel, mu), safe) - eta * sigma * alpha * e)",
  "phases": {"bounded-acceleration": "accel <= mu and accel <= safe", "speed-limit": "mu <= safe"}
}
)json"},
};
}  // namespace

const char* builtin_formula(ModelId id) {
  for (const auto& [model, text] : formulas)
    if (model == id) return text;
  return nullptr;
}

}  // namespace cfcert
