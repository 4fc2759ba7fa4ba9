#include "cfcert/principle/principles.hpp"

#include "cfcert/util/table.hpp"

namespace cfcert {

namespace {
using P = PrincipleId;
const std::vector<PrincipleInfo> table = {
    {P::comfort_jam_spacing, "comfort-jam-spacing", "z(t+e) >= zeta", "Eq. (CSS-principle)", 0,
     "z(t) >= zeta"},
    {P::minimum_jam_spacing, "minimum-jam-spacing", "z(t+e) >= zeta'", "Eq. (MSS-principle)", 0,
     "z(t) >= zeta'"},
    {P::forward_travel, "forward-travel", "v(t+e) >= 0", "Eq. (FT-principle)", 1, "v(t) >= 0"},
    {P::speed_limit, "speed-limit", "v(t+e) <= mu", "Eq. (SL-principle)", 1, "v(t) <= mu"},
    {P::minimum_time_gap, "minimum-time-gap", "v(t+e) <= (z(t) - zeta) / tau", "Eq. (MTG-principle)", 1,
     "v(t) <= (z(t) - zeta) / tau"},
    {P::bounded_acceleration, "bounded-acceleration", "v(t+e) <= v(t) + e alpha (1 - v(t)/mu)",
     "Eq. (BC-principle-v)", 2, nullptr},
    {P::bounded_deceleration, "bounded-deceleration", "v(t+e) >= v(t) - e beta", "Eq. (BC-principle-v)", 2,
     nullptr},
    {P::safe_stopping_distance, "safe-stopping-distance",
     "no braking while clearance > B(v); clearance >= B(v) is kept, where B(v) = v tau' + v^2/(2 beta) "
     "and clearance = z - zeta + v_L^2/(2 beta)",
     "Eq. (SSD-principle)", 2, "clearance(t) >= B(v(t))"},
    {P::bounded_jerk, "bounded-jerk", "|v(t+2e) - 2 v(t+e) + v(t)| <= e^2 j_max",
     "ISO 15622 (the paper's footnote to Section 2.2)", 3, nullptr},
    {P::maximum_speed, "maximum-speed", "v(t+e) = min of the selected upper bounds (mu, (z - zeta)/tau, "
     "v + e alpha (1 - v/mu))", "Eq. (MS-principle)", -1, nullptr},
    {P::well_defined, "well-defined", "the update is defined at every state of the domain",
     "Section 5 (Gipps below zeta)", -1, nullptr},
};

const std::vector<ParameterId> parameters = {
    ParameterId::zeta, ParameterId::zeta_min, ParameterId::tau,  ParameterId::tau_reaction,
    ParameterId::mu,   ParameterId::alpha,    ParameterId::beta, ParameterId::jerk_max};
}  // namespace

const std::vector<PrincipleInfo>& principle_table() { return table; }

const PrincipleInfo& principle_info(PrincipleId id) { return row_by_id(table, id, "principle_info"); }

const PrincipleInfo* find_principle(std::string_view name) { return find_row_by_name(table, name); }

const std::vector<ParameterId>& principle_parameters() { return parameters; }

}  // namespace cfcert
