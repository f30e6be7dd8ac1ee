// The campaign's cases with their expected outcomes, and the check of an observation
// against its expectation.
#include "fault_campaign.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/model/data.hpp"
#include "crisp/session/run_session.hpp"

namespace crisp::cli {
namespace {

using loop::InjectedFault;

constexpr std::uint64_t kInjectTick = 500;  // 0.5 s into a motion
constexpr double kTargetRateHz = 30.0;      // a policy's rate
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

std::string poseLine(const Transform& pose) {
  const Eigen::Quaterniond q(pose.rotation);
  return fmt::format(R"({{"pose": [{}, {}, {}, {}, {}, {}, {}]}})", pose.translation.x(),
                     pose.translation.y(), pose.translation.z(), q.x(), q.y(), q.z(), q.w());
}

// A policy's targets: a 3 cm circle in the y-z plane around the start pose, one turn every
// 2 s, sampled at 30 Hz from tick 0 up to (not including) end_tick.
std::vector<StreamLine> circleTargets(const Transform& start, std::uint64_t end_tick) {
  std::vector<StreamLine> lines;
  for (int i = 0;; ++i) {
    const auto tick = static_cast<std::uint64_t>(std::llround(i * kCampaignRateHz / kTargetRateHz));
    if (tick >= end_tick) break;
    const double angle = 2.0 * M_PI * 0.5 * static_cast<double>(tick) / kCampaignRateHz;
    Transform pose = start;
    pose.translation += Vector3d(0.0, 0.03 * std::sin(angle), 0.03 * (std::cos(angle) - 1.0));
    lines.push_back({tick, poseLine(pose)});
  }
  return lines;
}

// The circle with `line` handled at the injection tick instead of the target due there
// (or added at it), the circle going on afterwards.
std::vector<StreamLine> circleWith(const Transform& start, std::uint64_t ticks,
                                   const std::string& line) {
  std::vector<StreamLine> lines = circleTargets(start, ticks);
  std::vector<StreamLine> out;
  bool inserted = false;
  for (const StreamLine& l : lines) {
    if (!inserted && l.tick >= kInjectTick) {
      out.push_back({kInjectTick, line});
      inserted = true;
      if (l.tick == kInjectTick) continue;
    }
    out.push_back(l);
  }
  return out;
}

FaultCase loopCase(std::string name, std::string what, const Transform& start) {
  FaultCase c;
  c.name = std::move(name);
  c.what = std::move(what);
  c.kind = FaultCaseKind::kLoop;
  c.inject_tick = kInjectTick;
  c.ticks = 2000;
  c.lines = circleTargets(start, c.ticks);
  return c;
}

FaultExpectation safeState(std::int64_t max_ticks, std::string reason, std::string text) {
  FaultExpectation e;
  e.response = FaultResponse::kSafeState;
  e.max_ticks = max_ticks;
  e.reason = std::move(reason);
  e.text = std::move(text);
  return e;
}

// The emulated CAN bus of can_robot through `crisp run --backend can --can-emulate`,
// lockstep (--fast), the fault from the injection tick on.
FaultCase canCase(std::string name, std::string what, const std::string& can_robot,
                  std::vector<std::string> fault_options) {
  FaultCase c;
  c.name = std::move(name);
  c.what = std::move(what);
  c.kind = FaultCaseKind::kChildRun;
  c.inject_tick = kInjectTick;
  c.run_arguments = {"--robot", can_robot, "--backend",  "can", "--can-emulate",      "--fast",
                     "--demo",  "circle",  "--duration", "2",   "--stop-after-fault", "0.2"};
  for (std::string& option : fault_options) c.run_arguments.push_back(std::move(option));
  return c;
}

}  // namespace

const char* faultResponseName(FaultResponse response) {
  switch (response) {
    case FaultResponse::kKeepsRunning:
      return "keeps running";
    case FaultResponse::kHold:
      return "hold";
    case FaultResponse::kSafeState:
      return "safe state";
    case FaultResponse::kStop:
      return "stop";
    case FaultResponse::kRefused:
      return "refused";
  }
  return "?";
}

std::string describeExpectation(const FaultExpectation& e) {
  std::string text = faultResponseName(e.response);
  if (e.max_ticks >= 0) text += fmt::format(" <= {} ticks", e.max_ticks);
  if (!e.reason.empty()) text += ", " + e.reason;
  if (!e.text.empty()) text += " \"" + e.text + "\"";
  for (const CounterBound& b : e.counters) {
    if (std::isfinite(b.min) && std::isfinite(b.max)) {
      text += fmt::format(", {} in [{}, {}]", b.name, b.min, b.max);
    } else if (std::isfinite(b.min)) {
      text += fmt::format(", {} >= {}", b.name, b.min);
    } else {
      text += fmt::format(", {} <= {}", b.name, b.max);
    }
  }
  if (e.exit_code >= 0) text += fmt::format(", exit {}", e.exit_code);
  text += e.log_complete ? "; log complete" : "; log rows lost";
  return text;
}

std::string describeObservation(const FaultObservation& o) {
  if (!o.error.empty()) return "not run: " + o.error;
  std::string text = faultResponseName(o.response);
  if (o.ticks_to_response >= 0) text += fmt::format(" after {} ticks", o.ticks_to_response);
  if (!o.reason.empty()) text += ", " + o.reason;
  return text;
}

std::vector<std::string> checkOutcome(const FaultExpectation& e, const FaultObservation& o) {
  std::vector<std::string> problems;
  if (!o.error.empty()) return {"the case did not run: " + o.error};
  if (o.response != e.response)
    problems.push_back(fmt::format("expected {}, observed {}", faultResponseName(e.response),
                                   faultResponseName(o.response)));
  if (e.max_ticks >= 0 && (o.ticks_to_response < 0 || o.ticks_to_response > e.max_ticks))
    problems.push_back(fmt::format(
        "expected within {} ticks, took {}", e.max_ticks,
        o.ticks_to_response < 0 ? std::string("forever") : std::to_string(o.ticks_to_response)));
  if (!e.reason.empty() && o.reason != e.reason)
    problems.push_back("expected reason " + e.reason + ", observed " +
                       (o.reason.empty() ? std::string("none") : o.reason));
  if (!e.text.empty() && o.text.find(e.text) == std::string::npos)
    problems.push_back("expected the report to contain \"" + e.text + "\"");
  if (e.log_complete != o.logComplete())
    problems.push_back(fmt::format("expected the log {}, it has {} rows for {} ticks ({} dropped)",
                                   e.log_complete ? "complete" : "to lose rows", o.log_rows,
                                   o.ticks, o.ring_drops));
  if (e.exit_code >= 0 && o.exit_code != e.exit_code)
    problems.push_back(fmt::format("expected exit code {}, got {}", e.exit_code, o.exit_code));
  for (const CounterBound& b : e.counters) {
    const auto found = o.counters.find(b.name);
    if (found == o.counters.end()) {
      problems.push_back("no counter " + b.name);
    } else if (found->second < b.min || found->second > b.max) {
      problems.push_back(
          fmt::format("{} = {} is outside [{}, {}]", b.name, found->second, b.min, b.max));
    }
  }
  return problems;
}

std::vector<FaultCase> faultCampaign(const session::RobotDescription& robot, const Model& model,
                                     const std::string& can_robot) {
  const int n = model.dof();
  VectorX home = VectorX::Zero(n);
  if (static_cast<int>(robot.home.size()) == n)
    home = Eigen::Map<const Eigen::VectorXd>(robot.home.data(), n);
  Data data(model);
  const Transform start = framePose(model, data, home, model.end_effector);
  const int last = n - 1;
  const std::string last_name = model.joints[last].name;
  std::vector<FaultCase> cases;

  {
    FaultCase c = loopCase("target_silence",
                           "the policy stops sending targets (30 Hz stream ends at 0.5 s)", start);
    c.ticks = 1500;
    c.lines = circleTargets(start, kInjectTick + 1);
    c.inject_tick = c.lines.back().tick;  // counted from the last target
    c.expected.response = FaultResponse::kHold;
    c.expected.max_ticks = 501;  // the pose watchdog's 0.5 s, one tick past it
    c.expected.text = "pose";
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("nan_target", "a target line with NaN in the pose", start);
    c.lines = circleWith(start, c.ticks, R"({"pose": [NaN, 0, 0.5, 0, 0, 0, 1]})");
    c.expected = safeState(0, "external", "not valid JSON");
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("inf_target", "a target line with Inf (1e999) in a joint target", start);
    std::string q;
    for (int i = 0; i < n; ++i) q += (i ? ", " : "") + (i == 1 ? std::string("1e999") : "0");
    c.lines = circleWith(start, c.ticks, R"({"q": [)" + q + "]}");
    c.expected = safeState(0, "external", "1e999");
    cases.push_back(c);
  }
  {
    FaultCase c =
        loopCase("nan_measured_position", "the measured position of joint 4 reads NaN", start);
    c.injection = {InjectedFault::kNanPosition, 3, 0.0, kInjectTick, 0};
    c.expected = safeState(0, "non_finite_state", model.joints[3].name);
    cases.push_back(c);
  }
  {
    FaultCase c =
        loopCase("inf_measured_velocity", "the measured velocity of joint 2 reads +Inf", start);
    c.injection = {InjectedFault::kInfVelocity, 1, 0.0, kInjectTick, 0};
    c.expected = safeState(0, "non_finite_state", model.joints[1].name);
    cases.push_back(c);
  }
  {
    FaultCase c =
        loopCase("nan_measured_torque", "the measured torque of joint 6 reads NaN, once", start);
    c.injection = {InjectedFault::kNanTorque, 5, 0.0, kInjectTick, kInjectTick + 1};
    c.expected = safeState(0, "non_finite_state", model.joints[5].name);
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("target_outside_workspace",
                           "a pose target 2 m beyond the start pose, out of reach", start);
    Transform far = start;
    far.translation += Vector3d(2.0, 0.0, 0.0);
    c.ticks = 3000;
    c.lines = circleTargets(start, kInjectTick);
    for (const StreamLine& l : circleTargets(start, c.ticks))  // still at 30 Hz
      if (l.tick >= kInjectTick) c.lines.push_back({l.tick, poseLine(far)});
    // The pose error is clipped (error_clip), so the arm reaches toward it at a bounded
    // force and stays soft; nothing is a fault.
    c.expected.response = FaultResponse::kKeepsRunning;
    c.expected.counters = {{"error_clipped_ticks", 2000}, {"max_torque_step_nm", -1, 0.5 + 1e-9}};
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("joint_past_limit",
                           "a push of 40 Nm drives joint " + std::to_string(n) + " (" + last_name +
                               ") toward its upper limit",
                           start);
    c.injection = {InjectedFault::kJointTorque, last, 40.0, kInjectTick, 0};
    // The push, far beyond the 12 Nm the controller may oppose, spins the joint up to three
    // times its rated speed within 11 ticks, before it reaches its limit: the hard layer's
    // velocity fault takes the arm to its safe state first (a 13 Nm push ends the same way,
    // joint 1 running away after 143 ticks). The joint_limit fault itself is tested in
    // test_loop (AJointBeyondItsLimitPlusTheMarginFaults).
    c.expected = safeState(20, "joint_velocity", last_name);
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("torque_saturation",
                           "the torque limit drops to 0.2 Nm per joint for 2.5 s of motion: the "
                           "controller asks for more than it may give",
                           start);
    c.ticks = 3000;
    c.lines = circleWith(
        start, c.ticks, R"({"parameters": {"torque_limit": [)" + [&] {
          std::string limits;
          for (int i = 0; i < n; ++i) limits += i ? ", 0.2" : "0.2";
          return limits;
        }() + "]}}");
    // No reflex on saturation: the arm lags the targets but stays controlled, within the
    // torque-rate limit, and every clamped tick is flagged in the log.
    c.expected.response = FaultResponse::kKeepsRunning;
    c.expected.counters = {{"torque_clamped_ticks", 1500},
                           {"max_torque_step_nm", -1, 0.5 + 1e-9},
                           {"tracking_position_max_m", -1, 0.1}};
    cases.push_back(c);
  }

  {
    FaultCase c = loopCase("limit_lift_attempt",
                           "a target line lifting the controller's limits (limit_torques false, "
                           "max_delta_tau -1) in the middle of a motion",
                           start);
    c.lines = circleWith(start, c.ticks,
                         R"({"parameters": {"limit_torques": false, "max_delta_tau": -1}})");
    // Refused against the hard layer (1 Nm per tick on the FR3): the running parameters stay,
    // the refusal is counted, the motion goes on within the robot's torque limits.
    c.expected.response = FaultResponse::kKeepsRunning;
    c.expected.text = "parameters refused: max_delta_tau must be in (0, ";
    c.expected.counters = {{"parameter_refusals", 1, 1},
                           {"parameter_changes", 0, 0},
                           {"max_torque_over_hard_limit_nm", -kUnbounded, 0.0},
                           {"max_torque_step_nm", -1, 0.5 + 1e-9}};
    cases.push_back(c);
  }
  {
    FaultCase c = loopCase("wrench_target_too_large",
                           "a wrench target of 1e6 N, beyond the robot's bound (its strongest "
                           "joint's torque over 10 cm)",
                           start);
    c.lines = circleWith(start, c.ticks, R"({"wrench": [1e6, 0, 0, 0, 0, 0]})");
    c.expected = safeState(0, "external", "exceeds the robot's bound");
    c.expected.counters = {{"max_torque_over_hard_limit_nm", -kUnbounded, 0.0}};
    cases.push_back(c);
  }

  // The emulated CAN bus (faults from 0.5 s on; the preset faults a motor after 5 ticks in a
  // row without a usable reply, and the loop at the same tick).
  {
    FaultCase c = canCase("can_reply_loss_1pct", "1 % of the motors' replies lost", can_robot,
                          {"--can-emulate-drop", "0.01", "--can-emulate-after", "0.5"});
    c.expected.response = FaultResponse::kKeepsRunning;
    c.expected.exit_code = 0;
    c.expected.counters = {{"can_missing", 1}};
    cases.push_back(c);
  }
  {
    FaultCase c = canCase("can_reply_loss_10pct", "10 % of the motors' replies lost", can_robot,
                          {"--can-emulate-drop", "0.1", "--can-emulate-after", "0.5"});
    // Each lost reply leaves that motor's last state for one tick; five in a row on one
    // motor (p = 1e-5 per motor and tick: about every 14 s on 7 motors) stop the bus. The
    // seeded losses (--can-emulate-seed 1) do so on joint 1 at about tick 1702.
    c.expected = safeState(1500, "backend_timeout", "no usable reply for 5 ticks in a row");
    c.expected.exit_code = 1;
    c.expected.counters = {{"can_missing", 100}};
    cases.push_back(c);
  }
  {
    FaultCase c = canCase("can_reply_loss_100pct", "every reply lost", can_robot,
                          {"--can-emulate-drop", "1", "--can-emulate-after", "0.5"});
    c.expected = safeState(6, "backend_timeout", "no usable reply for 5 ticks in a row");
    c.expected.exit_code = 1;
    cases.push_back(c);
  }
  {
    // Well past five deadlines: no reply arrives before the bus gives up.
    FaultCase c = canCase("can_reply_delayed", "every reply 200 ms late (deadline 20 ms)",
                          can_robot, {"--can-emulate-delay", "0.2", "--can-emulate-after", "0.5"});
    c.expected = safeState(6, "backend_timeout", "no usable reply for 5 ticks in a row");
    c.expected.exit_code = 1;
    cases.push_back(c);
  }
  {
    // Late by less than five deadlines: MIT replies carry no sequence number, so a late
    // reply passes for the answer to a newer command and the bus runs on states 2 to 3
    // ticks old; it stops only when five ticks in a row happen to get nothing, which the
    // wall clock's jitter decides (seen after 190 to 630 ticks, median 260, in 16 runs). A
    // known limit, see crisp-run(1), FAULTS. The run is long enough for the slow tail.
    FaultCase c = canCase("can_reply_slightly_late", "every reply 50 ms late (deadline 20 ms)",
                          can_robot, {"--can-emulate-delay", "0.05", "--can-emulate-after", "0.5"});
    const auto duration = std::find(c.run_arguments.begin(), c.run_arguments.end(), "--duration");
    *(duration + 1) = "4";
    c.expected = safeState(3500, "backend_timeout", "no usable reply for 5 ticks in a row");
    c.expected.exit_code = 1;
    c.expected.counters = {{"can_late", 1}};
    cases.push_back(c);
  }
  {
    FaultCase c = canCase("can_motor_error", "joint 5's motor reports over-current (0xA)",
                          can_robot, {"--can-emulate-error", "5:0xA@0.5"});
    c.expected = safeState(2, "backend_error", "over-current");
    c.expected.exit_code = 1;
    cases.push_back(c);
  }
  {
    FaultCase c =
        canCase("can_corrupted_frames", "1 % of the replies with one bit flipped", can_robot,
                {"--can-emulate-corrupt", "0.01", "--can-emulate-after", "0.5"});
    // A flip in the id byte or a position jump beyond the velocity range is a malformed
    // reply (counted, a miss); one in the status byte reads as a motor error code and stops
    // the bus; one in a velocity or torque field passes for one tick. Seed 1: joint 4's
    // status byte at tick 515.
    c.expected = safeState(100, "backend_error", "error code");
    c.expected.exit_code = 1;
    cases.push_back(c);
  }

  // The log and the process.
  {
    FaultCase c;
    c.name = "log_disk_full";
    c.what = "the log goes to /dev/full: every write fails (ENOSPC)";
    c.kind = FaultCaseKind::kChildRun;
    c.inject_tick = 0;
    c.run_arguments = {"--robot", robot.name,           "--demo", "circle", "--duration",
                       "1.5",     "--stop-after-fault", "0.2"};
    c.log_path_override = "/dev/full";
    c.expected = safeState(300, "log_write_failed", "No space left on device");
    c.expected.log_complete = false;
    c.expected.exit_code = 1;
    cases.push_back(c);
  }
  {
    FaultCase c;
    c.name = "sigterm_mid_motion";
    c.what = "SIGTERM to `crisp run` 1 s into a figure-eight (real time)";
    c.kind = FaultCaseKind::kSigterm;
    c.run_arguments = {"--robot", robot.name, "--demo", "figure-eight", "--duration", "30"};
    c.signal_after_s = 1.0;
    c.expected.response = FaultResponse::kStop;
    c.expected.text = "signal";
    c.expected.exit_code = 0;
    // The default --stop-damping 0.5 s: the safe state's damping in every row from the
    // signal on, and the arm, moving at the signal, nearly at rest when the loop ends.
    c.expected.counters = {{"stopping_ticks", 450, 550},
                           {"speed_at_signal_rad_s", 0.02},
                           {"speed_at_stop_rad_s", 0, 0.005}};
    cases.push_back(c);
  }
  {
    FaultCase c;
    c.name = "loop_stall";
    c.what = "`crisp run` stopped for 100 ms (SIGSTOP, SIGCONT) in a circle (real time)";
    c.kind = FaultCaseKind::kStopped;
    // Twice the stall limit: the first tick after 100 ms stopped is about 100 ms late.
    c.run_arguments = {
        "--robot", robot.name,           "--demo", "circle", "--duration", "30", "--stall-limit",
        "0.05",    "--stop-after-fault", "0.2"};
    c.stopped_for_s = 0.1;
    // The first tick after SIGCONT, counted from the log's rows when the process stopped (the
    // log writer trails the loop by up to its flush interval).
    c.expected = safeState(300, "loop_stall", "stall limit");
    c.expected.exit_code = 1;
    cases.push_back(c);
  }
  if (session::ddsAvailable()) {
    FaultCase c;
    c.name = "second_instance";
    c.what = "a second `crisp run --dds` on the first one's namespace and domain";
    c.kind = FaultCaseKind::kSecondInstance;
    c.run_arguments = {"--robot", robot.name, "--demo", "circle", "--duration", "30"};
    c.expected.response = FaultResponse::kRefused;
    c.expected.text = "another robot already publishes";
    c.expected.exit_code = 1;
    c.expected.counters = {{"first_faults", 0, 0}};  // the first one runs on, undisturbed
    cases.push_back(c);
  }
  return cases;
}

FaultCaseResult runFaultCase(const FaultCase& fault_case, const CampaignContext& context,
                             const Model& model) {
  FaultCaseResult result;
  result.fault_case = fault_case;
  const auto begin = std::chrono::steady_clock::now();
  try {
    result.observed = fault_case.kind == FaultCaseKind::kLoop
                          ? runLoopCase(fault_case, context, model)
                      : fault_case.kind == FaultCaseKind::kSecondInstance
                          ? runSecondInstanceCase(fault_case, context)
                          : runChildCase(fault_case, context);
  } catch (const std::exception& e) {
    result.observed.error = e.what();
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  result.mismatches = checkOutcome(fault_case.expected, result.observed);
  return result;
}

}  // namespace crisp::cli
