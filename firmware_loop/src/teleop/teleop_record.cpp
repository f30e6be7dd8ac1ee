#include "crisp/teleop/teleop_record.hpp"

#include <fmt/format.h>

namespace crisp::teleop {
namespace {

void addNumbered(std::vector<std::string>& columns, const std::string& stem, int n) {
  for (int i = 1; i <= n; ++i) columns.push_back(stem + std::to_string(i));
}

void addPose(std::vector<std::string>& columns, const std::string& stem) {
  for (const char* axis : {"x", "y", "z", "qx", "qy", "qz", "qw"})
    columns.push_back(stem + "_" + axis);
}

void addWrench(std::vector<std::string>& columns, const std::string& stem) {
  for (const char* axis : {"fx", "fy", "fz", "tx", "ty", "tz"})
    columns.push_back(stem + "_" + axis);
}

void appendNumbers(const double* values, int n, std::string& out) {
  for (int i = 0; i < n; ++i) fmt::format_to(std::back_inserter(out), ",{}", values[i]);
}

}  // namespace

std::vector<std::string> recordColumns(int leader_dof, int follower_dof, bool follower_gripper) {
  std::vector<std::string> columns{"t"};
  addNumbered(columns, "leader_q", leader_dof);
  addNumbered(columns, "leader_qd", leader_dof);
  addNumbered(columns, "leader_tau_cmd", leader_dof);
  addPose(columns, "leader");
  addWrench(columns, "hand");
  addWrench(columns, "fb");
  addNumbered(columns, "fb_tau", leader_dof);
  addNumbered(columns, "follower_q", follower_dof);
  addNumbered(columns, "follower_qd", follower_dof);
  addNumbered(columns, "follower_tau_cmd", follower_dof);
  addPose(columns, "target");
  addPose(columns, "follower");
  addWrench(columns, "follower");
  columns.push_back("leader_flags");
  columns.push_back("follower_flags");
  if (follower_gripper)
    for (const char* name : {"follower_gripper_opening", "follower_gripper_target",
                             "follower_gripper_force", "follower_gripper_grasp"})
      columns.push_back(name);
  return columns;
}

void appendRecordRow(const TeleopRecord& r, std::string& out) {
  fmt::format_to(std::back_inserter(out), "{}", r.t);
  appendNumbers(r.leader_q, r.leader_dof, out);
  appendNumbers(r.leader_qd, r.leader_dof, out);
  appendNumbers(r.leader_tau_cmd, r.leader_dof, out);
  appendNumbers(r.leader_position, 3, out);
  appendNumbers(r.leader_quaternion, 4, out);
  appendNumbers(r.hand_wrench, 6, out);
  appendNumbers(r.feedback_wrench, 6, out);
  appendNumbers(r.feedback_tau, r.leader_dof, out);
  appendNumbers(r.follower_q, r.follower_dof, out);
  appendNumbers(r.follower_qd, r.follower_dof, out);
  appendNumbers(r.follower_tau_cmd, r.follower_dof, out);
  appendNumbers(r.target_position, 3, out);
  appendNumbers(r.target_quaternion, 4, out);
  appendNumbers(r.follower_position, 3, out);
  appendNumbers(r.follower_quaternion, 4, out);
  appendNumbers(r.follower_wrench, 6, out);
  fmt::format_to(std::back_inserter(out), ",{},{}", r.leader_flags, r.follower_flags);
  if (r.follower_gripper)
    fmt::format_to(std::back_inserter(out), ",{},{},{},{}", r.follower_gripper_opening,
                   r.follower_gripper_target, r.follower_gripper_force, r.follower_gripper_grasp);
  out += '\n';
}

}  // namespace crisp::teleop
