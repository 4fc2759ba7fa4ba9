#pragma once
// The stop behind a stationary leader, (v, z) = (0, z*) with a(0, z*) = 0,
// and the linearisation there of the paper's Section 4.1: dv/dt = a(v, z),
// dz/dt = -v with a = (v(t+e) - v)/e. The Jacobian's entries are enclosed by
// exact forward derivatives of the model's own symbolic update (no finite
// differences); where a branch of the model switches at the stop, they are
// not single-valued and the stop is reported as a kink.
#include <complex>
#include <string>

#include <Eigen/Dense>

#include "cfcert/engine/simulate.hpp"
#include "cfcert/model/models.hpp"

namespace cfcert {

struct StopEquilibrium {
  Rational z;                  // m: the spacing of the stop, to 1e-12 m
  bool differentiable = true;  // every Jacobian entry single-valued over a 1e-9 box (width <= 1e-6 relative)
  Bounds a_v, a_z;             // enclosures of da/dv (1/s) and da/dz (1/s^2)
  Eigen::Matrix2d jacobian;    // at the enclosures' middles
  std::complex<double> eigenvalues[2];
  std::string classification;  // "stable node", "stable spiral", "saddle", ...
  bool backward_travel = false;  // a spiral about v = 0 swings to v < 0
};

// Throws std::domain_error if the model is undefined near the stop or no
// stop lies in [zeta - 0.001, zeta + mu tau].
StopEquilibrium stop_equilibrium(ModelId model, const ParameterSet& parameters, const Rational& e);

}  // namespace cfcert
