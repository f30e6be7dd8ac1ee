#pragma once
// Pose error of the end effector towards its target (seed paper, "Task Torque").
#include "crisp/control/parameters.hpp"
#include "crisp/model/types.hpp"

namespace crisp::control {

// e = (e_pos, e_rot) of `current` towards `target`, both poses in the base frame.
//   base frame:         e_pos = x_t - x,          e_rot = Log(R_t R^T)
//   end-effector frame: e_pos = R^T (x_t - x),    e_rot = Log(R^T R_t)
// The two are related by e_ee = blockdiag(R^T, R^T) e_base.
Vector6 taskError(const Transform& current, const Transform& target, TaskFrame frame);

}  // namespace crisp::control
