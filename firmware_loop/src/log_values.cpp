#include "crisp/loop/log_values.hpp"

namespace crisp::loop {

double logValue(const TickRecord& r, LogField field, int joint) noexcept {
  const auto offset = [field](LogField first) {
    return static_cast<int>(field) - static_cast<int>(first);
  };
  switch (field) {
    case LogField::kT:
      return r.t;
    case LogField::kQ:
      return r.q[joint];
    case LogField::kQd:
      return r.qd[joint];
    case LogField::kTau:
      return r.tau[joint];
    case LogField::kTauCmd:
      return r.tau_cmd[joint];
    case LogField::kTargetX:
    case LogField::kTargetY:
    case LogField::kTargetZ:
      return r.target_position[offset(LogField::kTargetX)];
    case LogField::kTargetQx:
    case LogField::kTargetQy:
    case LogField::kTargetQz:
    case LogField::kTargetQw:
      return r.target_quaternion[offset(LogField::kTargetQx)];
    case LogField::kEeX:
    case LogField::kEeY:
    case LogField::kEeZ:
      return r.ee_position[offset(LogField::kEeX)];
    case LogField::kEeQx:
    case LogField::kEeQy:
    case LogField::kEeQz:
    case LogField::kEeQw:
      return r.ee_quaternion[offset(LogField::kEeQx)];
    case LogField::kErrorX:
    case LogField::kErrorY:
    case LogField::kErrorZ:
    case LogField::kErrorRx:
    case LogField::kErrorRy:
    case LogField::kErrorRz:
      return r.pose_error[offset(LogField::kErrorX)];
    case LogField::kPositionError:
      return r.position_error;
    case LogField::kRotationError:
      return r.rotation_error;
    case LogField::kFlags:
      return static_cast<double>(r.flags);
    case LogField::kTick:
      return static_cast<double>(r.tick);
    case LogField::kWakeupLatencyUs:
      return r.wakeup_latency_us;
    case LogField::kComputeUs:
      return r.compute_us;
    case LogField::kGripperOpening:
      return r.gripper_opening;
    case LogField::kGripperTarget:
      return r.gripper_target;
    case LogField::kGripperForce:
      return r.gripper_force;
    case LogField::kGripperGrasp:
      return static_cast<double>(r.gripper_grasp);
  }
  return 0.0;
}

}  // namespace crisp::loop
