#include "joint_limit_barrier.hpp"

#include <algorithm>

namespace crisp::control {

double barrierTorque(double q, double lower, double upper, double safe_range, double max_torque) {
  double tau = 0.0;
  const double into_upper = q - (upper - safe_range);
  if (into_upper > 0.0) {
    const double s = std::min(into_upper / safe_range, 1.0);
    tau -= max_torque * s * s;
  }
  const double into_lower = (lower + safe_range) - q;
  if (into_lower > 0.0) {
    const double s = std::min(into_lower / safe_range, 1.0);
    tau += max_torque * s * s;
  }
  return tau;
}

bool jointLimitBarrier(const Model& model, const JointLimitParameters& parameters, const VectorX& q,
                       VectorX& tau) {
  const int n = model.dof();
  tau.setZero(n);
  bool active = false;
  for (int i = 0; i < n; ++i) {
    const JointLimits& limits = model.joints[i].limits;
    if (limits.continuous) continue;
    tau[i] = barrierTorque(q[i], limits.lower, limits.upper, parameters.safe_range,
                           parameters.max_torque);
    active = active || tau[i] != 0.0;
  }
  return active;
}

}  // namespace crisp::control
