#pragma once
// Target wrench (seed paper, "Target Wrench"): tau_wrench = J^T F_target, so the end
// effector pushes with F (force, torque) on its surroundings, in the task frame.
#include "crisp/model/types.hpp"

namespace crisp::control {

void targetWrenchTorque(const Matrix6X& jacobian, const Vector6& wrench, VectorX& tau);

}  // namespace crisp::control
