#include "crisp/loop/watchdog.hpp"

namespace crisp::loop {

const char* targetKindName(TargetKind kind) noexcept {
  switch (kind) {
    case TargetKind::kPose:
      return "pose";
    case TargetKind::kJoint:
      return "joint";
    case TargetKind::kWrench:
      return "wrench";
    case TargetKind::kStiffness:
      return "stiffness";
    case TargetKind::kGripper:
      return "gripper";
    case TargetKind::kTrajectory:
      return "trajectory";
  }
  return "unknown";
}

}  // namespace crisp::loop
