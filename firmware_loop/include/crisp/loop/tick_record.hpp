#pragma once
// What one tick measured and commanded: published to the state mailbox and pushed to the
// log ring. Plain arrays (trivially copyable) so that the seqlock can copy it as words.
#include <cstdint>

#include "crisp/model/types.hpp"

namespace crisp::loop {

// Loop flags share TickRecord::flags with control::ControllerFlag, above its 16 bits.
enum LoopFlag : std::uint32_t {
  kLoopFlagWatchdogPose = 1u << 16,       // pose target silent: holding the pose measured then
  kLoopFlagWatchdogJoint = 1u << 17,      // joint target silent: holding q measured then
  kLoopFlagWatchdogWrench = 1u << 18,     // wrench target silent: zero wrench
  kLoopFlagWatchdogStiffness = 1u << 19,  // stiffness target silent: the preset's stiffness
  kLoopFlagFault = 1u << 20,              // in the safe state
  kLoopFlagBackendNotOk = 1u << 21,       // this tick's read or write did not return kOk
  kLoopFlagOverrun = 1u << 22,            // the previous tick ended after this tick's deadline
  kLoopFlagParameters = 1u << 23,         // new parameters took effect at this tick
  kLoopFlagStopping = 1u << 24,           // a damped stop: the safe state's torque, no fault
  kLoopFlagHardLimit = 1u << 25,          // the hard layer clamped the torque or its step
  kLoopFlagGripper = 1u << 26,            // the robot has a gripper: the gripper_* fields hold
  kLoopFlagObject = 1u << 27,             // the backend sees an object: object_* hold its pose
  kLoopFlagTrajectory = 1u << 28,  // the target is a trajectory's reference (reference_twist)
  kLoopFlagWatchdogTrajectory = 1u << 29,  // trajectory over and silent: holding the measured
};

struct TickRecord {
  std::uint64_t tick = 0;
  double t = 0.0;  // tick * period (s)
  std::int32_t dof = 0;
  std::uint32_t flags = 0;  // control::ControllerFlag | LoopFlag
  double q[kMaxDof] = {};
  double qd[kMaxDof] = {};
  double tau[kMaxDof] = {};      // measured joint torque
  double tau_cmd[kMaxDof] = {};  // commanded joint torque (written to the backend)
  double target_position[3] = {};
  double target_quaternion[4] = {0, 0, 0, 1};  // x y z w
  // The target's velocity (linear, angular; base axes): a trajectory's reference twist, or the
  // held target's estimate (crisp.feedforward.held_target_velocity); else 0.
  double reference_twist[6] = {};
  double ee_position[3] = {};
  double ee_quaternion[4] = {0, 0, 0, 1};
  double external_wrench[6] = {};  // at the end effector, base axes (F/T or estimate; else 0)
  double pose_error[6] = {};       // the controller's task error (task frame, after clipping)
  double position_error = 0;       // |p_target - p_ee| (m), against the commanded target
  double rotation_error = 0;       // |Log(R_target R_ee^T)| (rad)
  double wakeup_latency_us = 0;
  double compute_us = 0;  // wake-up to torque written
  // The gripper (kLoopFlagGripper): measured opening (m), its rate (m/s), the force the
  // backend applied (N, + closing), the target opening (m), the force commanded this tick and
  // its limit (N), the verdict (control::GraspState).
  double gripper_opening = 0;
  double gripper_speed = 0;
  double gripper_force = 0;
  double gripper_target = 0;
  double gripper_force_cmd = 0;
  double gripper_force_limit = 0;
  std::uint32_t gripper_grasp = 0;
  // The simulator's object (kLoopFlagObject), base frame.
  double object_position[3] = {};
  double object_quaternion[4] = {0, 0, 0, 1};
  // Counters so far, for readers of the state mailbox (LoopStatistics is read only after
  // the loop ends): overruns before this tick, and the first fault's reason (FaultReason;
  // 0: none).
  std::uint64_t overruns = 0;
  std::uint32_t fault_reason = 0;
};

// Writes a pose as the records keep it: position, then the quaternion x y z w.
inline void copyPose(const Transform& pose, double* position, double* quaternion) noexcept {
  for (int i = 0; i < 3; ++i) position[i] = pose.translation[i];
  const Eigen::Quaterniond q(pose.rotation);
  quaternion[0] = q.x();
  quaternion[1] = q.y();
  quaternion[2] = q.z();
  quaternion[3] = q.w();
}

}  // namespace crisp::loop
