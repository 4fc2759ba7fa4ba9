#pragma once
// Krauss's model as SUMO's default car-following model.
//   v_safe = -tau beta + sqrt((tau beta)^2 + v_L^2 + 2 beta (z - zeta)),
//   v_des  = min(v + alpha e, mu, v_safe),
//   v(t+e) = max(0, v_des - eta sigma alpha e),
// where the dawdling eta in [0, 1] is a bounded disturbance (SUMO draws it
// at random; here the caller chooses it, so a verifier can range over it).
// Undefined where the root's argument is negative.
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert::models {

template <class N>
Update<N> krauss(const Params<N>& p, const State<N>& s, const N& e, const N& dawdle) {
  Update<N> u;
  const N tb = p.tau * p.beta;
  const auto root = num::sqrt_checked(num::square(tb) + num::square(s.v_leader) +
                                      N(2) * p.beta * (s.z - p.zeta));
  u.defined = root.defined;
  if (!certainly(u.defined)) u.issue = DomainIssue::negative_root_argument;
  if (certainly_not(u.defined)) return u;
  const N safe = root.root - tb;
  const N accel = s.v + p.alpha * e;
  const N desired = num::min(num::min(accel, p.mu), safe);
  u.v_next = num::max(N(0), desired - dawdle * p.sigma * p.alpha * e);
  u.phases = PhaseClassifier()
                 .when(Phase::bounded_acceleration, Tri(accel <= p.mu) & Tri(accel <= safe))
                 .when(Phase::speed_limit, p.mu <= safe)
                 .when(Phase::safe_speed, Tri(true))
                 .result();
  return u;
}

}  // namespace cfcert::models
