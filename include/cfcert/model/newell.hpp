#pragma once
// Newell's simplified model and its bounded extensions (paper, Section 3).
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert::models {

// Equilibrium speed v*(t) = min(mu, (z - zeta) / tau), m/s. Eq. (def:equilibriumspeed).
template <class N> N equilibrium_speed(const Params<N>& p, const State<N>& s) {
  return num::min(p.mu, (s.z - p.zeta) / p.tau);
}

// TWOPAS speed bound v + e alpha (1 - v/mu), m/s. Eq. (BC-principle-v).
template <class N> N twopas_speed(const Params<N>& p, const State<N>& s, const N& e) {
  return s.v + e * p.alpha * (N(1) - s.v / p.mu);
}

// Which of the paper's phases is active, given the candidate speeds.
template <class N>
PhaseSet newell_phases(const State<N>& s, const N& v_star, const N* accel, const N* decel) {
  PhaseClassifier c;
  if (decel) {
    const N capped = accel ? num::min(*accel, v_star) : v_star;
    c.when(Phase::bounded_deceleration, *decel >= capped);
  }
  if (accel) c.when(Phase::bounded_acceleration, *accel <= v_star);
  c.when(Phase::equilibrium_cruising, s.v == v_star)
      .when(Phase::equilibrium_acceleration, s.v < v_star)
      .when(Phase::equilibrium_deceleration, s.v > v_star);
  return c.result();
}

// The branches of max(decel, min(accel, mu, (z - zeta)/tau)) (a null accel
// or decel is absent), each with the conditions under which it is the value.
template <class N>
std::vector<UpdateCase<N>> newell_cases(const Params<N>& p, const State<N>& s, const N* accel, const N* decel) {
  const N gap = (s.z - p.zeta) / p.tau;
  std::vector<N> low = {p.mu, gap};  // the min's arguments
  if (accel) low.insert(low.begin(), *accel);
  std::vector<UpdateCase<N>> out;
  for (std::size_t i = 0; i < low.size(); ++i) {
    UpdateCase<N> c{low[i], {}};
    for (std::size_t j = 0; j < low.size(); ++j)
      if (j != i) c.when.push_back({low[j], low[i]});
    if (decel) c.when.push_back({low[i], *decel});
    out.push_back(std::move(c));
  }
  if (decel) {
    const N v_star = num::min(p.mu, gap);
    out.push_back({*decel, {{*decel, accel ? num::min(*accel, v_star) : v_star}}});
  }
  return out;
}

// Newell: v(t+e) = v*(t). Eq. (Newell-model).
template <class N> Update<N> newell(const Params<N>& p, const State<N>& s, const N&) {
  Update<N> u;
  u.v_next = equilibrium_speed(p, s);
  u.phases = newell_phases<N>(s, u.v_next, nullptr, nullptr);
  return u;
}

// BA-Newell: v(t+e) = min(v + e alpha (1 - v/mu), mu, (z - zeta)/tau). Eq. (BA-Newell-v).
template <class N> Update<N> ba_newell(const Params<N>& p, const State<N>& s, const N& e) {
  const N v_star = equilibrium_speed(p, s);
  const N accel = twopas_speed(p, s, e);
  Update<N> u;
  u.v_next = num::min(accel, v_star);
  u.phases = newell_phases<N>(s, v_star, &accel, nullptr);
  u.cases = newell_cases<N>(p, s, &accel, nullptr);
  return u;
}

// BDA-Newell: v(t+e) = max(v - e beta, min(v + e alpha (1 - v/mu), mu, (z - zeta)/tau)).
// Eq. (BDA-Newell-v).
template <class N> Update<N> bda_newell(const Params<N>& p, const State<N>& s, const N& e) {
  const N v_star = equilibrium_speed(p, s);
  const N accel = twopas_speed(p, s, e);
  const N decel = s.v - e * p.beta;
  Update<N> u;
  u.v_next = num::max(decel, num::min(accel, v_star));
  u.phases = newell_phases<N>(s, v_star, &accel, &decel);
  u.cases = newell_cases<N>(p, s, &accel, &decel);
  return u;
}

}  // namespace cfcert::models
