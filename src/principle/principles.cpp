#include "cfcert/principle/principles.hpp"

#include "cfcert/util/table.hpp"

namespace cfcert {

namespace {
using P = PrincipleId;
const std::vector<PrincipleInfo> table = {
    {P::comfort_jam_spacing, "comfort-jam-spacing", "z(t+e) >= zeta", "Eq. (CSS-principle)", 0},
    {P::minimum_jam_spacing, "minimum-jam-spacing", "z(t+e) >= zeta'", "Eq. (MSS-principle)", 0},
    {P::forward_travel, "forward-travel", "v(t+e) >= 0", "Eq. (FT-principle)", 1},
    {P::speed_limit, "speed-limit", "v(t+e) <= mu", "Eq. (SL-principle)", 1},
    {P::minimum_time_gap, "minimum-time-gap", "v(t+e) <= (z(t) - zeta) / tau", "Eq. (MTG-principle)", 1},
    {P::bounded_acceleration, "bounded-acceleration", "v(t+e) <= v(t) + e alpha (1 - v(t)/mu)",
     "Eq. (BC-principle-v)", 2},
    {P::bounded_deceleration, "bounded-deceleration", "v(t+e) >= v(t) - e beta", "Eq. (BC-principle-v)", 2},
};
}  // namespace

const std::vector<PrincipleInfo>& principle_table() { return table; }

const PrincipleInfo& principle_info(PrincipleId id) { return row_by_id(table, id, "principle_info"); }

const PrincipleInfo* find_principle(std::string_view name) { return find_row_by_name(table, name); }

}  // namespace cfcert
