#pragma once
// Re-checks a for-all-time violation from what its report gives: the run
// (model, parameters, step, start, leader script, the dawdling of every
// step) and the step and obligation that fail. The run is simulated again
// as a rigorous enclosure (boxes, then Lohner's QR method, then exact
// rational intervals, until one reaches the step), and the transition at
// that step is evaluated afresh, in intervals, from the enclosure's box:
// the violation is confirmed only when the obligation's premises certainly
// hold and its conclusion certainly fails (or, for well-definedness, the
// update is certainly undefined).
#include <cstdint>
#include <string>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/principle/principles.hpp"

namespace cfcert {

struct TraceReplay {
  SimulationSetup setup;  // its duration is ignored: the run goes to `step`
  PrincipleId principle = PrincipleId::comfort_jam_spacing;
  PrincipleOptions options;
  std::string obligation;
  std::uint64_t step = 0;  // the transition step -> step + 1
};

struct TraceReplayOutcome {
  bool confirmed = false;
  std::string arithmetic;  // of the enclosure that reached the step
  std::string why;         // when not confirmed
  Bounds lhs{0, 0}, rhs{0, 0};  // as the formula reads them
  std::string relation;
};

// Throws std::invalid_argument for an obligation the principle does not have.
TraceReplayOutcome replay_trace_violation(const TraceReplay& replay);

}  // namespace cfcert
