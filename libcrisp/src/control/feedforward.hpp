#pragma once
// Velocity and acceleration feed-forward (crisp.feedforward, crisp's extension of the seed
// paper's law): a target that moves has a velocity, and the impedance's damping should act on
// the velocity error, Kd (v_ref - v), not pull against the motion with -Kd v. Operational space
// also takes the reference acceleration: tau = J^T Lambda (a_ref + Kp e + Kd (v_ref - v)).
#include "crisp/control/parameters.hpp"
#include "crisp/model/types.hpp"

namespace crisp::control {

struct TaskReferenceMotion {
  Vector6 twist = Vector6::Zero();         // v_ref in the task frame
  Vector6 acceleration = Vector6::Zero();  // a_ref in the task frame
};

// The reference motion (base axes at the end-effector origin) in the task frame: unchanged
// for the base frame; rotated into the end effector's axes (R^T on both halves, R the
// measured end-effector rotation) for the end-effector frame, as its Jacobian's twist.
TaskReferenceMotion taskReferenceMotion(TaskFrame frame, const Matrix3d& end_effector_rotation,
                                        const Vector6& twist, const Vector6& acceleration);

}  // namespace crisp::control
