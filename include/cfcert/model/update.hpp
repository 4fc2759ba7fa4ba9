#pragma once
#include <utility>
#include <vector>
// What a model returns for one transition, in any number type.
#include <cstdint>

#include "cfcert/number/tri.hpp"

namespace cfcert {

// The follower's state at time t: speed v (m/s), spacing z = X_L - X (m),
// the leader's speed v_L (m/s).
template <class N> struct State {
  N v, z, v_leader;
};

// The active branch of a model's update, named after the paper's phases.
enum class Phase : std::uint8_t {
  bounded_acceleration,      // the acceleration bound is active
  equilibrium_cruising,      // v(t+e) = v*(t) = v(t)
  equilibrium_acceleration,  // v(t+e) = v*(t) > v(t)
  equilibrium_deceleration,  // v(t+e) = v*(t) < v(t)
  bounded_deceleration,      // the deceleration bound is active (BDA-Newell)
  accelerating,              // IDM: a(t) > 0
  cruising,                  // IDM: a(t) = 0
  decelerating,              // IDM: a(t) < 0
  safe_stopping,             // Gipps: the safe-stopping speed is active
  speed_limit,               // Krauss: the speed limit is active
  safe_speed,                // Krauss: the safe speed is active
};
inline constexpr unsigned phase_count = 11;
const char* to_string(Phase p);

// The set of phases possibly active: exactly one for a point evaluation,
// possibly several for an enclosure.
class PhaseSet {
 public:
  void add(Phase p) { bits_ |= 1u << static_cast<unsigned>(p); }
  bool contains(Phase p) const { return bits_ & (1u << static_cast<unsigned>(p)); }
  bool empty() const { return bits_ == 0; }
  unsigned size() const { return static_cast<unsigned>(__builtin_popcount(bits_)); }
  // The single phase of a point evaluation (the first one otherwise).
  Phase first() const { return static_cast<Phase>(__builtin_ctz(bits_)); }
  std::uint32_t bits() const { return bits_; }

 private:
  std::uint32_t bits_ = 0;
};

// Why a model is undefined at a state.
enum class DomainIssue : std::uint8_t {
  none,
  spacing_not_above_minimum,  // IDM: z <= zeta' (division by z - zeta')
  negative_root_argument,     // Gipps/Krauss: negative term under a square root
  formula_undefined,          // a custom model: division by 0, sqrt of a negative, log of a number <= 0
};
const char* to_string(DomainIssue d);

// One branch of a piecewise update: v(t+e) = value wherever every condition
// first >= second holds. A model's cases cover every state, so an obligation
// can be proved case by case where it is not linear in v(t+e).
template <class N> struct UpdateCase {
  N value;
  std::vector<std::pair<N, N>> when;
};

template <class N> struct Update {
  N v_next{};             // planned speed v(t+e), m/s; meaningful where defined
  Tri defined{true};      // is the update defined at (every point of) the state?
  PhaseSet phases;        // which branch is active
  DomainIssue issue = DomainIssue::none;  // reason when defined is not certainly true
  std::vector<UpdateCase<N>> cases;       // v_next by branch; empty when not given
};

// Phase classification in precedence order: a phase whose condition is
// certainly true excludes all later ones; one whose condition is possibly
// true is added.
class PhaseClassifier {
 public:
  PhaseClassifier& when(Phase p, Tri condition) {
    if (done_ || certainly_not(condition)) return *this;
    set_.add(p);
    if (certainly(condition)) done_ = true;
    return *this;
  }
  PhaseSet result() const { return set_; }

 private:
  PhaseSet set_;
  bool done_ = false;
};

}  // namespace cfcert
