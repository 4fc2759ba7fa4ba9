#pragma once
// Behavioural principles of the paper's Section 2.2 as predicates over one
// transition, three-valued on enclosures. They know nothing of how the
// transition was found (engines combine them with models).
#include <string_view>
#include <vector>

#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert {

// One step t -> t+e: the state at t, the step, the planned speed and the
// leader's next speed; z(t+e) follows the symplectic scheme.
template <class N> struct Transition {
  State<N> now;
  N e;             // s
  N v_next;        // v(t+e), m/s
  N v_leader_next; // v_L(t+e), m/s
  N z_next() const { return now.z + e * (v_leader_next - v_next); }  // m
};

enum class PrincipleId {
  comfort_jam_spacing,
  minimum_jam_spacing,
  forward_travel,
  speed_limit,
  minimum_time_gap,
  bounded_acceleration,
  bounded_deceleration,
};

struct PrincipleInfo {
  PrincipleId id;
  const char* name;      // stable id
  const char* formula;   // what must hold at t+e
  const char* equation;  // the paper's label
  int order;             // derivative order: 0, 1 or 2
};

const std::vector<PrincipleInfo>& principle_table();
const PrincipleInfo& principle_info(PrincipleId id);
const PrincipleInfo* find_principle(std::string_view name);

// Does the principle hold after the transition? Unknown when an enclosure
// straddles the bound.
template <class N> Tri holds(PrincipleId id, const Params<N>& p, const Transition<N>& t) {
  switch (id) {
    case PrincipleId::comfort_jam_spacing: return Tri(t.z_next() >= p.zeta);
    case PrincipleId::minimum_jam_spacing: return Tri(t.z_next() >= p.zeta_min);
    case PrincipleId::forward_travel: return Tri(t.v_next >= N(0));
    case PrincipleId::speed_limit: return Tri(t.v_next <= p.mu);
    case PrincipleId::minimum_time_gap: return Tri(t.v_next * p.tau <= t.now.z - p.zeta);
    case PrincipleId::bounded_acceleration:
      return Tri(t.v_next <= t.now.v + t.e * p.alpha * (N(1) - t.now.v / p.mu));
    case PrincipleId::bounded_deceleration: return Tri(t.v_next >= t.now.v - t.e * p.beta);
  }
  return tri_unknown();
}

// Does the state at t satisfy the principle's zeroth/first-order part, as a
// premise? (Spacing principles: z(t); forward travel: v(t).) Other
// principles constrain a transition only and are not premises: true.
template <class N> Tri state_satisfies(PrincipleId id, const Params<N>& p, const State<N>& s) {
  switch (id) {
    case PrincipleId::comfort_jam_spacing: return Tri(s.z >= p.zeta);
    case PrincipleId::minimum_jam_spacing: return Tri(s.z >= p.zeta_min);
    case PrincipleId::forward_travel: return Tri(s.v >= N(0));
    default: return Tri(true);
  }
}

}  // namespace cfcert
