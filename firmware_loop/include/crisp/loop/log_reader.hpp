#pragma once
// Reads back a log CSV that crisp wrote (crisp/log/log_schema.hpp: the header, then one row
// per tick) as TickRecords, e.g. to replay it (crisp view FILE). Only crisp's own layout is
// taken: the header must be exactly the schema's for its number of joints, every row as
// many numbers as the header has columns.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "crisp/loop/tick_record.hpp"

namespace crisp::loop {

// A file that is not a crisp log, or a row that does not read: the message names the file,
// the line (1: the header) and the column, and what was expected.
class LogReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LogSummary {
  int dof = 0;
  bool gripper = false;  // the log has the gripper's columns (a robot with a gripper)
  std::uint64_t rows = 0;
};

// Calls `row` for every row in order. The record holds what the log has: t, q, qd, tau,
// tau_cmd, the target and end-effector poses, pose_error, the errors, flags, tick and the
// timings; `overruns` counts the rows so far flagged kLoopFlagOverrun (the log has no
// counter); the gripper's opening, target, force and grasp when the log has their columns
// (the gripper flag cleared when not); the object flag cleared (the log has no object columns).
// Throws LogReadError (a row's error after the rows before it were given).
LogSummary readLog(const std::string& path, const std::function<void(const TickRecord&)>& row);

}  // namespace crisp::loop
