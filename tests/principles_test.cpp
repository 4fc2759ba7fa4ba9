#include <doctest/doctest.h>

#include "cfcert/model/models.hpp"
#include "cfcert/principle/principles.hpp"

using namespace cfcert;

namespace {
template <class N> Transition<N> step(ModelId m, const Params<N>& p, const State<N>& s, const N& e) {
  const Update<N> u = evaluate(m, p, s, e, N(0));
  return Transition<N>{s, e, u.v_next, N(0)};
}
}  // namespace

TEST_CASE("the catalogue lists each principle once, by order, objectives last") {
  int last_order = 0;
  bool objectives = false;
  for (const auto& p : principle_table()) {
    CHECK(find_principle(p.name) == &p);
    CHECK(&principle_info(p.id) == &p);
    if (p.order < 0) objectives = true;
    else CHECK((!objectives && p.order >= last_order));
    last_order = p.order;
  }
}

TEST_CASE_TEMPLATE("one-step verdicts at points: BDA-Newell collides, BA-Newell brakes without bound, IDM reverses", N, double,
                   Interval, RationalInterval) {
  const Params<N> p = lift_params<N>(ParameterSet());
  // At (30, 60): v* = min(30, 33.1) = 30, so v(t+1) = 30 and z(t+1) = 30 >= zeta.
  auto t = step(ModelId::bda_newell, p, State<N>{N(30), N(60), N(0)}, N(1));
  CHECK(certainly(holds(PrincipleId::comfort_jam_spacing, p, t)));
  CHECK(certainly(holds(PrincipleId::minimum_time_gap, p, t)));
  // At (30, 20): v* = 8.125, but v(t+1) = 30 - 1.67 = 28.33: z(t+1) = -8.33 < zeta'.
  t = step(ModelId::bda_newell, p, State<N>{N(30), N(20), N(0)}, N(1));
  CHECK(certainly_not(holds(PrincipleId::comfort_jam_spacing, p, t)));
  CHECK(certainly_not(holds(PrincipleId::minimum_jam_spacing, p, t)));
  CHECK(certainly_not(holds(PrincipleId::minimum_time_gap, p, t)));
  // v(t+1) is the deceleration bound itself: exactly on it, so Interval
  // (which cannot see that both sides are the same number) says unknown.
  if constexpr (std::is_same_v<N, Interval>)
    CHECK(possibly(holds(PrincipleId::bounded_deceleration, p, t)));
  else
    CHECK(certainly(holds(PrincipleId::bounded_deceleration, p, t)));
  // BA-Newell brakes without bound at the same state.
  t = step(ModelId::ba_newell, p, State<N>{N(30), N(20), N(0)}, N(1));
  CHECK(certainly_not(holds(PrincipleId::bounded_deceleration, p, t)));
  CHECK(certainly(holds(PrincipleId::comfort_jam_spacing, p, t)));
  // IDM at rest between zeta' and zeta plans a negative speed.
  t = step(ModelId::idm, p, State<N>{N(0), N(6), N(0)}, N(1));
  CHECK(certainly_not(holds(PrincipleId::forward_travel, p, t)));
}

TEST_CASE("on an interval box a principle may be unknown") {
  const Params<Interval> p = lift_params<Interval>(ParameterSet());
  // Newell with e > tau overshoots: from z in [7, 20], e = 3.2 s, z(t+e) = z - 2 (z - 7) = 14 - z.
  const auto t = step(ModelId::newell, p, State<Interval>{Interval(0), Interval(7, 20), Interval(0)}, Interval(3.2));
  CHECK(!holds(PrincipleId::comfort_jam_spacing, p, t).is_certain());
  CHECK(certainly(state_satisfies(PrincipleId::comfort_jam_spacing, p, t.now)));
  CHECK(!state_satisfies(PrincipleId::comfort_jam_spacing, p, State<Interval>{Interval(0), Interval(6, 8), Interval(0)})
             .is_certain());
}
