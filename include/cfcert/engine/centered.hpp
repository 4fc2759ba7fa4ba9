#pragma once
// The obligations of a principle question, each conclusion's margin in the
// mean-value form over a box of states (docs/all-time.md, "Centred
// margins"):
//   m(x) in m(c) + dm/dv(X) (v - c_v) + dm/dz(X) (z - c_z),  x in X,
// c the box's centre. Plain intervals subtract two enclosures of nearly
// the same quantity where a margin compares the next speed with the
// present one (bounded acceleration: v(t) + e alpha (1 - v/mu) - v(t+e)),
// so a box wider than the margin itself (e alpha = 0.00073 m/s at 1 ms)
// never proves it; the centred form is as wide as the box times the
// margin's slope. Used by traces and grid cells where the plain check
// fails. Thread-safe (the program is read only).
#include <memory>
#include <vector>

#include "cfcert/number/interval.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert {

class CenteredMargins {
 public:
  // A principle question (its obligations, in obligations() order).
  explicit CenteredMargins(const CertifyProblem& problem);
  ~CenteredMargins();
  CenteredMargins(const CenteredMargins&) = delete;
  CenteredMargins& operator=(const CenteredMargins&) = delete;

  // Obligation k's conclusion certainly holds for every state of x (one
  // enclosure per Var: v and z a box, the others as given).
  bool holds(std::size_t k, const std::vector<Interval>& x) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cfcert
