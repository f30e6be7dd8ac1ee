#pragma once
// One row of a teleop recording (--record): both arms at one leader tick, the streamed
// target, the operator's hand, the follower's contact and the feedback. Plain arrays, so it
// goes through an SPSC ring without heap.
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/model/types.hpp"

namespace crisp::teleop {

struct TeleopRecord {
  double t = 0.0;
  std::int32_t leader_dof = 0, follower_dof = 0;
  std::uint32_t leader_flags = 0, follower_flags = 0;  // loop::TickRecord::flags of each arm
  double leader_q[kMaxDof] = {}, leader_qd[kMaxDof] = {}, leader_tau_cmd[kMaxDof] = {};
  double leader_position[3] = {}, leader_quaternion[4] = {0, 0, 0, 1};  // x y z w
  double hand_wrench[6] = {};         // the virtual operator's hand on the leader
  double feedback_wrench[6] = {};     // reflected to the leader: -k_fb deadband(F_follower)
  double feedback_tau[kMaxDof] = {};  // the leader controller's feedback torque term
  double follower_q[kMaxDof] = {}, follower_qd[kMaxDof] = {}, follower_tau_cmd[kMaxDof] = {};
  double target_position[3] = {}, target_quaternion[4] = {0, 0, 0, 1};  // last streamed
  double follower_position[3] = {}, follower_quaternion[4] = {0, 0, 0, 1};
  double follower_wrench[6] = {};  // the environment on the follower (F/T, base axes)
  // The follower's gripper, when it has one (columns after the flags): measured opening (m),
  // its target (m), the grasp force (N, + closing), the verdict (control::GraspState).
  bool follower_gripper = false;
  double follower_gripper_opening = 0.0, follower_gripper_target = 0.0;
  double follower_gripper_force = 0.0;
  std::uint32_t follower_gripper_grasp = 0;
};

// Header of the CSV: t, leader_q1.., leader_qd1.., leader_tau_cmd1.., leader_x, leader_y,
// leader_z, leader_qx.. leader_qw, hand_fx, hand_fy, hand_fz, hand_tx, hand_ty, hand_tz,
// fb_fx.. fb_tz, fb_tau1.., follower_q1.., follower_qd1.., follower_tau_cmd1.., target_x..
// target_qw, follower_x.. follower_qw, follower_fx.. follower_tz, leader_flags, follower_flags,
// then, when the follower has a gripper (and the rows' follower_gripper is set),
// follower_gripper_opening, follower_gripper_target, follower_gripper_force,
// follower_gripper_grasp (the log CSV's gripper columns, crisp-run(1)).
std::vector<std::string> recordColumns(int leader_dof, int follower_dof,
                                       bool follower_gripper = false);
void appendRecordRow(const TeleopRecord& record, std::string& out);

}  // namespace crisp::teleop
