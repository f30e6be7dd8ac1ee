#pragma once
// What a target message must be before it reaches the loop's mailboxes: finite, of the
// robot's sizes, with known joint names. Invalid messages are counted by reason, never
// published.
#include "crisp/dds/ros_values.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/hard_limits.hpp"
#include "crisp/model/model.hpp"

namespace crisp::dds {

enum class InvalidReason {
  kNone,
  kNotFinite,
  kBadQuaternion,  // norm far from 1 (not a rotation); near 1 it is normalized
  kWrongSize,
  kUnknownJoint,  // a name not in the model, a repeated name, or a joint missing
  kNegativeStiffness,
  kWrenchTooLarge,         // force or moment beyond the hard layer's bound
  kJointVelocityTooLarge,  // a velocity target beyond the joint's URDF velocity limit
  kAsymmetricStiffness,    // a 36-value stiffness whose 6x6 matrix is not symmetric (1e-6)
  kGripperOutOfRange,      // a gripper opening, speed or force beyond the gripper's figures
  kBadTrajectory,  // a chunk the loop cannot take (loop::trajectoryProblem: times, limits, size)
};
inline constexpr int kInvalidReasons = 11;
const char* invalidReasonName(InvalidReason reason);

InvalidReason poseTarget(const PoseValue& value, Transform& out);
// Names empty: positions in the model's joint order; else each model joint exactly once.
// Velocities within hard's (loop::jointVelocityTargetProblem; empty hard: unchecked).
InvalidReason jointTarget(const JointStateValue& value, const Model& model, loop::JointTarget& out,
                          const loop::HardLimits& hard = {});
// Force and moment within hard's bounds (loop::wrenchTargetProblem).
InvalidReason wrenchTarget(const WrenchValue& value, Vector6& out,
                           const loop::HardLimits& hard = {});
// The original's target_stiffness: 6 values (the diagonal, translational then rotational) or
// 36 (a row-major 6x6 matrix, symmetric within 1e-6), finite, the diagonal >= 0.
InvalidReason stiffnessTarget(const ArrayValue& value, Matrix6& out);

}  // namespace crisp::dds
