#pragma once
// The checker's own mean-value enclosure of a set of (v, z) states under
// one step of the model (docs/certificate.md): the checker shares no code
// with the search it checks, so it does not use the engine's QR stepper
// but encloses the same mathematics again, in CGAL's protected intervals.
//
// The set is m + A r (m a point, A an invertible 2x2 matrix of doubles,
// r an interval vector). By the mean value theorem, one component at a
// time, with Clarke's generalized Jacobian for min and max (Lebourg),
//   F(m + A r) in F(m) + J(H) A r,   H = hull(m, m + A r);
// (with ranging parameters P, jointly in (v, z, p) over H x P, F(m) at
// mid P; the parameters' part J_x C + J_p becomes C' = its midpoint, the
// rest times p - mid P joins r'), written in a new frame m' + A' r' with
// m' = mid F(m), A' a rotation
// towards the column of mid(J A) that matters more, and
//   r' = (A'^-1 J A) r + A'^-1 (F(m) - m'),
// A'^-1 enclosed in intervals. Soundness needs only that A'^-1 is enclosed;
// the choice of A' only decides how tight the set stays.
#include <array>
#include <memory>
#include <vector>

#include "cfcert/model/models.hpp"
#include "cfcert/number/interval.hpp"
#include "cfcert/statement/question.hpp"

namespace cfcert::check {

class MeanValueStep {
 public:
  // m + A r + sum_k C_k (p_k - mid P_k): with ranging parameters P, the
  // column C_k carries the set's dependence on parameter k, so that one
  // value of p for the whole trajectory is not lost to the box.
  struct Set {
    std::array<double, 2> m{};
    std::array<Interval, 4> a{};  // row major
    std::array<Interval, 2> r{};
    std::vector<std::array<double, 2>> c;  // one column per ranging parameter (empty: none yet)
  };
  // The update at step e (s) and one dawdling value; with `ranges`, for
  // every value of those parameters at once.
  MeanValueStep(ModelId model, const ParameterSet& parameters, const Rational& e, const Rational& dawdle,
                const std::vector<ParameterRange>& ranges = {});
  ~MeanValueStep();
  MeanValueStep(const MeanValueStep&) = delete;
  MeanValueStep& operator=(const MeanValueStep&) = delete;

  // The box v x z as a set (A = I).
  static Set of_box(const Interval& v, const Interval& z);
  // Moves the set one step under leader speeds vl (at t) and vl_next (at
  // t+e); true with an enclosure of (v, z) after it. False, the set
  // unchanged, where the Jacobian cannot be enclosed over H or a bound is
  // not finite.
  bool step(Set& set, const Interval& vl, const Interval& vl_next, std::array<Interval, 2>& enclosure) const;

 private:
  struct Program;
  std::unique_ptr<Program> program_;
};

}  // namespace cfcert::check
