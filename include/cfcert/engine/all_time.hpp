#pragma once
// For-all-time verdicts (docs/all-time.md): from every state of an initial
// set, does the follower keep a principle at every step?
//
//  - certified by an inductive invariant: a set I (the domain, the
//    principle's premises, and optionally a template on the clearance)
//    that contains the initial set, keeps its own conditions and the
//    domain's bounds after one step, and on which the principle holds one
//    step ahead; each of these is a one-step question for the
//    branch-and-bound engine (engine/certify.hpp), so I is proved over all
//    of it, soundly;
//  - certified by a grid invariant (engine/grid.hpp): a union of cells of
//    the (v, z) plane, proved closed under the dynamics cell by cell, that
//    covers the initial set; or, for one initial state, a trace whose
//    every step is proved and whose last state lies in such a union
//    gridded around it;
//  - certified, for well-definedness, when the update is defined at every
//    state (problem::defined_everywhere);
//  - violated by a trace: a concrete initial state of the set whose
//    trajectory, enclosed step by step in outward-rounded intervals (a
//    rigorous enclosure of the exact trajectory), certainly violates the
//    principle at some step;
//  - inconclusive otherwise, with what was tried.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/enclosure.hpp"
#include "cfcert/engine/grid.hpp"
#include "cfcert/engine/simulate.hpp"

namespace cfcert {

// The enclosures of traces run to the horizon, kept for the next principle:
// every principle of a spec follows the same trajectories, so the costly
// ones (exact reruns) are computed once. Each state is kept as an
// outward-rounded box of doubles around the enclosure it came from; a
// principle is then checked on transitions evaluated afresh from those
// boxes, which is as sound and nearly as tight. Pass one cache to the
// certify_all_time calls of a spec, in a fixed order (the verdicts then do
// not depend on it being shared). Not thread-safe. When it would hold more
// than max_bytes it is emptied first.
class TraceCache {
 public:
  explicit TraceCache(std::size_t max_bytes = std::size_t(256) << 20) : max_bytes_(max_bytes) {}
  struct Entry;
  std::shared_ptr<const Entry> find(const std::string& key) const;
  void insert(const std::string& key, std::shared_ptr<const Entry> entry);
  std::uint64_t hits = 0;    // traces reused by a later call
  std::uint64_t misses = 0;  // traces computed

 private:
  std::map<std::string, std::shared_ptr<const Entry>> entries_;
  std::size_t bytes_ = 0, max_bytes_;
};

struct AllTimeOptions {
  Rational horizon{300};            // s of simulated time per trace
  std::uint64_t max_steps = max_trace_steps;  // per trace
  unsigned grid = 5;                // initial states per side of the initial set
  std::uint64_t exact_steps = 150'000;  // exact re-runs of traces, per question, at most
  double exact_seconds = 10;             // and at most this long
  // Per invariant question, at most this many boxes (or the budget's
  // max_boxes if fewer): the largest invariant proof of the bundled specs
  // and the stationary-leader matrix needs 484, and a failing question
  // mostly fails fast, so this bounds what an undecidable one costs.
  std::uint64_t invariant_boxes = 2000;
  // Per question of a two-part invariant with a core (docs/all-time.md, "A
  // core round the stop"), in place of invariant_boxes: the core's level
  // set is decided along its whole edge, in the parameters too.
  std::uint64_t core_boxes = 60000;
  // Per invariant question, at most this long (0: no limit, so that
  // verdicts depend on box and step budgets only, not on the machine).
  double invariant_seconds = 5;
  TraceCache* cache = nullptr;  // shared traces to the horizon (none: one of the call's own)
  // A grid invariant over a region (default: the domain's v and z), tried
  // after the one-step invariants when set.
  std::optional<GridOptions> region_grid;
  std::optional<Range> grid_v, grid_z;
  // For one initial state: a grid around the end of its proved trace.
  bool tail_grid = true;
  GridOptions tail_grid_options{16, 6, 100000, max_cell_steps, 0, 0};
  // For an equilibrium line behind a stationary leader (with tail_grid):
  // tubes of trajectories from its segments, first tube_segments of them,
  // each halved up to tube_halvings times where its enclosure is lost, at
  // most max_tubes in all (each first segment its share), into one grid
  // around where they settle. A tube
  // is lost once its box is wider than tube_width (m/s or m).
  unsigned tube_segments = 32;
  unsigned tube_halvings = 8;
  std::uint64_t max_tubes = 1024;
  double tube_width = 1;
  // Leaves of each grid around where the tubes settle, at most (the IDM's
  // needs 256; a stop no grid can hold, IDM-2013's, then fails fast).
  std::uint64_t tube_grid_leaves = 4096;
  ProgressCounters* progress = nullptr;  // advanced per trace steps and grid cells (display only)
};


// The first certain violation on a trace.
struct TraceViolation {
  Rational v0, z0, v_leader0;  // the exact initial state
  std::uint64_t step = 0;      // the transition step -> step + 1
  Rational time{0};            // s, = step * e
  std::string obligation, formula;
  Bounds v, z, v_leader;       // the state at the step
  std::string relation;        // ">=", ">", "<=" or "<" between lhs and rhs
  Bounds lhs, rhs;             // the failed inequality's sides as its formula reads them (empty for well-defined)
  SimulationSetup setup;       // the run that reproduces it (cfcert simulate)
  // Over a parameter range: the ranging parameters' values of this trace
  // (also in setup.parameters), in the problem's `ranged` order.
  std::vector<std::pair<ParameterId, Rational>> parameter_point;
};

struct AllTimeResult {
  Verdict verdict = Verdict::inconclusive;
  // "inductive invariant", "grid invariant", "trace into a grid invariant",
  // "traces into a grid invariant",
  // "defined everywhere" or "trace"; empty when inconclusive
  std::string method;
  std::vector<Template> templates;    // of the invariant
  std::vector<PrincipleId> invariant_premises;
  // 1: the invariant holds the initial set's image after one step, not the
  // set itself (invariant_questions()'s "first-step" and "entry").
  unsigned reached_after = 0;
  // Ends of v and z where the invariant reaches to infinity (invariant_questions()'s `relaxed`).
  Unbounded relaxed;
  // The core of a two-part invariant (invariant_questions()'s `core`).
  std::optional<Core> core;
  std::optional<TraceViolation> violation;
  std::vector<std::string> notes;     // what was tried, when inconclusive
  std::uint64_t traces = 0, steps = 0;  // simulated
  std::uint64_t boxes = 0;             // of the one-step questions
  double seconds = 0;
  // Certified: the one-step results of invariant_questions(), in order,
  // with their covers when CertifyBudget::record_cover.
  std::vector<CertifyResult> proofs;
  std::optional<GridResult> grid;     // the grid invariant (grid methods)
  std::optional<LeadIn> lead_in;      // the trace into it ("trace into a grid invariant")
  // "traces into a grid invariant": tubes from consecutive segments of the
  // equilibrium line, which together cover the initial set, into it.
  std::vector<LeadIn> tubes;
};

// problem: the one-step problem of the principle (its premises, domain,
// leader). Over ranging parameters, the invariant is proved for every value
// in their box (a braking envelope then follows beta), traces run at the
// box's middle and corners, and grids are not tried. script: the leader of the traces (for a bounded leader class,
// one that brakes at max_decel to a stop). Throws std::invalid_argument if
// the initial set does not lie in the domain.
AllTimeResult certify_all_time(const CertifyProblem& problem, const InitialSet& initial, const LeaderScript& script,
                               const AllTimeOptions& options = {}, const CertifyBudget& budget = {});

}  // namespace cfcert
