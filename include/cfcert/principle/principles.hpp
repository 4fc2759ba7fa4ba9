#pragma once
// Behavioural principles of the paper's Section 2.2 as predicates over a
// transition, three-valued on enclosures. They know nothing of how the
// transition was found: engines combine them with models.
//
// Each principle is one or more obligations "lhs >= rhs" (or <=), each
// possibly with extra premises of its own; the principle holds when every
// obligation does. The same template runs on double, Interval,
// RationalInterval and the symbolic sym::Expr (which is how the
// certification engine obtains one expression per obligation).
#include <optional>
#include <string_view>
#include <vector>

#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"
#include "cfcert/number/ops.hpp"

namespace cfcert {

// One step t -> t+e: the state at t, the step, the planned speed and the
// leader's next speed; z(t+e) follows the symplectic scheme. Principles of
// two steps (bounded-jerk) also read the step t+e -> t+2e.
template <class N> struct Transition {
  State<N> now;
  N e;             // s
  N v_next;        // v(t+e), m/s
  N v_leader_next; // v_L(t+e), m/s
  N v_next2{};         // v(t+2e), m/s (two-step principles only)
  N v_leader_next2{};  // v_L(t+2e), m/s (two-step principles only)
  N z_next() const { return now.z + e * (v_leader_next - v_next); }  // m
  State<N> next_state() const { return State<N>{v_next, z_next(), v_leader_next}; }
};

enum class PrincipleId {
  comfort_jam_spacing,
  minimum_jam_spacing,
  forward_travel,
  speed_limit,
  minimum_time_gap,
  bounded_acceleration,
  bounded_deceleration,
  safe_stopping_distance,
  bounded_jerk,
  maximum_speed,
  well_defined,
};

struct PrincipleInfo {
  PrincipleId id;
  const char* name;      // stable id
  const char* formula;   // what must hold
  const char* equation;  // the paper's label (or the standard it comes from)
  int order;             // derivative order: 0, 1, 2 (3 for jerk); -1 for objectives
  const char* premise_form;  // what it means as a premise at t; null: not usable as one
};

const std::vector<PrincipleInfo>& principle_table();
const PrincipleInfo& principle_info(PrincipleId id);
const PrincipleInfo* find_principle(std::string_view name);
// The parameters the principles read (settable for every model).
const std::vector<ParameterId>& principle_parameters();
// Reads two steps (needs v(t+2e)).
inline bool is_two_step(PrincipleId id) { return id == PrincipleId::bounded_jerk; }

// lhs >= rhs (or lhs > rhs when strict).
template <class N> struct Condition {
  N lhs, rhs;
  bool strict = false;
  N margin() const { return lhs - rhs; }
  Tri holds() const { return strict ? Tri(lhs > rhs) : Tri(lhs >= rhs); }
};

template <class N> struct Obligation {
  const char* name;                    // stable id within the principle
  const char* formula;                 // readable form
  std::vector<Condition<N>> premises;  // besides the premise principles
  bool definedness = false;            // well-defined: the update must be defined
  Condition<N> conclusion{};           // meaningless when definedness
  bool upper = false;                  // the formula reads conclusion.rhs <= conclusion.lhs
};

// The conclusion's two sides as its formula reads them, left first, in the
// formula's own units; the slack conclusion.margin() is >= 0 where it holds.
template <class N> struct FormulaSides {
  N left, right;
  const char* relation;  // ">=", ">", "<=" or "<"
};
template <class N> FormulaSides<N> formula_sides(const Obligation<N>& o) {
  const Condition<N>& c = o.conclusion;
  if (o.upper) return {c.rhs, c.lhs, c.strict ? "<" : "<="};
  return {c.lhs, c.rhs, c.strict ? ">" : ">="};
}

// Which upper bounds maximum-speed maximizes against (default: all three).
struct PrincipleOptions {
  std::vector<PrincipleId> maximum_speed_constraints = {
      PrincipleId::speed_limit, PrincipleId::minimum_time_gap, PrincipleId::bounded_acceleration};
};

namespace principle_detail {
// An upper bound on v(t+e) from a first/second-order principle.
template <class N> N speed_bound(PrincipleId id, const Params<N>& p, const Transition<N>& t) {
  switch (id) {
    case PrincipleId::speed_limit: return p.mu;
    case PrincipleId::minimum_time_gap: return (t.now.z - p.zeta) / p.tau;
    default: return t.now.v + t.e * p.alpha * (N(1) - t.now.v / p.mu);  // bounded acceleration
  }
}
// Clearance to comfort jam spacing plus the leader's braking distance, m
// (Gipps's view of a moving leader; z - zeta behind a stationary one).
template <class N> N clearance(const Params<N>& p, const State<N>& s) {
  return s.z - p.zeta + num::square(s.v_leader) / (N(2) * p.beta);
}
// Safe stopping distance B(v) = v tau' + v^2 / (2 beta), m. Eq. (SSD-principle).
template <class N> N stopping_distance(const Params<N>& p, const N& v) {
  return v * p.tau_reaction + num::square(v) / (N(2) * p.beta);
}
}  // namespace principle_detail

// The obligations of a principle on a transition.
template <class N>
std::vector<Obligation<N>> obligations(PrincipleId id, const Params<N>& p, const Transition<N>& t,
                                       const PrincipleOptions& options = {}) {
  using namespace principle_detail;
  using O = Obligation<N>;
  using C = Condition<N>;
  switch (id) {
    case PrincipleId::comfort_jam_spacing:
      return {O{"spacing", "z(t+e) >= zeta", {}, false, C{t.z_next(), p.zeta}}};
    case PrincipleId::minimum_jam_spacing:
      return {O{"spacing", "z(t+e) >= zeta'", {}, false, C{t.z_next(), p.zeta_min}}};
    case PrincipleId::forward_travel:
      return {O{"speed", "v(t+e) >= 0", {}, false, C{t.v_next, N(0)}}};
    case PrincipleId::speed_limit:
      return {O{"speed", "v(t+e) <= mu", {}, false, C{p.mu, t.v_next}, true}};
    case PrincipleId::minimum_time_gap:
      return {O{"time-gap", "v(t+e) <= (z(t) - zeta) / tau", {}, false,
                C{speed_bound(id, p, t), t.v_next}, true}};
    case PrincipleId::bounded_acceleration:
      return {O{"acceleration", "v(t+e) <= v(t) + e alpha (1 - v(t)/mu)", {}, false,
                C{speed_bound(id, p, t), t.v_next}, true}};
    case PrincipleId::bounded_deceleration:
      return {O{"deceleration", "v(t+e) >= v(t) - e beta", {}, false,
                C{t.v_next, t.now.v - t.e * p.beta}}};
    case PrincipleId::safe_stopping_distance: {
      const N c = clearance(p, t.now), b = stopping_distance(p, t.now.v);
      const State<N> next = t.next_state();
      return {
          O{"no-early-braking", "clearance(t) > B(v(t))  =>  v(t+e) >= v(t)", {C{c, b, true}}, false,
            C{t.v_next, t.now.v}},
          O{"stopping-region-invariant", "clearance(t) >= B(v(t))  =>  clearance(t+e) >= B(v(t+e))",
            {C{c, b}}, false, C{clearance(p, next), stopping_distance(p, t.v_next)}},
      };
    }
    case PrincipleId::bounded_jerk: {
      // e^2 j = v(t+2e) - 2 v(t+e) + v(t); compared with e^2 j_max so that
      // e may range down to 0 without a division.
      const N second_difference = t.v_next2 - N(2) * t.v_next + t.now.v;
      const N bound = t.e * t.e * p.jerk_max;
      return {O{"jerk-upper", "v(t+2e) - 2 v(t+e) + v(t) <= e^2 j_max", {}, false,
                C{bound, second_difference}, true},
              O{"jerk-lower", "v(t+2e) - 2 v(t+e) + v(t) >= -e^2 j_max", {}, false,
                C{second_difference, N(0) - bound}}};
    }
    case PrincipleId::maximum_speed: {
      N allowed = speed_bound(options.maximum_speed_constraints.at(0), p, t);
      for (std::size_t i = 1; i < options.maximum_speed_constraints.size(); ++i)
        allowed = num::min(allowed, speed_bound(options.maximum_speed_constraints[i], p, t));
      return {O{"not-slower", "v(t+e) >= min(selected upper bounds)", {}, false, C{t.v_next, allowed}},
              O{"not-faster", "v(t+e) <= min(selected upper bounds)", {}, false, C{allowed, t.v_next}, true}};
    }
    case PrincipleId::well_defined:
      return {O{"defined", "the update is defined", {}, true, C{}}};
  }
  return {};
}

// The principle as a premise at t, where it has a state form: spacing
// principles z(t) >= zeta / zeta', forward travel v(t) >= 0, speed limit
// v(t) <= mu, minimum time gap v(t) <= (z(t) - zeta)/tau, safe stopping
// clearance(t) >= B(v(t)). None for the others.
template <class N>
std::optional<Condition<N>> premise_condition(PrincipleId id, const Params<N>& p, const State<N>& s) {
  using C = Condition<N>;
  switch (id) {
    case PrincipleId::comfort_jam_spacing: return C{s.z, p.zeta};
    case PrincipleId::minimum_jam_spacing: return C{s.z, p.zeta_min};
    case PrincipleId::forward_travel: return C{s.v, N(0)};
    case PrincipleId::speed_limit: return C{p.mu, s.v};
    case PrincipleId::minimum_time_gap: return C{(s.z - p.zeta) / p.tau, s.v};
    case PrincipleId::safe_stopping_distance:
      return C{principle_detail::clearance(p, s), principle_detail::stopping_distance(p, s.v)};
    default: return std::nullopt;
  }
}

// Whether the premise form reads as an upper bound ("v(t) <= mu"): its
// condition's sides are then the formula's right and left.
inline bool premise_reads_upper(PrincipleId id) {
  return id == PrincipleId::speed_limit || id == PrincipleId::minimum_time_gap;
}

// Does the principle hold after the transition (every obligation whose
// premises hold)? Unknown when an enclosure straddles a bound. The
// well-defined principle is not decided here (it needs the model).
template <class N>
Tri holds(PrincipleId id, const Params<N>& p, const Transition<N>& t, const PrincipleOptions& options = {}) {
  Tri all(true);
  for (const auto& o : obligations(id, p, t, options)) {
    if (o.definedness) return tri_unknown();
    Tri premises(true);
    for (const auto& c : o.premises) premises = premises & c.holds();
    all = all & (!premises | o.conclusion.holds());
  }
  return all;
}

// Does the state at t satisfy the principle's premise form? True for
// principles without one.
template <class N> Tri state_satisfies(PrincipleId id, const Params<N>& p, const State<N>& s) {
  const auto c = premise_condition(id, p, s);
  return c ? c->holds() : Tri(true);
}

}  // namespace cfcert
