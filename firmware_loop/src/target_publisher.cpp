#include "crisp/loop/target_publisher.hpp"

#include <algorithm>
#include <cmath>

#include "crisp/control/controller.hpp"

#include "crisp/loop/triple_buffer.hpp"

namespace crisp::loop {
namespace {

// Named apart from control_loop.cpp's finiteOfSize: the sources build as one unity batch.
bool finiteJointValues(const VectorX& v, int n) noexcept { return v.size() == n && v.allFinite(); }

}  // namespace

bool TargetPublisher::publishPose(const Transform& pose) noexcept {
  if (!pose_ || !pose.rotation.allFinite() || !pose.translation.allFinite()) return false;
  pose_->write(pose);
  return true;
}

bool TargetPublisher::publishJoint(const VectorX& q, const VectorX& qd) noexcept {
  if (!joint_ || !finiteJointValues(q, dof_)) return false;
  if (qd.size() != 0 && !finiteJointValues(qd, dof_)) return false;
  JointTarget& slot = joint_->back();
  slot.q = q;
  if (qd.size() == dof_) {
    slot.qd = qd;
  } else {
    slot.qd.setZero(dof_);
  }
  joint_->publish();
  return true;
}

bool TargetPublisher::publishWrench(const Vector6& wrench) noexcept {
  if (!wrench_ || !wrench.allFinite()) return false;
  wrench_->write(wrench);
  return true;
}

bool TargetPublisher::publishStiffness(const Matrix6& stiffness) noexcept {
  if (!stiffness_ || !control::stiffnessTargetAccepted(stiffness) ||
      (stiffness.diagonal().array() < 0.0).any()) {
    return false;
  }
  stiffness_->write(stiffness);
  return true;
}

bool TargetPublisher::publishStiffness(const Vector6& diagonal) noexcept {
  const Matrix6 stiffness = diagonal.asDiagonal();
  return publishStiffness(stiffness);
}

bool TargetPublisher::publishGripper(const control::GripperCommand& command) noexcept {
  if (!gripper_ || !std::isfinite(command.opening) || !std::isfinite(command.speed) ||
      !std::isfinite(command.force))
    return false;
  gripper_->write(command);
  return true;
}

bool TargetPublisher::publishTrajectory(const TargetTrajectory& trajectory) noexcept {
  if (!trajectory_ || trajectory.size < 1 || trajectory.size > kMaxTrajectoryPoints) return false;
  // The points in use only: a full trajectory is tens of kilobytes.
  TargetTrajectory& slot = trajectory_->back();
  slot.space = trajectory.space;
  slot.has_stamp = trajectory.has_stamp;
  slot.stamp = trajectory.stamp;
  slot.size = trajectory.size;
  std::copy_n(trajectory.points.begin(), trajectory.size, slot.points.begin());
  trajectory_->publish();
  return true;
}

TargetKinds TargetPublisher::kinds() const noexcept {
  TargetKinds kinds;
  if (pose_) kinds = kinds | TargetKind::kPose;
  if (joint_) kinds = kinds | TargetKind::kJoint;
  if (wrench_) kinds = kinds | TargetKind::kWrench;
  if (stiffness_) kinds = kinds | TargetKind::kStiffness;
  if (gripper_) kinds = kinds | TargetKind::kGripper;
  if (trajectory_) kinds = kinds | TargetKind::kTrajectory;
  return kinds;
}

}  // namespace crisp::loop
