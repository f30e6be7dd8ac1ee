#pragma once
// Admittance mode: a virtual mass-spring-damper per task axis, driven by the measured
// end-effector wrench F, m a + d v + k x = F, whose displacement x moves the impedance
// target (base frame): the arm yields to a push by F/k at rest and springs back.
#include "crisp/control/parameters.hpp"

namespace crisp::control {

struct AdmittanceState {
  Vector6 offset = Vector6::Zero();    // x: (m, rad), base frame
  Vector6 velocity = Vector6::Zero();  // v
};

// One implicit-Euler step of length dt (unconditionally stable for any m, d, k >= 0):
// v' = (v + dt/m (F - k x)) / (1 + dt d/m + dt^2 k/m), x' = x + dt v'. Negative damping
// means critical, 2 sqrt(k m).
void stepAdmittance(const AdmittanceParameters& parameters, const Vector6& wrench, double dt,
                    AdmittanceState& state);

// The target displaced by the offset: translation + x_pos, rotation Exp(x_rot) R.
Transform displacedTarget(const Transform& target, const Vector6& offset);

}  // namespace crisp::control
