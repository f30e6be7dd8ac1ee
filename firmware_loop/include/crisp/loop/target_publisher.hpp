#pragma once
// A target writer's hold on the loop's target mailboxes (ControlLoop::claimTargets): the
// kinds it claimed are its alone until it is destroyed. Publishing is noexcept, wait-free and
// allocation-free; a value that is not finite or has the wrong size is not published (false),
// nor is a kind this publisher did not claim. It may outlive the loop (the claim is shared
// with the mailboxes), but must not publish then.
#include <optional>

#include "crisp/control/gripper.hpp"
#include "crisp/loop/joint_target.hpp"
#include "crisp/loop/mailbox_writer.hpp"
#include "crisp/loop/target_kinds.hpp"
#include "crisp/loop/target_trajectory.hpp"
#include "crisp/model/types.hpp"

namespace crisp::loop {

class ControlLoop;

class TargetPublisher {
 public:
  TargetPublisher(TargetPublisher&&) noexcept = default;
  TargetPublisher& operator=(TargetPublisher&&) noexcept = default;

  bool publishPose(const Transform& pose) noexcept;
  bool publishJoint(const VectorX& q, const VectorX& qd) noexcept;  // qd empty: zero
  bool publishJoint(const JointTarget& target) noexcept {
    return publishJoint(target.q, target.qd);
  }
  bool publishWrench(const Vector6& wrench) noexcept;
  // A 6x6 stiffness (the original's 36-value target_stiffness), or its diagonal: finite,
  // symmetric to 1e-6, diagonal >= 0 (control::stiffnessTargetAccepted); else refused.
  bool publishStiffness(const Matrix6& stiffness) noexcept;
  bool publishStiffness(const Vector6& diagonal) noexcept;
  // A gripper command in metres (control::GripperCommand: opening, speed and force, the
  // last two <= 0 for the gripper's defaults); refused if not finite. The loop clamps it to
  // the gripper's range and limits.
  bool publishGripper(const control::GripperCommand& command) noexcept;
  // A target trajectory; refused when its size is outside 1..kMaxTrajectoryPoints. The loop
  // checks the rest (trajectoryUsable) and counts what it refuses; writers check first with
  // trajectoryProblem() to tell their user why.
  bool publishTrajectory(const TargetTrajectory& trajectory) noexcept;

  TargetKinds kinds() const noexcept;

 private:
  friend class ControlLoop;
  explicit TargetPublisher(int dof) noexcept : dof_(dof) {}

  int dof_;
  std::optional<MailboxWriter<Transform>> pose_;
  std::optional<MailboxWriter<JointTarget>> joint_;
  std::optional<MailboxWriter<Vector6>> wrench_;
  std::optional<MailboxWriter<Matrix6>> stiffness_;
  std::optional<MailboxWriter<control::GripperCommand>> gripper_;
  std::optional<MailboxWriter<TargetTrajectory>> trajectory_;
};

}  // namespace crisp::loop
