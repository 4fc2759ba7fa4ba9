#pragma once
// A rigorous enclosure of one trajectory: a model behind a scripted
// leader, from one exact initial state, enclosed step by step in
// outward-rounded intervals by Lohner's QR method (docs/all-time.md).
//
// The state (v, z) after k steps is kept as m_k + A_k r_k: m_k a point of
// doubles, A_k a 2x2 matrix of doubles with nearly orthogonal columns, r_k
// an interval vector. One step is the mean-value form
//   F(m + A r) in F(m) + J(H) A r,
// J(H) the interval Jacobian of the update F over a box H holding m and
// m + A r, then m' is the midpoint of F(m), A' the orthogonal factor of
// mid(J A) (QR, the larger column first) and r' = A'^-1 (J A r + F(m) - m').
// Why: a plain box of intervals stepped 10^5 times round the IDM's or
// Gipps's stable spiral at the stop grows by the wrapping effect (each
// rotation of a box is covered by a larger box) until the model is
// possibly undefined on it, even with exact rationals; in the rotating
// frame the width grows only as the dynamics spreads nearby states.
//
// Over a box P of ranging parameters the state is m + A r + C (p - mid P),
// C a 2 x (parameters) matrix of doubles: the step is the mean-value form
// in (v, z, p) jointly, F(m) at mid P, and C' = mid(J_x C + J_p), the rest
// of J_x C + J_p times (p - mid P) going into r'. A trajectory keeps one p
// throughout; adding the parameters' effect to r at every step would
// forget that and grow with every step.
//
// min and max in the update are covered by Clarke's generalized Jacobian
// (gradient.hpp), so the mean-value form holds for these piecewise-smooth
// updates too (Lebourg's theorem, one component at a time).
//
// Edge cases: where the Jacobian cannot be enclosed over H (a square root
// whose argument may reach 0, a division by an enclosure that may hold 0)
// the step is the plain interval image of the box (A' = I). Every state
// box is also intersected with the plain image of the previous box, which
// holds the state as well.
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/model/models.hpp"
#include "cfcert/number/interval.hpp"
#include "cfcert/number/ops.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

// The leader's speed after step k (k >= 0) of a script starting at v0
// (m/s); a bounded leader is taken as one braking at its script's decel.
template <class N> N scripted_leader_speed(const LeaderScript& script, const Rational& v0, std::uint64_t k,
                                           const Rational& e) {
  switch (script.kind) {
    case LeaderKind::stationary: return N(0);
    case LeaderKind::constant: return num::lift<N>(v0);
    case LeaderKind::trajectory: throw std::logic_error("scripted_leader_speed: a trajectory leader");
    case LeaderKind::braking:
    case LeaderKind::bounded: {
      const Rational v = v0 - Rational(static_cast<long>(k + 1)) * e * script.decel;
      return num::lift<N>(v < Rational(0) ? Rational(0) : v);
    }
  }
  return N(0);
}

// How an enclosed trajectory ended.
enum class EnclosureEnd {
  horizon,     // max_steps steps taken
  at_rest,     // the last box maps into itself under a leader that no longer changes
  undefined,   // the model is certainly undefined on the last box
  lost,        // possibly undefined on the last box, or the deadline passed
  diverged,    // the last box reaches past 1e4 m/s or 1e7 m
  reached,     // the last box lies in the target (enclose_equilibrium_segment)
};

struct EnclosedTrace {
  // states[k]: the box of (v, z, v_L) after k steps; the last is the state
  // the trace ended at (at rest: repeated once).
  std::vector<std::array<Interval, 3>> states;
  EnclosureEnd end = EnclosureEnd::horizon;
  std::uint64_t steps = 0;           // transitions enclosed
  std::uint64_t plain_steps = 0;     // of them, by the plain interval image (no Jacobian)
};

// At most max_steps steps of e (s) from (v0, z0, v_leader0) (m/s, m, m/s;
// v_leader0 unused for a stationary leader), with Krauss's dawdling fixed
// at `dawdle`; with `ranges`, for every value of those parameters at once
// (each box then holds the states of every trajectory of the parameter
// box). Stops at the deadline (end lost).
EnclosedTrace enclose_trajectory(ModelId model, const ParameterSet& parameters, const Rational& v0, const Rational& z0,
                                 const Rational& v_leader0, const Rational& e, const LeaderScript& leader,
                                 std::uint64_t max_steps,
                                 std::chrono::steady_clock::time_point deadline =
                                     std::chrono::steady_clock::time_point::max(),
                                 const Rational& dawdle = Rational(0),
                                 const std::vector<ParameterRange>& ranges = {});

// The same from every state of a segment of the equilibrium line, v in
// `v` (m/s), z = zeta + tau v, behind a stationary leader, without
// ranging parameters or dawdling: ends `reached` once the box lies in `target` (v, z), `lost`
// once it is wider than max_width (m/s or m) or the deadline passes.
EnclosedTrace enclose_equilibrium_segment(ModelId model, const ParameterSet& parameters, const Range& v, const Rational& e,
                                          const LeaderScript& leader, std::uint64_t max_steps,
                                          const std::array<Interval, 2>& target, double max_width,
                                          std::chrono::steady_clock::time_point deadline =
                                              std::chrono::steady_clock::time_point::max());

// Lohner's QR step on its own, for sets of states that are not one
// trajectory (a grid cell's box, docs/grid.md): the set is m + A r, and
// step() moves it as enclose_trajectory does. The leader's speeds may be
// wide intervals (a constant leader of any speed in a cell's range): the
// mean-value form is then taken in (v, z) for each leader speed, with the
// Jacobian over all of them, which holds by the mean value theorem for
// each fixed speed. Call it inside an UpwardRounding scope. Thread-safe
// (the step program is read only).
class QrStepper {
 public:
  using Vec = std::array<FastInterval, 2>;
  using Mat = std::array<FastInterval, 4>;  // row major
  // The set m + A r + C (p - mid P): C's column k is the set's
  // dependence on ranging parameter k (zero without ranges).
  struct Frame {
    std::array<double, 2> m{};
    Mat a{};
    Vec r{};
    std::array<std::array<double, 2>, max_ranged_parameters> c{};
  };
  // ranges: parameters that range, each enclosed over its whole range.
  QrStepper(ModelId model, const ParameterSet& parameters, const Rational& e, const Rational& dawdle,
            const std::vector<ParameterRange>& ranges = {});
  ~QrStepper();
  QrStepper(const QrStepper&) = delete;
  QrStepper& operator=(const QrStepper&) = delete;

  // The box v x z as a frame (A = I); inside an UpwardRounding scope, as
  // everything here.
  static Frame frame_of(const FastInterval& v, const FastInterval& z);
  // One step of the set under leader speeds vl (at t) and vl_next (at
  // t+e): true with an enclosure of (v, z) after it, the frame moved;
  // false, the frame unchanged, where the Jacobian or the model cannot be
  // enclosed over the set (a square root of possibly 0, a division by an
  // enclosure of 0) or the result is not finite.
  bool step(Frame& frame, const FastInterval& vl, const FastInterval& vl_next, Vec& enclosure) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfcert
