#include "crisp/session/gripper_summary.hpp"

#include <fmt/core.h>

#include "crisp/control/gripper.hpp"

namespace crisp::session {

const char* graspName(std::uint32_t grasp_code) noexcept {
  if (grasp_code > static_cast<std::uint32_t>(control::GraspState::kLost)) return "unknown";
  return control::graspStateName(static_cast<control::GraspState>(grasp_code));
}

nlohmann::json gripperSummary(const loop::TickRecord& r) {
  if ((r.flags & loop::kLoopFlagGripper) == 0) return nullptr;
  return {{"opening_m", r.gripper_opening},
          {"force_n", r.gripper_force},
          {"grasp", graspName(r.gripper_grasp)},
          {"target_m", r.gripper_target}};
}

std::string gripperSummaryText(const nlohmann::json& g) {
  return fmt::format("opening {:.4f} m (target {:.4f} m), force {:.1f} N, {}",
                     g["opening_m"].get<double>(), g["target_m"].get<double>(),
                     g["force_n"].get<double>(), g["grasp"].get<std::string>());
}

nlohmann::json followerGripperSummary(const teleop::TeleopStatistics& s) {
  if (!s.follower_gripper) return nullptr;
  return {{"follower_grasp_force_max_n", s.follower_grasp_force_max},
          {"follower_held_s", s.follower_held_s},
          {"follower_grasp", graspName(s.follower_grasp)}};
}

std::string followerGripperSummaryText(const nlohmann::json& g) {
  return fmt::format("follower grasp force max {:.1f} N, held {:.2f} s, last {}",
                     g["follower_grasp_force_max_n"].get<double>(),
                     g["follower_held_s"].get<double>(), g["follower_grasp"].get<std::string>());
}

}  // namespace crisp::session
