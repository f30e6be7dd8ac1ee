#include "crisp/view/view_frame.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

#include "crisp/control/gripper.hpp"
#include "crisp/loop/safety.hpp"

namespace crisp::view {
namespace {

// JSON has no NaN or Inf: a non-finite value (a faulted state) goes out as null.
template <typename Out>
void number(Out out, double value) {
  if (std::isfinite(value)) {
    fmt::format_to(out, "{:.6g}", value);
  } else {
    fmt::format_to(out, "null");
  }
}

template <typename Out>
void array(Out out, const char* key, const double* values, int n) {
  fmt::format_to(out, ",\"{}\":[", key);
  for (int i = 0; i < n; ++i) {
    if (i > 0) fmt::format_to(out, ",");
    number(out, values[i]);
  }
  fmt::format_to(out, "]");
}

}  // namespace

const std::string& ViewFrame::format(const loop::TickRecord& r, std::uint64_t ticks) {
  text_.clear();
  auto out = std::back_inserter(text_);
  const int n = r.dof;
  fmt::format_to(out, "{{\"type\":\"state\",\"ticks\":{},\"tick\":{},\"t\":", ticks, r.tick);
  number(out, r.t);
  fmt::format_to(out, ",\"flags\":{},\"overruns\":{}", r.flags, r.overruns);
  const auto reason = static_cast<loop::FaultReason>(r.fault_reason);
  fmt::format_to(out, ",\"fault\":");
  if (reason == loop::FaultReason::kNone) {
    fmt::format_to(out, "null");
  } else {
    fmt::format_to(out, "\"{}\"", loop::faultReasonName(reason));
  }
  array(out, "q", r.q, n);
  array(out, "tau", r.tau, n);
  array(out, "tau_cmd", r.tau_cmd, n);
  double rate[kMaxDof] = {};
  const double dt = r.t - previous_.t;
  if (has_previous_ && dt > 0.0)
    for (int i = 0; i < n; ++i) rate[i] = (r.tau_cmd[i] - previous_.tau_cmd[i]) / dt;
  array(out, "tau_rate", rate, n);
  double target[7], ee[7];
  for (int i = 0; i < 3; ++i) target[i] = r.target_position[i], ee[i] = r.ee_position[i];
  for (int i = 0; i < 4; ++i)
    target[3 + i] = r.target_quaternion[i], ee[3 + i] = r.ee_quaternion[i];
  array(out, "target", target, 7);
  array(out, "ee", ee, 7);
  fmt::format_to(out, ",\"position_error\":");
  number(out, r.position_error);
  fmt::format_to(out, ",\"rotation_error\":");
  number(out, r.rotation_error);
  fmt::format_to(out, ",\"wakeup_us\":");
  number(out, r.wakeup_latency_us);
  fmt::format_to(out, ",\"compute_us\":");
  number(out, r.compute_us);
  if (r.flags & loop::kLoopFlagGripper) {
    const double gripper[4] = {r.gripper_opening, r.gripper_target, r.gripper_force,
                               r.gripper_force_limit};
    array(out, "gripper", gripper, 4);
    fmt::format_to(out, ",\"grasp\":\"{}\"",
                   control::graspStateName(static_cast<control::GraspState>(r.gripper_grasp)));
  }
  if (r.flags & loop::kLoopFlagObject) {
    double object[7];
    for (int i = 0; i < 3; ++i) object[i] = r.object_position[i];
    for (int i = 0; i < 4; ++i) object[3 + i] = r.object_quaternion[i];
    array(out, "object", object, 7);
  }
  fmt::format_to(out, "}}");
  previous_ = r;
  has_previous_ = true;
  return text_;
}

}  // namespace crisp::view
