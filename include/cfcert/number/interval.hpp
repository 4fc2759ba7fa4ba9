#pragma once
// Outward-rounded intervals of doubles: CGAL's Interval_nt in protected mode
// (each operation sets and restores the rounding mode itself).
//
// Edge cases (from CGAL): comparisons return Tri, indeterminate when the
// intervals overlap; division by an interval containing 0 gives an
// unbounded interval; sqrt of an interval with a negative lower end clamps
// that end to 0, which is why models check the argument first
// (num::sqrt_checked).
#include <CGAL/Interval_nt.h>

namespace cfcert {

using Interval = CGAL::Interval_nt<true>;

// The same intervals without the switch of rounding mode inside every
// operation (about six times faster), correct only while the FPU rounds
// toward +infinity: inside the scope of an UpwardRounding guard, on the
// thread that holds it. Trace loops use them within one guard and hand
// out Interval values only.
//
// Edge cases: as Interval; other code run inside the guard stays correct
// (Interval, GMP and CGAL's conversions set the mode they need), but plain
// double arithmetic there rounds upward.
using FastInterval = CGAL::Interval_nt<false>;
class UpwardRounding {
 public:
  UpwardRounding() = default;
  UpwardRounding(const UpwardRounding&) = delete;
  UpwardRounding& operator=(const UpwardRounding&) = delete;

 private:
  CGAL::Protect_FPU_rounding<true> guard_{CGAL_FE_UPWARD};
};
inline FastInterval to_fast(const Interval& x) { return FastInterval(x.inf(), x.sup()); }
inline Interval to_protected(const FastInterval& x) { return Interval(x.inf(), x.sup()); }

}  // namespace cfcert
