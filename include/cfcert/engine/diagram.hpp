#pragma once
// The fundamental diagram principle (paper, Eq. FD-principle): in a steady
// state (v(t+e) = v(t) = v_L) each spacing z = 1/k has one speed V(z).
//
// With g(v, z) = F(v, z, v_L = v) - v (F the model's update), the diagram
// is well defined on z in [zeta, z_max] when, over the whole box
// [0, mu] x [zeta, z_max],
//   g(0, z) >= 0 and g(mu, z) <= 0   (a steady speed exists in [0, mu]), and
//   on every piece, g != 0 or dg/dv < 0   (it is unique: g can only cross 0
//                                          downwards, so it crosses once);
// each is proved by interval branch and bound over the symbolic g, with
// exact corners where g is monotone (g(0, zeta) = 0 is a tangency).
// V(z) is then enclosed at sample spacings by bisection, and the shape is
// read off the enclosures: free-flow speed, critical density, capacity,
// wave speed, and whether it is triangular (and with which time gap).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/engine/certify.hpp"
#include "cfcert/engine/simulate.hpp"

namespace cfcert {

struct DiagramSample {
  Rational z;         // spacing, m
  double k;           // density 1/z, 1/m
  Bounds v;           // the steady speed's enclosure, m/s
  Bounds q;           // flow k V, 1/s
};

struct DiagramShape {
  double free_flow_speed = 0;   // m/s, V at z_max
  double critical_spacing = 0;  // m, 1 / critical density
  double critical_density = 0;  // 1/m, of largest flow (the knee when triangular)
  double capacity = 0;          // 1/s, the largest flow
  double jam_density = 0;       // 1/m, 1/zeta
  double wave_speed = 0;        // m/s, slope of q(k) in congestion (negative)
  bool triangular = false;      // V = min(v_f, (z - zeta)/T) at every sample
  double time_gap = 0;          // s, T of the congested branch when triangular (else 0)
};

// The proof of a certified diagram (docs/certificate.md): split trees in
// preorder, as for one-step covers. Existence, in z along v = 0 and v = mu:
// a leaf is 'i' (the sign of g by intervals) or 'g' (g monotone in z, its
// worst end decided exactly). Uniqueness, in (v, z): 'i' (g != 0 by
// intervals) or 'g' (on the node that decides g's zeros there, value != 0
// or dg/dv < 0).

struct DiagramResult {
  Verdict verdict = Verdict::inconclusive;
  std::string reason;           // what failed, or what was left undecided
  Range z_range;                // the spacings covered, m
  std::vector<DiagramSample> samples;
  DiagramShape shape;
  std::uint64_t boxes = 0;
  double seconds = 0;
  std::optional<DiagramCover> cover;  // certified, when asked for
};

// The diagram of a model behind its own speed (a platoon in steady state),
// at step e, for spacings in [zeta, z_max]. Krauss is taken without
// dawdling.
DiagramResult fundamental_diagram(ModelId model, const ParameterSet& parameters, const Rational& e,
                                  const Rational& z_max, unsigned samples = 64,
                                  std::uint64_t max_boxes = 200000, bool record_cover = false);

}  // namespace cfcert
