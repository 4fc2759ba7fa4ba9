#pragma once
// The ends of an enclosure as doubles (lo == hi for a double run).
namespace cfcert {

struct Bounds {
  double lo, hi;
  double mid() const { return lo == hi ? lo : 0.5 * lo + 0.5 * hi; }
};

}  // namespace cfcert
