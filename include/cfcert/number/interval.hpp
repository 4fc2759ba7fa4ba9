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

}  // namespace cfcert
