#include "crisp/loop/log_reader.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <string_view>
#include <vector>

#include "crisp/log/log_schema.hpp"

namespace crisp::loop {
namespace {

void split(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  while (true) {
    const std::size_t comma = line.find(',');
    fields.push_back(line.substr(0, comma));
    if (comma == std::string_view::npos) return;
    line.remove_prefix(comma + 1);
  }
}

template <typename T>
bool parse(std::string_view text, T& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

// The joints of a header: q1, q2, ... right after t.
int jointCount(const std::vector<std::string_view>& header) {
  int n = 0;
  while (n + 1 < static_cast<int>(header.size()) && header[n + 1] == logColumnName(LogField::kQ, n))
    ++n;
  return n;
}

}  // namespace

LogSummary readLog(const std::string& path, const std::function<void(const TickRecord&)>& row) {
  std::ifstream in(path);
  if (!in) throw LogReadError(path + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw LogReadError(path + ": empty (a log has a header line)");
  std::vector<std::string_view> fields;
  split(line, fields);
  const int dof = jointCount(fields);
  if (fields.empty() || fields[0] != "t" || dof == 0)
    throw LogReadError(fmt::format(
        "{}:1: not a crisp log: the header must begin t,q1,q2,... (crisp run --log writes "
        "one), it begins '{}'",
        path, line.substr(0, 40)));
  if (dof > kMaxDof)
    throw LogReadError(
        fmt::format("{}:1: {} joints (q1..q{}); crisp takes at most {}", path, dof, dof, kMaxDof));
  // A robot with a gripper logs its four columns after the others.
  const bool gripper = fields.size() == logColumnNames(dof, true).size();
  const std::vector<std::string> expected = logColumnNames(dof, gripper);
  for (std::size_t i = 0; i < expected.size(); ++i)
    if (i >= fields.size() || fields[i] != expected[i])
      throw LogReadError(fmt::format(
          "{}:1: column {} is '{}', a crisp log of {} joints has '{}' there", path, i + 1,
          i < fields.size() ? std::string(fields[i]) : std::string("(none)"), dof, expected[i]));
  if (fields.size() != expected.size())
    throw LogReadError(
        fmt::format("{}:1: {} columns, a crisp log of {} joints has {} (or {} with a gripper)",
                    path, fields.size(), dof, expected.size(), logColumnNames(dof, true).size()));

  const auto column = [dof](LogField field, int joint = 0) {
    return logColumnIndex(field, joint, dof);
  };
  TickRecord record;
  record.dof = dof;
  LogSummary summary;
  summary.dof = dof;
  summary.gripper = gripper;
  std::uint64_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    split(line, fields);
    if (fields.size() != expected.size())
      throw LogReadError(fmt::format("{}:{}: {} fields, the header has {} columns", path,
                                     line_number, fields.size(), expected.size()));
    const auto number = [&](LogField field, int joint, double& out) {
      const int at = column(field, joint);
      if (!parse(fields[at], out))
        throw LogReadError(fmt::format("{}:{}: column {}: '{}' is not a number", path, line_number,
                                       expected[at], fields[at]));
    };
    const auto joints = [&](LogField field, double* out) {
      for (int j = 0; j < dof; ++j) number(field, j, out[j]);
    };
    number(LogField::kT, 0, record.t);
    joints(LogField::kQ, record.q);
    joints(LogField::kQd, record.qd);
    joints(LogField::kTau, record.tau);
    joints(LogField::kTauCmd, record.tau_cmd);
    const LogField target[] = {LogField::kTargetX, LogField::kTargetY, LogField::kTargetZ};
    const LogField ee[] = {LogField::kEeX, LogField::kEeY, LogField::kEeZ};
    for (int i = 0; i < 3; ++i) number(target[i], 0, record.target_position[i]);
    for (int i = 0; i < 3; ++i) number(ee[i], 0, record.ee_position[i]);
    const LogField target_q[] = {LogField::kTargetQx, LogField::kTargetQy, LogField::kTargetQz,
                                 LogField::kTargetQw};
    const LogField ee_q[] = {LogField::kEeQx, LogField::kEeQy, LogField::kEeQz, LogField::kEeQw};
    for (int i = 0; i < 4; ++i) number(target_q[i], 0, record.target_quaternion[i]);
    for (int i = 0; i < 4; ++i) number(ee_q[i], 0, record.ee_quaternion[i]);
    for (int i = 0; i < 6; ++i)
      number(static_cast<LogField>(static_cast<int>(LogField::kErrorX) + i), 0,
             record.pose_error[i]);
    number(LogField::kPositionError, 0, record.position_error);
    number(LogField::kRotationError, 0, record.rotation_error);
    number(LogField::kWakeupLatencyUs, 0, record.wakeup_latency_us);
    number(LogField::kComputeUs, 0, record.compute_us);
    const auto integer = [&](LogField field, auto& out) {
      const int at = column(field);
      if (!parse(fields[at], out))
        throw LogReadError(fmt::format("{}:{}: column {}: '{}' is not a whole number", path,
                                       line_number, expected[at], fields[at]));
    };
    integer(LogField::kFlags, record.flags);
    // The log has no object columns (and a gripper's only with them): what their flags promise
    // is not here.
    record.flags &= ~kLoopFlagObject;
    if (gripper) {
      number(LogField::kGripperOpening, 0, record.gripper_opening);
      number(LogField::kGripperTarget, 0, record.gripper_target);
      number(LogField::kGripperForce, 0, record.gripper_force);
      integer(LogField::kGripperGrasp, record.gripper_grasp);
    } else {
      record.flags &= ~kLoopFlagGripper;
    }
    integer(LogField::kTick, record.tick);
    if (record.flags & kLoopFlagOverrun) ++record.overruns;
    ++summary.rows;
    row(record);
  }
  return summary;
}

}  // namespace crisp::loop
