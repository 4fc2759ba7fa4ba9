#pragma once
// Linearisation of a model behind a stationary leader, as in the paper's
// Section 4.1: the continuous-time system dv/dt = a(v, z), dz/dt = -v.
#include <Eigen/Dense>

#include "cfcert/model/models.hpp"

namespace cfcert {

// a(v, z) = (v(t+e) - v) / e with v_L = 0, m/s^2 (double precision).
double stationary_leader_acceleration(ModelId model, const ParameterSet& parameters, double v, double z, double e);

// The Jacobian of (a(v, z), -v) at (v, z) by central differences of the
// model's own update (step h in v and z). Throws std::domain_error if the
// model is undefined at a sampled point.
Eigen::Matrix2d stationary_leader_jacobian(ModelId model, const ParameterSet& parameters, double v, double z,
                                           double e, double h = 1e-6);

}  // namespace cfcert
