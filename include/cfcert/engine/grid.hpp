#pragma once
// Grid invariants (docs/grid.md): the largest set of cells of the (v, z)
// plane from which the follower provably keeps a principle and never
// leaves the set.
//
// The region is cut into a coarse grid of dyadic cells, refined by
// halving (a quadtree). For each cell C the engine encloses, in
// outward-rounded intervals, the K steps of the update from all of C (K
// chosen per cell so that the enclosure moves about one cell), and asks at
// each of those steps: the principle's premises hold at the state, the
// model is defined, and every obligation of the transition certainly holds.
// A cell passing all of these is "good", and its successors are the leaves
// that meet the K-step enclosure. W, the greatest fixed point of "good and
// every successor in W, the enclosure inside the region", is then a set that
// no trajectory starting in it can leave, and on which the principle holds
// at every step. The target (an initial set) is covered when every leaf
// that can meet it is in W.
//
// Refinement is adaptive: only leaves outside W that are not certainly bad
// and that touch W or the target are halved, so the leaves grow with the
// boundary of W, not with the area of the region.
//
// A moving leader's speed v_L is the grid's third dimension when it can
// take more than one value: cells are boxes of (v, z, v_L), split in eight,
// and v_L is stepped as the class allows (constant: kept; braking:
// max(0, v_L - e d); bounded: anywhere in [v_L - e d, v_L + e a] within
// [0, max speed]). The v_L extent is what the class can reach from the
// target's leader speeds: those speeds (constant), [0, their top]
// (braking), [0, max speed] (bounded). A stationary leader, or one whose
// extent is a single speed, leaves the grid in the (v, z) plane.
//
// Edge cases: a step range with e.lo <= 0 cannot be gridded (no step
// count makes the enclosure move), so the result is inconclusive with a
// note; an empty target is covered; a target whose leader speeds the
// class cannot have is outside the region (inconclusive, with a note).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/certify.hpp"

namespace cfcert {

struct GridOptions {
  unsigned cells = 16;               // per side of the coarsest grid
  unsigned max_depth = 7;            // halvings of a coarsest cell per side
  std::uint64_t max_leaves = 200000;  // at most
  std::uint64_t max_steps = max_cell_steps;  // model steps per cell transition
  double seconds = 0;                // 0: no limit (verdicts depend on budgets only)
  unsigned threads = 0;              // 0: the machine's hardware threads
  bool mean_value = true;            // tighten images by Lohner's QR method (point e and dawdling)
  ProgressCounters* progress = nullptr;  // advanced per cell image (display only)
};

// What must lie in W.
struct GridTarget {
  enum Kind {
    box,          // v x z
    equilibrium,  // z = zeta + tau v, v in the range
    premises,     // every state of the region where the principle's premises hold
  } kind = box;
  Range v{Rational(0), Rational(0)}, z{Rational(0), Rational(0)};
  // The target's leader speeds (m/s); default: the domain's v_L range.
  // Ignored for a stationary leader.
  std::optional<Range> leader;
};

// A closed cell, in doubles that are exact (dyadic) numbers: m/s, m, m/s.
// Without a leader dimension, l is the one leader range of every cell.
struct GridCell {
  double v_lo, v_hi, z_lo, z_hi;
  double l_lo = 0, l_hi = 0;
};

struct GridResult {
  Verdict verdict = Verdict::inconclusive;  // certified or inconclusive, never violated
  Range v, z;                               // the gridded region (the problem's domain unless given)
  double origin_v = 0, origin_z = 0, width_v = 0, width_z = 0;  // the coarsest grid
  // A moving leader: the speeds the grid covers (m/s), gridded as a third
  // dimension (leader_axis) or, when a single speed, that speed at every step.
  std::optional<Range> leader;
  bool leader_axis = false;
  double origin_l = 0, width_l = 0;
  unsigned cells_v = 0, cells_z = 0, cells_l = 1;
  std::vector<GridCell> invariant;   // the leaves of W
  std::vector<std::uint32_t> invariant_steps;  // K of each, in model steps
  std::vector<GridCell> uncovered;   // target leaves outside W (at most 16)
  // The partition, for certificates: each coarse cell (v major, then z,
  // then v_L) in preorder, "s" a split into (v lo, z lo), (v lo, z hi),
  // (v hi, z lo), (v hi, z hi) halves, or with a leader dimension into
  // eight, each of those halved in v_L (lo first); "K" a leaf of W whose
  // transition is K steps, "o" a leaf outside W; separated by spaces.
  std::string tree;
  std::uint64_t leaves = 0;          // of the final partition
  std::uint64_t images = 0;          // cell transitions computed
  std::uint64_t model_steps = 0;     // interval steps of the update, in all
  std::uint64_t bad = 0;             // leaves certainly violating at their first step
  std::uint64_t uniform_leaves = 0;  // a uniform grid as fine as the finest leaf
  int depth = 0;                     // of the finest leaf
  double seconds = 0;
  std::string note;  // why not certified
};

// problem: a principle question (its premises, leader, domain; e from its
// domain, dawdling from its dawdle range). region_v, region_z: the part of
// the plane to grid (default: the domain's v and z). Throws
// std::invalid_argument for a problem with an invariant question or
// templates, or an empty region.
GridResult grid_invariant(const CertifyProblem& problem, const GridTarget& target, const GridOptions& options = {});
GridResult grid_invariant(const CertifyProblem& problem, const Range& region_v, const Range& region_z,
                          const GridTarget& target, const GridOptions& options = {});

}  // namespace cfcert
