#pragma once
// The robot's gripper as the summaries report it, JSON and text from one place: crisp run's
// "gripper" (crisp-run(1), JSON OUTPUT), crisp teleop's follower "gripper" and the verdict's
// name wherever a grasp code (control::GraspState, as a TickRecord holds it) is shown.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "crisp/loop/tick_record.hpp"
#include "crisp/teleop/teleop_bridge.hpp"

namespace crisp::session {

// "none", "moving", "reached", "held", "lost"; "unknown" for a code beyond them.
const char* graspName(std::uint32_t grasp_code) noexcept;

// {"opening_m", "force_n", "grasp", "target_m"} of a tick record of a loop with a gripper
// (kLoopFlagGripper); null for a record without one.
nlohmann::json gripperSummary(const loop::TickRecord& record);
// gripperSummary's text: "opening 0.0497 m (target 0.0000 m), force 42.0 N, held".
std::string gripperSummaryText(const nlohmann::json& summary);

// {"follower_grasp_force_max_n", "follower_held_s", "follower_grasp"} of a teleop whose
// follower has a gripper; null otherwise.
nlohmann::json followerGripperSummary(const teleop::TeleopStatistics& statistics);
// followerGripperSummary's text: "follower grasp force max 70.0 N, held 2.33 s, last held".
std::string followerGripperSummaryText(const nlohmann::json& summary);

}  // namespace crisp::session
