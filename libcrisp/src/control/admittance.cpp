#include "admittance.hpp"

#include "crisp/algorithms/lie.hpp"
#include "gains.hpp"

namespace crisp::control {

void stepAdmittance(const AdmittanceParameters& parameters, const Vector6& wrench, double dt,
                    AdmittanceState& state) {
  for (int i = 0; i < 6; ++i) {
    const double m = parameters.mass[i], k = parameters.stiffness[i];
    const double d = parameters.damping[i] < 0.0 ? 2.0 * std::sqrt(k * m) : parameters.damping[i];
    const double v = (state.velocity[i] + dt / m * (wrench[i] - k * state.offset[i])) /
                     (1.0 + dt * d / m + dt * dt * k / m);
    state.velocity[i] = v;
    state.offset[i] += dt * v;
  }
}

Transform displacedTarget(const Transform& target, const Vector6& offset) {
  return {so3Exp(offset.tail<3>()) * target.rotation, target.translation + offset.head<3>()};
}

}  // namespace crisp::control
