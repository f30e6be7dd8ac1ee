#pragma once
// Cartesian impedance (seed paper, "Cartesian Impedance Controller"): a virtual spring and
// damper between the end effector and its target, tau_task = J^T (Kp e - Kd J qd).
#include "crisp/model/types.hpp"

namespace crisp::control {

// The impedance wrench Kp e - Kd v (v = J qd, the end-effector twist in the task frame);
// Kd is diagonal.
inline Vector6 impedanceWrench(const Matrix6& stiffness, const Vector6& damping, const Vector6& e,
                               const Vector6& twist) {
  return stiffness * e - damping.cwiseProduct(twist);
}

// tau = J^T wrench, J in the frame of the wrench.
void cartesianImpedanceTorque(const Matrix6X& jacobian, const Vector6& wrench, VectorX& tau);

}  // namespace crisp::control
