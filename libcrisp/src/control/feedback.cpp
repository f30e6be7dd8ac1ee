#include "feedback.hpp"

#include <cmath>

namespace crisp::control {
namespace {

double deadband(double x, double band) {
  const double magnitude = std::abs(x) - band;
  return magnitude > 0.0 ? std::copysign(magnitude, x) : 0.0;
}

Vector3d deadband(const Vector3d& x, double band) {
  const double norm = x.norm();
  return norm > band ? Vector3d(x * ((norm - band) / norm)) : Vector3d::Zero();
}

}  // namespace

void feedbackTorque(const FeedbackParameters& parameters, const Matrix6X& jacobian,
                    const VectorX& follower_torque, const Vector6& follower_wrench,
                    const VectorX& qd, VectorX& tau) {
  const Eigen::Index n = qd.size();
  tau.setZero(n);
  if (parameters.mode == FeedbackMode::kOff) return;
  if (parameters.mode == FeedbackMode::kJoint) {
    if (follower_torque.size() == n) {
      for (Eigen::Index i = 0; i < n; ++i) {
        tau[i] = -parameters.gain * deadband(follower_torque[i], parameters.deadband);
      }
    }
  } else {
    Vector6 wrench;
    wrench.head<3>() = deadband(Vector3d(follower_wrench.head<3>()), parameters.deadband);
    wrench.tail<3>() = deadband(Vector3d(follower_wrench.tail<3>()), parameters.deadband);
    tau.noalias() = -parameters.gain * (jacobian.transpose() * wrench);
  }
  tau -= parameters.damping * qd;
  tau = tau.cwiseMax(-parameters.max_torque).cwiseMin(parameters.max_torque);
}

}  // namespace crisp::control
