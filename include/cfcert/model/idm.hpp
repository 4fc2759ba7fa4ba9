#pragma once
// The Intelligent Driver Model (paper, Section 4), coupled with the
// symplectic scheme: v(t+e) = v(t) + e a(t).
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include <type_traits>

#include "cfcert/number/ops.hpp"

namespace cfcert::models {

// Desired dynamic gap s* - zeta', m. Treiber 2000 (the paper's Eq. def:IDMa):
//   tau v + v (v - v_L) / (2 sqrt(alpha beta));
// Treiber & Kesting 2013, Section 11.3 (idm-2013) clamps it at 0 from below.
template <class N>
N idm_dynamic_gap(const Params<N>& p, const State<N>& s, bool clamp_at_zero) {
  const N dynamic = p.tau * s.v + s.v * (s.v - s.v_leader) / (N(2) * p.sqrt_alpha_beta);
  return clamp_at_zero ? num::max(N(0), dynamic) : dynamic;
}

// a(t) = alpha (1 - (v/mu)^delta - (s*/(z - zeta'))^2) with
// s* = zeta - zeta' + dynamic gap. Eq. (def:IDMa). Undefined for z <= zeta'.
template <class N>
Update<N> idm_update(const Params<N>& p, const State<N>& s, const N& e, bool clamp_at_zero) {
  Update<N> u;
  const N gap = s.z - p.zeta_min;  // m
  u.defined = gap > N(0);
  if (!certainly(u.defined)) {
    u.issue = DomainIssue::spacing_not_above_minimum;
    // Where the gap may be 0, Interval still gives a value (dividing by an
    // interval containing 0 is unbounded, hence sound); RationalInterval
    // cannot represent an unbounded value, so it returns none.
    if (certainly_not(u.defined) || std::is_same_v<N, RationalInterval>) return u;
  }
  const N desired = p.zeta - p.zeta_min + idm_dynamic_gap(p, s, clamp_at_zero);
  const N a = p.alpha * (N(1) - num::pow_int(s.v / p.mu, p.delta) - num::square(desired / gap));
  u.v_next = s.v + e * a;
  u.phases = PhaseClassifier()
                 .when(Phase::accelerating, a > N(0))
                 .when(Phase::cruising, a == N(0))
                 .when(Phase::decelerating, a < N(0))
                 .result();
  return u;
}

template <class N> Update<N> idm(const Params<N>& p, const State<N>& s, const N& e) {
  return idm_update(p, s, e, false);
}
template <class N> Update<N> idm_2013(const Params<N>& p, const State<N>& s, const N& e) {
  return idm_update(p, s, e, true);
}

}  // namespace cfcert::models
