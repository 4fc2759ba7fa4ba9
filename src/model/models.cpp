#include "cfcert/model/models.hpp"

#include "cfcert/util/table.hpp"

namespace cfcert {

namespace {
using P = ParameterId;
using Ph = Phase;
const std::vector<ModelInfo> table = {
    {ModelId::newell, "newell", "Newell's simplified car-following model", "Eq. (Newell-model), Section 3.1",
     {P::zeta, P::tau, P::mu},
     {Ph::equilibrium_cruising, Ph::equilibrium_acceleration, Ph::equilibrium_deceleration}, false},
    {ModelId::ba_newell, "ba-newell", "Newell with bounded acceleration (TWOPAS)",
     "Eq. (BA-Newell-v), Section 3.2", {P::zeta, P::tau, P::mu, P::alpha},
     {Ph::bounded_acceleration, Ph::equilibrium_cruising, Ph::equilibrium_acceleration,
      Ph::equilibrium_deceleration}, false},
    {ModelId::bda_newell, "bda-newell", "Newell with bounded acceleration and deceleration",
     "Eq. (BDA-Newell-v), Section 3.3", {P::zeta, P::tau, P::mu, P::alpha, P::beta},
     {Ph::bounded_acceleration, Ph::equilibrium_cruising, Ph::equilibrium_acceleration,
      Ph::equilibrium_deceleration, Ph::bounded_deceleration}, false},
    {ModelId::idm, "idm", "Intelligent Driver Model (Treiber 2000)", "Eq. (def:IDMa), Section 4",
     {P::zeta, P::zeta_min, P::tau, P::mu, P::alpha, P::beta, P::delta},
     {Ph::accelerating, Ph::cruising, Ph::decelerating}, false},
    {ModelId::idm_2013, "idm-2013", "IDM, book variant (Treiber & Kesting 2013, Sec. 11.3)",
     "Eq. (def:IDMa) with s* = zeta - zeta' + max(0, tau v + v (v - v_L) / (2 sqrt(alpha beta)))",
     {P::zeta, P::zeta_min, P::tau, P::mu, P::alpha, P::beta, P::delta},
     {Ph::accelerating, Ph::cruising, Ph::decelerating}, false},
    {ModelId::gipps_simplified, "gipps-simplified", "Simplified Gipps model (tau_1 = tau')",
     "Eq. (simplified-Gipps-model), Section 5", {P::zeta, P::tau_reaction, P::mu, P::alpha, P::beta},
     {Ph::bounded_acceleration, Ph::safe_stopping}, false},
    {ModelId::gipps, "gipps", "Gipps model (1981)", "Equation after (Gipps-SSD), Section 5",
     {P::zeta, P::tau_reaction, P::tau_1, P::mu, P::alpha_prime, P::beta},
     {Ph::bounded_acceleration, Ph::safe_stopping}, false},
    {ModelId::krauss, "krauss", "Krauss model (SUMO default), dawdling as a bounded disturbance",
     "SUMO's safe speed -tau beta + sqrt((tau beta)^2 + v_L^2 + 2 beta (z - zeta))",
     {P::zeta, P::tau, P::mu, P::alpha, P::beta, P::sigma},
     {Ph::bounded_acceleration, Ph::speed_limit, Ph::safe_speed}, true},
};
}  // namespace

const std::vector<ModelInfo>& model_table() { return table; }

const ModelInfo& model_info(ModelId id) { return row_by_id(table, id, "model_info"); }

const ModelInfo& model_info(ModelId id, const ParameterSet& parameters) {
  if (id != ModelId::custom) return model_info(id);
  if (!parameters.custom()) throw std::logic_error("model_info: a custom model without its definition");
  return parameters.custom()->info;
}

const ModelInfo* find_model(std::string_view name) { return find_row_by_name(table, name); }

std::string phase_name(unsigned bit, const ParameterSet& parameters) {
  if (bit < phase_count) return to_string(static_cast<Phase>(bit));
  const CustomModel* m = parameters.custom();
  const std::size_t k = bit - first_custom_phase_bit;
  if (!m || k >= m->phase_names.size()) return "?";
  return m->phase_names[k];
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::bounded_acceleration: return "bounded-acceleration";
    case Phase::equilibrium_cruising: return "equilibrium-cruising";
    case Phase::equilibrium_acceleration: return "equilibrium-acceleration";
    case Phase::equilibrium_deceleration: return "equilibrium-deceleration";
    case Phase::bounded_deceleration: return "bounded-deceleration";
    case Phase::accelerating: return "accelerating";
    case Phase::cruising: return "cruising";
    case Phase::decelerating: return "decelerating";
    case Phase::safe_stopping: return "safe-stopping";
    case Phase::speed_limit: return "speed-limit";
    case Phase::safe_speed: return "safe-speed";
  }
  return "?";
}

const char* to_string(DomainIssue d) {
  switch (d) {
    case DomainIssue::none: return "none";
    case DomainIssue::spacing_not_above_minimum: return "spacing at or below zeta_min (division by z - zeta_min)";
    case DomainIssue::negative_root_argument: return "negative argument of a square root";
    case DomainIssue::formula_undefined:
      return "the model's formula is undefined (a division by 0, a square root of a negative or a log of a number <= 0)";
  }
  return "?";
}

}  // namespace cfcert
