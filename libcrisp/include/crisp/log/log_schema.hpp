#pragma once
// The columns of the log CSV (architecture.md, Files), in order: the one table that the
// loop's log writer, the identification reader and the fault campaign's audit all use.
// A column is one value, or one per joint: "q" is q1..qn. For n joints the header is
//   t, q1..qn, qd1..qdn, tau1..taun, tau_cmd1..tau_cmdn, target_x .. target_qw,
//   ee_x .. ee_qw, e_x .. e_rz, position_error, rotation_error, flags, tick,
//   wakeup_latency_us, compute_us
// and, for a robot with a gripper only, gripper_opening, gripper_target, gripper_force,
// gripper_grasp after them (t, q, qd, tau first: readers of other tools' logs rely on
// that; columns are added at the end, never renamed). A log of a robot without a gripper
// is the same as before the gripper existed. No I/O here.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace crisp {

// One entry per column of kLogColumns, in the same order.
enum class LogField : int {
  kT,
  kQ,
  kQd,
  kTau,
  kTauCmd,
  kTargetX,
  kTargetY,
  kTargetZ,
  kTargetQx,
  kTargetQy,
  kTargetQz,
  kTargetQw,
  kEeX,
  kEeY,
  kEeZ,
  kEeQx,
  kEeQy,
  kEeQz,
  kEeQw,
  kErrorX,
  kErrorY,
  kErrorZ,
  kErrorRx,
  kErrorRy,
  kErrorRz,
  kPositionError,
  kRotationError,
  kFlags,
  kTick,
  kWakeupLatencyUs,
  kComputeUs,
  kGripperOpening,
  kGripperTarget,
  kGripperForce,
  kGripperGrasp,
};

struct LogColumn {
  LogField field;
  std::string_view name;  // the header's name; per joint, its prefix (q: q1..qn)
  bool per_joint;
  bool gripper_only = false;  // in the log of a robot with a gripper only (the last columns)
};

inline constexpr bool kPerJoint = true;
inline constexpr bool kGripperOnly = true;
inline constexpr std::array<LogColumn, 35> kLogColumns{{
    {LogField::kT, "t", false},                 // s, tick * period
    {LogField::kQ, "q", kPerJoint},             // rad (m for a prismatic joint), measured
    {LogField::kQd, "qd", kPerJoint},           // rad/s, measured
    {LogField::kTau, "tau", kPerJoint},         // Nm, measured (or applied) joint torque
    {LogField::kTauCmd, "tau_cmd", kPerJoint},  // Nm, commanded (written to the backend)
    {LogField::kTargetX, "target_x", false},    // m, the commanded pose, base frame
    {LogField::kTargetY, "target_y", false},
    {LogField::kTargetZ, "target_z", false},
    {LogField::kTargetQx, "target_qx", false},  // its unit quaternion x y z w
    {LogField::kTargetQy, "target_qy", false},
    {LogField::kTargetQz, "target_qz", false},
    {LogField::kTargetQw, "target_qw", false},
    {LogField::kEeX, "ee_x", false},  // m, the measured end-effector pose, base frame
    {LogField::kEeY, "ee_y", false},
    {LogField::kEeZ, "ee_z", false},
    {LogField::kEeQx, "ee_qx", false},
    {LogField::kEeQy, "ee_qy", false},
    {LogField::kEeQz, "ee_qz", false},
    {LogField::kEeQw, "ee_qw", false},
    {LogField::kErrorX, "e_x", false},  // m, the controller's task error (after clipping)
    {LogField::kErrorY, "e_y", false},
    {LogField::kErrorZ, "e_z", false},
    {LogField::kErrorRx, "e_rx", false},  // rad
    {LogField::kErrorRy, "e_ry", false},
    {LogField::kErrorRz, "e_rz", false},
    {LogField::kPositionError, "position_error", false},  // m, |p_target - p_ee|
    {LogField::kRotationError, "rotation_error", false},  // rad, |Log(R_target R_ee^T)|
    {LogField::kFlags, "flags", false},  // control::ControllerFlag | loop::LoopFlag bits
    {LogField::kTick, "tick", false},    // 0, 1, 2, ... (a gap: rows lost)
    {LogField::kWakeupLatencyUs, "wakeup_latency_us", false},  // us, past the deadline
    {LogField::kComputeUs, "compute_us", false},               // us, wake-up to torque written
    {LogField::kGripperOpening, "gripper_opening", false, kGripperOnly},  // m, measured
    {LogField::kGripperTarget, "gripper_target", false, kGripperOnly},    // m, commanded
    {LogField::kGripperForce, "gripper_force", false, kGripperOnly},      // N, measured grasp force
    // the verdict, control::GraspState's code: 0 none, 1 moving, 2 reached, 3 held, 4 lost
    {LogField::kGripperGrasp, "gripper_grasp", false, kGripperOnly},
}};

constexpr bool tableFollowsTheEnum() {
  for (std::size_t i = 0; i < kLogColumns.size(); ++i)
    if (static_cast<std::size_t>(kLogColumns[i].field) != i) return false;
  return true;
}
static_assert(tableFollowsTheEnum(), "kLogColumns: one entry per LogField, in its order");

// The gripper's columns come last, so that a log with them is a log without them plus
// columns at the end (every index of the other columns stays).
constexpr bool gripperColumnsAreLast() {
  bool gripper_seen = false;
  for (const LogColumn& column : kLogColumns) {
    if (gripper_seen && !column.gripper_only) return false;
    gripper_seen = gripper_seen || column.gripper_only;
  }
  return true;
}
static_assert(gripperColumnsAreLast(), "kLogColumns: the gripper's columns after all others");

constexpr const LogColumn& logColumn(LogField field) {
  return kLogColumns[static_cast<int>(field)];
}

// The name of a column: "t", "flags"; per joint, joint (0-based) j gives "q<j+1>".
std::string logColumnName(LogField field, int joint = 0);
// The header of a log of `dof` joints, column by column; with the gripper's columns when
// the robot has a gripper.
std::vector<std::string> logColumnNames(int dof, bool gripper = false);
// Where a column sits in a log of `dof` joints (0-based; joint is 0-based, ignored for a
// column that is not per joint). A gripper column's index holds in a log with a gripper.
int logColumnIndex(LogField field, int joint, int dof) noexcept;
// The index of `name` in `header`, or -1.
int findColumn(const std::vector<std::string>& header, std::string_view name) noexcept;

}  // namespace crisp
