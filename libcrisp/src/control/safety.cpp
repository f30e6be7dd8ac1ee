#include "safety.hpp"

namespace crisp::control {

bool clipError(const Vector6& clip, Vector6& error) {
  const Vector6 clipped = error.cwiseMax(-clip).cwiseMin(clip);
  const bool changed = clipped != error;
  error = clipped;
  return changed;
}

bool limitRate(const VectorX& previous, double max_delta, VectorX& tau) {
  bool changed = false;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double low = previous[i] - max_delta, high = previous[i] + max_delta;
    if (tau[i] > high) {
      tau[i] = high;
      changed = true;
    } else if (tau[i] < low) {
      tau[i] = low;
      changed = true;
    }
  }
  return changed;
}

bool clampTorque(const VectorX& limit, VectorX& tau) {
  bool changed = false;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (tau[i] > limit[i]) {
      tau[i] = limit[i];
      changed = true;
    } else if (tau[i] < -limit[i]) {
      tau[i] = -limit[i];
      changed = true;
    }
  }
  return changed;
}

}  // namespace crisp::control
