#pragma once
// Parameter regions (docs/regions.md): the box of a problem's ranging
// parameters paved into regions, each certified (one proof for every value
// in it), violated (a witness parameter value with its counterexample) or
// inconclusive, down to a resolution per parameter.
//
// Stages, per region: certify the one-step question over the region (or,
// with an initial set, the for-all-time question: engine/all_time.hpp); a
// certified region is final; a violated or undecided one is halved on the
// parameter widest against its resolution, until every side is within its
// resolution. Regions are certified one after another, in breadth-first
// order, each with a box budget (no time limit per region), so the paving
// is the same whatever the thread count; only the overall time limit and
// region budget, when reached, leave the rest inconclusive.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/all_time.hpp"
#include "cfcert/engine/certify.hpp"

namespace cfcert {

struct RegionOptions {
  std::vector<Rational> resolution;     // per ranging parameter: a side this wide is not split
  std::uint64_t max_regions = 4096;     // regions certified before the rest are left inconclusive
  double time_limit = 600;              // s for the whole paving; 0: none
  std::uint64_t boxes_per_region = 20000;  // the one-step budget of each region
  unsigned threads = 0;                 // of each region's branch and bound
  ProgressCounters* progress = nullptr;
};

struct Region {
  std::vector<Range> box;  // per ranging parameter
  Verdict verdict = Verdict::inconclusive;
  std::vector<Rational> witness_point;    // violated: the parameter value that violates
  std::optional<Counterexample> witness;  // one step: the point (parameters and state) that violates
  std::optional<TraceViolation> trace;    // for all time: the trace from the witness value that violates
  std::string reason;                     // inconclusive: why
  std::uint64_t boxes = 0;
  std::uint64_t traces = 0;  // for all time: simulated
};

// A change of verdict along a single parameter: somewhere in [lo, hi] the
// verdict turns from `from` to `to` (a violated side is known at its
// witness, a certified side over its whole region).
struct VerdictChange {
  Verdict from, to;
  Range within;
};

struct RegionResult {
  std::vector<Region> regions;  // in the order of their boxes' lower corners
  std::vector<VerdictChange> transitions;  // one ranging parameter only
  bool budget_spent = false;
  std::uint64_t certified_runs = 0;
  double seconds = 0;
};

// The problem over a sub-box of its ranging parameters (the gap's range
// follows a ranging jam spacing).
CertifyProblem with_parameter_box(const CertifyProblem& base, const std::vector<Range>& box);

// The for-all-time question of each region: from this initial set, behind
// this leader, with these trace options (their time limits are replaced by
// step budgets, so the paving does not depend on the machine).
struct AllTimeRegions {
  InitialSet initial;
  LeaderScript leader;
  AllTimeOptions options;
};

// Throws std::invalid_argument when the problem has no ranging parameter
// or the resolutions do not match them (or, for all time, the initial set
// does not lie in the domain).
RegionResult pave(const CertifyProblem& base, const RegionOptions& options, const AllTimeRegions* all_time = nullptr);

}  // namespace cfcert
