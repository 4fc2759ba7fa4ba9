#include "cfcert/engine/linearize.hpp"

#include <stdexcept>

namespace cfcert {

double stationary_leader_acceleration(ModelId model, const ParameterSet& parameters, double v, double z, double e) {
  const Params<double> p = lift_params<double>(parameters);
  const Update<double> u = evaluate(model, p, State<double>{v, z, 0.0}, e, 0.0);
  if (!certainly(u.defined)) throw std::domain_error(std::string("model undefined: ") + to_string(u.issue));
  return (u.v_next - v) / e;
}

Eigen::Matrix2d stationary_leader_jacobian(ModelId model, const ParameterSet& parameters, double v, double z,
                                           double e, double h) {
  auto a = [&](double vv, double zz) { return stationary_leader_acceleration(model, parameters, vv, zz, e); };
  Eigen::Matrix2d j;
  j(0, 0) = (a(v + h, z) - a(v - h, z)) / (2 * h);
  j(0, 1) = (a(v, z + h) - a(v, z - h)) / (2 * h);
  j(1, 0) = -1;
  j(1, 1) = 0;
  return j;
}

}  // namespace cfcert
