#pragma once
// The Gipps model and its simplified form (paper, Section 5).
#include "cfcert/model/newell.hpp"
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert::models {

// Safe-stopping speed -beta tau_1 + sqrt(arg), m/s, with the argument
// beta^2 tau_1^2 + 2 beta (z - zeta) + 2 beta (tau_1 - tau') v + v_L^2.
// Eq. (Gipps-SSD) solved for v(t+e); tau_1 = tau' gives the simplified form.
template <class N> N gipps_safe_argument(const Params<N>& p, const State<N>& s, const N& tau_1) {
  return num::square(p.beta * tau_1) + N(2) * p.beta * (s.z - p.zeta) +
         N(2) * p.beta * (tau_1 - p.tau_reaction) * s.v + num::square(s.v_leader);
}

template <class N>
num::CheckedRoot<N> gipps_safe_speed(const Params<N>& p, const State<N>& s, const N& tau_1) {
  auto r = num::sqrt_checked(gipps_safe_argument(p, s, tau_1));
  r.root = r.root - p.beta * tau_1;
  return r;
}

// v(t+e) = min(accel, safe), safe = sqrt(arg) - beta tau_1, by branch. Where
// accel is the value and accel + beta tau_1 >= 0, squaring accel + beta
// tau_1 <= sqrt(arg) gives the polynomial form (accel + beta tau_1)^2 <= arg,
// stated over 2 beta: a clearance template's margin at t+e less it
// expands exactly (docs/all-time.md, "entered after one step").
template <class N>
std::vector<UpdateCase<N>> gipps_cases(const Params<N>& p, const State<N>& s, const N& accel, const N& tau_1) {
  const N arg = gipps_safe_argument(p, s, tau_1);
  const N bt = p.beta * tau_1;
  const N safe = num::sqrt_checked(arg).root - bt;
  const N shifted = accel + bt;
  return {{accel, {{safe, accel}, {shifted, N(0)}, {arg / (N(2) * p.beta), num::square(shifted) / (N(2) * p.beta)}}},
          {accel, {{safe, accel}, {N(0), shifted}}},
          {safe, {{accel, safe}}}};
}

template <class N>
Update<N> gipps_combine(const N& accel, const num::CheckedRoot<N>& safe) {
  Update<N> u;
  u.v_next = accel;  // meaningless where undefined, but set
  u.defined = safe.defined;
  if (!certainly(u.defined)) u.issue = DomainIssue::negative_root_argument;
  if (certainly_not(u.defined)) return u;
  u.v_next = num::min(accel, safe.root);
  u.phases = PhaseClassifier()
                 .when(Phase::bounded_acceleration, accel <= safe.root)
                 .when(Phase::safe_stopping, Tri(true))
                 .result();
  return u;
}

// Simplified Gipps: v(t+e) = min(v + e alpha (1 - v/mu),
//   -beta tau' + sqrt(beta^2 tau'^2 + 2 beta (z - zeta) + v_L^2)).
// Eq. (simplified-Gipps-model). Undefined where the root's argument is negative.
template <class N>
Update<N> gipps_simplified(const Params<N>& p, const State<N>& s, const N& e) {
  const N accel = twopas_speed(p, s, e);
  Update<N> u = gipps_combine(accel, gipps_safe_speed(p, s, p.tau_reaction));
  if (!certainly_not(u.defined)) u.cases = gipps_cases(p, s, accel, p.tau_reaction);
  return u;
}

// Original Gipps (1981): v(t+e) = min(v + 2.5 alpha' e (1 - v/mu) sqrt(0.025 + v/mu),
//   safe-stopping speed with tau_1). The paper's equation following (Gipps-SSD).
// Undefined where either square root's argument is negative.
template <class N> Update<N> gipps(const Params<N>& p, const State<N>& s, const N& e) {
  // 2.5 and 0.025, exactly (lifted per call: a symbolic N has no static values).
  const N two_and_half = num::lift<N>(Rational(5, 2)), offset = num::lift<N>(Rational(1, 40));
  const auto accel_root = num::sqrt_checked(offset + s.v / p.mu);
  if (certainly_not(accel_root.defined)) {
    Update<N> u;
    u.v_next = s.v;  // meaningless where undefined, but set
    u.defined = Tri(false);
    u.issue = DomainIssue::negative_root_argument;
    return u;
  }
  const N accel = s.v + two_and_half * p.alpha_prime * e *
                            (N(1) - s.v / p.mu) * accel_root.root;
  Update<N> u = gipps_combine(accel, gipps_safe_speed(p, s, p.tau_1));
  if (!certainly_not(u.defined)) u.cases = gipps_cases(p, s, accel, p.tau_1);
  if (!certainly(accel_root.defined)) {
    u.defined = u.defined & accel_root.defined;
    u.issue = DomainIssue::negative_root_argument;
  }
  return u;
}

}  // namespace cfcert::models
