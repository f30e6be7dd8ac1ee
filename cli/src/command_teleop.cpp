// crisp teleop LEADER FOLLOWER: leader/follower teleoperation with force feedback. Each arm
// runs in its own real-time loop; the leader's pose (or joints) streams into the follower's
// target mailbox at the stream rate, the follower's action on its environment is reflected
// to the leader. In simulation a virtual operator's hand drives the leader. The arms and
// their coupling are assembled and run by session::TeleopSession; this file parses the
// options and prints.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "command.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/session/gripper_summary.hpp"
#include "crisp/session/run_ticks.hpp"
#include "crisp/session/teleop_session.hpp"
#include "file_roles.hpp"
#include "recording_options.hpp"
#include "stop_signals.hpp"
#include "video_options.hpp"
#include "view_options.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;

constexpr double kLoopRate = 1000.0;

struct TeleopOptions {
  std::string leader, follower;
  std::string mode = "pose";
  double stream_rate = 30.0;
  bool no_feedforward = false;
  std::string force_feedback = "wrench";
  std::string feedback_source = "sensor";
  double duration = 0.0;
  std::string record;
  std::string plot;
  bool json = false;
  bool fast = false;
  std::string leader_preset = "gravity_compensation";
  std::string follower_preset;  // default: cartesian_impedance (pose), joint_impedance (joint)
  double feedback_gain = NAN, feedback_damping = NAN, feedback_deadband = NAN,
         feedback_max_torque = NAN;
  double nullspace_hold = 2.0;
  double scale = 1.0;
  std::string workspace_box;
  std::string operator_path = "circle";
  double operator_stiffness = 400.0;
  double operator_size = 0.1;
  double operator_period = 4.0;
  double press_depth = NAN;
  std::string scene;  // default: table with --operator press, else none
  double scene_distance = 0.1;
  double stop_after_fault = 1.0;
  double stop_damping = 0.5;
  std::string inject_fault;
  std::string realtime;
  int priority = 80;
  bool no_status = false;
  session::RecordingOptions recording;  // --record-episodes: the follower (crisp-record(1))
  std::string view;                     // --view [ADDRESS:]PORT: the follower (crisp-run(1))
  bool view_control = false;
  VideoOptions video;  // --video: a camera of the follower
};

// "fr3:sim" or "fr3:can:can0".
struct RobotSpec {
  std::string text, robot, backend, interface;
};

RobotSpec parseSpec(const std::string& text, const char* role) {
  RobotSpec spec;
  spec.text = text;
  const auto first = text.find(':');
  const auto bad = [&] {
    return UsageError(fmt::format(
        "{} '{}': expected ROBOT:sim or ROBOT:can:INTERFACE (e.g. fr3:sim; robots: crisp robots)",
        role, text));
  };
  if (first == std::string::npos || first == 0) throw bad();
  spec.robot = text.substr(0, first);
  const std::string rest = text.substr(first + 1);
  if (rest == "sim") {
    spec.backend = "sim";
  } else if (rest.rfind("can:", 0) == 0 && rest.size() > 4) {
    spec.backend = "can";
    spec.interface = rest.substr(4);
  } else {
    throw bad();
  }
  return spec;
}

Vector3d parseBox(const std::string& text) {
  if (text.empty()) return Vector3d::Constant(-1.0);
  const std::vector<double> v = parseVector(text, 3, "--workspace-box");
  for (double x : v)
    if (!(x >= 0.0)) throw UsageError("--workspace-box: half-sizes must be >= 0 m");
  return {v[0], v[1], v[2]};
}

// "leader@2.5" or "follower@1".
void parseInjectedFault(const std::string& text, session::TeleopConfig& config) {
  if (text.empty()) return;
  const auto at = text.find('@');
  const std::string side = text.substr(0, at);
  double seconds = -1.0;
  try {
    if (at != std::string::npos) seconds = std::stod(text.substr(at + 1));
  } catch (const std::exception&) {
  }
  if ((side != "leader" && side != "follower") || !(seconds >= 0.0))
    throw UsageError("--inject-fault: '" + text + "' is not leader@SECONDS or follower@SECONDS");
  config.inject_fault_side = side == "leader" ? teleop::Side::kLeader : teleop::Side::kFollower;
  config.inject_fault_at_s = seconds;
}

void validate(const TeleopOptions& o) {
  if (!(o.stream_rate >= 0.0 && o.stream_rate <= kLoopRate))
    throw UsageError(fmt::format("--stream-rate must be within 0..{} Hz (0: every tick), got {}",
                                 kLoopRate, o.stream_rate));
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration))
    throw UsageError("--duration must be >= 0 s (0: until Ctrl-C)");
  session::runTicks(o.duration, kLoopRate, "--duration");  // within a year, and a tick at least
  if (!(o.scale > 0.0) || !std::isfinite(o.scale)) throw UsageError("--scale must be > 0");
  if (!(o.operator_stiffness >= 0.0)) throw UsageError("--operator-stiffness must be >= 0 N/m");
  if (!(o.operator_size >= 0.0)) throw UsageError("--operator-size must be >= 0 m");
  if (!(o.operator_period > 0.0)) throw UsageError("--operator-period must be > 0 s");
  if (!(o.nullspace_hold >= 0.0)) throw UsageError("--nullspace-hold must be >= 0 Nm/rad");
  if (!(o.stop_after_fault >= 0.0)) throw UsageError("--stop-after-fault must be >= 0 s");
  if (!(o.stop_damping >= 0.0 && o.stop_damping <= 10.0))
    throw UsageError("--stop-damping must be within 0..10 s");
  if (!(o.scene_distance > 0.0)) throw UsageError("--scene-distance must be > 0 m");
  if (o.priority < 1 || o.priority > 99) throw UsageError("--priority must be within 1..99");
}

void printStatusLine(const loop::ControlLoop& leader, const loop::ControlLoop& follower,
                     const Transform& leader_start) {
  loop::TickRecord l, f;
  leader.latestState(l);
  follower.latestState(f);
  const Vector3d moved =
      Vector3d(l.ee_position[0], l.ee_position[1], l.ee_position[2]) - leader_start.translation;
  fmt::print(stderr,
             "\r  t {:8.3f} s   leader moved {:6.1f} mm   follower error {:6.2f} mm{}\x1b[K", f.t,
             moved.norm() * 1e3, f.position_error * 1e3,
             ((l.flags | f.flags) & loop::kLoopFlagFault) ? " [SAFE STATE]" : "");
  std::fflush(stderr);
}

void printTeleopSummary(const json& j) {
  const json& t = j["follower_tracking"];
  const json& s = j["stream"];
  const json& f = j["feedback_wrench"];
  fmt::print("crisp teleop: {} -> {} ({} mode, {}), {}\n", j["leader"]["spec"].get<std::string>(),
             j["follower"]["spec"].get<std::string>(), j["mode"].get<std::string>(),
             j["fast"].get<bool>() ? "as fast as possible" : "real time",
             j["operator"].is_null() ? std::string("no virtual operator")
                                     : "operator " + j["operator"]["path"].get<std::string>());
  fmt::print("  duration   {:.3f} s simulated, {:.3f} s wall, stopped by {}\n",
             j["duration_s"].get<double>(), j["wall_time_s"].get<double>(),
             j["stopped_by"].get<std::string>());
  fmt::print(
      "  tracking   follower position rms {:.2f} mm, max {:.2f} mm; rotation rms {:.4f} rad\n",
      t["position_rms_m"].get<double>() * 1e3, t["position_max_m"].get<double>() * 1e3,
      t["rotation_rms_rad"].get<double>());
  fmt::print("  stream     {:.1f} Hz ({} messages), latency {:.2f} ms\n",
             s["rate_hz"].get<double>(), s["messages"].get<std::uint64_t>(),
             s["latency_ms"].get<double>());
  fmt::print("  feedback   {} (k_fb {}), reflected force rms {:.2f} N, max {:.2f} N\n",
             f["mode"].get<std::string>(), f["gain"].get<double>(), f["rms_n"].get<double>(),
             f["max_n"].get<double>());
  fmt::print("  contact    follower force rms {:.2f} N, max {:.2f} N\n",
             j["contact"]["follower_force_rms_n"].get<double>(),
             j["contact"]["follower_force_max_n"].get<double>());
  if (!j["gripper"].is_null())
    fmt::print("  gripper    {}\n", session::followerGripperSummaryText(j["gripper"]));
  if (j["faults"].empty()) {
    fmt::print("  faults     none\n");
  } else {
    for (const json& fault : j["faults"])
      fmt::print("  FAULT      {} {} at {:.3f} s: {}\n", fault["robot"].get<std::string>(),
                 fault["reason"].get<std::string>(), fault["t"].get<double>(),
                 fault["detail"].get<std::string>());
    fmt::print("  safe state leader {}, follower {}\n",
               j["leader"]["safe_state"].get<bool>() ? "yes" : "no",
               j["follower"]["safe_state"].get<bool>() ? "yes" : "no");
  }
  if (!j["record"].is_null())
    fmt::print("  record     {}: {} rows\n", j["record"]["path"].get<std::string>(),
               j["record"]["rows"].get<std::uint64_t>());
  if (!j["plot"].is_null()) fmt::print("  plot       {}\n", j["plot"].get<std::string>());
}

// What the bridge measured: tracking, stream, feedback and contact.
void addCouplingResults(json& result, const teleop::TeleopStatistics& s, const TeleopOptions& o,
                        const std::string& scene, const control::FeedbackParameters& feedback,
                        double duration) {
  result["follower_tracking"] = {{"position_rms_m", s.tracking.positionRms()},
                                 {"position_max_m", s.tracking.position_max},
                                 {"rotation_rms_rad", s.tracking.rotationRms()},
                                 {"rotation_max_rad", s.tracking.rotation_max},
                                 {"samples", s.tracking.samples}};
  const double mean_latency =
      s.latency_samples > 0 ? s.latency_sum_s / static_cast<double>(s.latency_samples)
                            : 1.0 / kLoopRate;  // joint mode: taken at the follower's next tick
  result["stream"] = {
      {"rate_hz", duration > 0 ? static_cast<double>(s.stream_messages) / duration : 0.0},
      {"requested_rate_hz", o.stream_rate},
      {"messages", s.stream_messages},
      {"latency_ms", mean_latency * 1e3},
      {"latency_max_ms", (s.latency_samples > 0 ? s.latency_max_s : mean_latency) * 1e3},
      {"latency_measured", s.latency_samples > 0}};
  const auto rms = [&](double sum_sq) {
    return s.ticks > 0 ? std::sqrt(sum_sq / static_cast<double>(s.ticks)) : 0.0;
  };
  result["feedback_wrench"] = {
      {"mode", o.force_feedback},        {"source", o.feedback_source},
      {"gain", feedback.gain},           {"damping", feedback.damping},
      {"deadband", feedback.deadband},   {"max_torque_nm", feedback.max_torque},
      {"rms_n", rms(s.feedback_sum_sq)}, {"max_n", s.feedback_max}};
  result["contact"] = {{"scene", scene},
                       {"follower_force_rms_n", rms(s.contact_sum_sq)},
                       {"follower_force_max_n", s.contact_max}};
  result["gripper"] = session::followerGripperSummary(s);
}

json armJson(const session::TeleopArmReport& arm) {
  return {{"spec", arm.text},         {"robot", arm.robot},
          {"backend", arm.backend},   {"preset", arm.preset},
          {"ticks", arm.ticks},       {"safe_state", arm.safe_state},
          {"overruns", arm.overruns}, {"max_torque_step_nm", arm.max_torque_step}};
}

session::TeleopArm teleopArm(const std::string& text, const char* role) {
  const RobotSpec spec = parseSpec(text, role);
  session::TeleopArm arm;
  arm.text = text;
  session::RobotSelection selection;
  selection.robot = spec.robot;
  try {
    arm.robot = selection.resolve();
  } catch (const UsageError& e) {
    throw UsageError(fmt::format("{} '{}': {}", role, text, e.what()));
  }
  arm.backend = spec.backend == "can" ? session::BackendKind::kCan : session::BackendKind::kSim;
  arm.can_interface = spec.interface;
  return arm;
}

session::TeleopConfig teleopConfig(const TeleopOptions& o) {
  session::TeleopConfig c;
  c.leader = teleopArm(o.leader, "LEADER");
  c.follower = teleopArm(o.follower, "FOLLOWER");
  c.rate_hz = kLoopRate;
  c.joint_mode = o.mode == "joint";
  c.stream_rate_hz = o.stream_rate;
  c.feedforward = !o.no_feedforward;
  c.feedback_mode = o.force_feedback == "wrench"  ? control::FeedbackMode::kWrench
                    : o.force_feedback == "joint" ? control::FeedbackMode::kJoint
                                                  : control::FeedbackMode::kOff;
  c.feedback_source = o.feedback_source == "estimate" ? teleop::WrenchSource::kEstimate
                                                      : teleop::WrenchSource::kSensor;
  c.feedback_gain = o.feedback_gain;
  c.feedback_damping = o.feedback_damping;
  c.feedback_deadband = o.feedback_deadband;
  c.feedback_max_torque = o.feedback_max_torque;
  c.nullspace_hold = o.nullspace_hold;
  c.mapping.scale = o.scale;
  c.mapping.box_half_size = parseBox(o.workspace_box);
  c.operator_path = o.operator_path;
  c.operator_stiffness = o.operator_stiffness;
  c.operator_size = o.operator_size;
  c.operator_period = o.operator_period;
  c.press_depth = o.press_depth;
  c.scene = !o.scene.empty() ? o.scene : o.operator_path == "press" ? "table" : "none";
  c.scene_distance = o.scene_distance;
  c.duration_s = o.duration;
  c.stop_after_fault_s = o.stop_after_fault;
  c.stop_damping_s = o.stop_damping;
  parseInjectedFault(o.inject_fault, c);
  c.realtime.mode = parseRealtimeMode(o.realtime);
  c.realtime.priority = o.priority;
  c.fast = o.fast;
  c.leader_preset = o.leader_preset;
  c.follower_preset = o.follower_preset;
  c.record_path = o.record;
  c.plot_path = o.plot;
  c.recording = o.recording;
  if (!o.view.empty()) c.view = viewChoice(o.view, o.view_control);
  c.video = videoChoice(o.video);
  return c;
}

int teleopCommand(const TeleopOptions& o) {
  validate(o);
  refuseOutputsOverInputs({{"--leader-preset", o.leader_preset},
                           {"--follower-preset", o.follower_preset},
                           {"--operator", o.operator_path},
                           {"--commands", o.recording.commands}},
                          {{"--record", o.record}, {"--plot", o.plot}, {"--video", o.video.path}});
  const session::TeleopConfig config = teleopConfig(o);
  if (config.follower.backend == session::BackendKind::kCan && o.force_feedback != "off")
    std::cerr << "crisp teleop: warning: " << o.follower
              << " reports neither an F/T wrench nor an external torque estimate: nothing will "
                 "be reflected to the leader\n";
  session::TeleopSession teleop(config);
  if (config.view) std::cerr << "crisp teleop: view at " << teleop.viewUrl() << "\n";

  StopSignals signals;
  for (const std::string& problem : teleop.start())
    std::cerr << "crisp teleop: warning: " << problem << "\n";
  const bool status = !o.no_status && !o.json && isatty(STDERR_FILENO);
  bool damping = false;
  while (teleop.supervise()) {
    const int received = signals.received();
    if (received >= 1 && !damping) {
      damping = true;
      teleop.requestDampedStop("signal");
    }
    if (received >= 2) teleop.requestStop("signal");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (status)
      printStatusLine(teleop.leaderLoop(), teleop.followerLoop(), teleop.leaderStartPose());
  }
  const session::TeleopReport& report = teleop.finish();
  if (status) fmt::print(stderr, "\n");
  signals.restoreDefaults();

  json faults = json::array();
  for (const session::TeleopFaultReport& f : report.faults)
    faults.push_back({{"robot", f.robot},
                      {"reason", f.reason},
                      {"tick", f.tick},
                      {"t", f.t},
                      {"detail", f.detail}});
  const teleop::TeleopStatistics& s = report.coupling;
  json result;
  result["leader"] = armJson(report.leader);
  result["follower"] = armJson(report.follower);
  result["mode"] = o.mode;
  result["fast"] = o.fast;
  result["duration_s"] = report.duration_s;
  result["wall_time_s"] = report.wall_time_s;
  result["stopped_by"] = report.stopped_by;
  addCouplingResults(result, s, o, config.scene, report.feedback, report.duration_s);
  result["operator"] = report.has_operator ? json{{"path", o.operator_path},
                                                  {"stiffness_n_per_m", o.operator_stiffness},
                                                  {"hand_force_max_n", s.hand_max}}
                                           : json(nullptr);
  result["faults"] = faults;
  result["record"] = nullptr;
  result["plot"] = nullptr;
  if (!report.record_path.empty())
    result["record"] = {
        {"path", report.record_path}, {"rows", report.record_rows}, {"dropped", s.record_drops}};
  if (s.record_drops > 0)
    std::cerr << "crisp teleop: warning: the recording lost " << s.record_drops << " rows\n";
  if (!report.plot_path.empty()) result["plot"] = report.plot_path;
  if (!report.recording.is_null()) result["recording"] = report.recording;
  if (!report.view.is_null()) result["view"] = report.view;
  if (!report.video.is_null()) result["video"] = report.video;
  if (o.json) {
    printJson(result);
  } else {
    printTeleopSummary(result);
    if (!report.recording.is_null()) printRecordingSummary(report.recording);
    if (!report.video.is_null()) printVideoSummary(report.video);
  }
  return report.failed() ? kExitFailure : 0;
}

}  // namespace

void addTeleopCommand(CLI::App& app, int& exit_code, const session::RecordingOptions* recording) {
  auto* command = app.add_subcommand(
      "teleop",
      "Leader/follower teleoperation with force feedback (simulation: a virtual operator)");
  auto options = std::make_shared<TeleopOptions>();
  command
      ->add_option("LEADER", options->leader,
                   "Leader arm: ROBOT:sim or ROBOT:can:INTERFACE (e.g. fr3:sim)")
      ->required();
  command
      ->add_option("FOLLOWER", options->follower, "Follower arm: ROBOT:sim or ROBOT:can:INTERFACE")
      ->required();
  command
      ->add_option("--mode", options->mode,
                   "pose: follower tracks the leader's end effector (default); joint: its joints")
      ->check(CLI::IsMember({"pose", "joint"}));
  command->add_option(
      "--stream-rate", options->stream_rate,
      "Rate the leader's pose reaches the follower (Hz, default 30; 0: every tick)");
  command->add_flag("--no-feedforward", options->no_feedforward,
                    "Pose mode: the follower's law without the leader's velocity (the paper's), "
                    "as its preset says");
  command
      ->add_option("--force-feedback", options->force_feedback,
                   "Reflect the follower's wrench (default), joint torques, or off")
      ->check(CLI::IsMember({"wrench", "joint", "off"}));
  command->add_option("--duration", options->duration,
                      "Seconds of loop time to run (default 0: until Ctrl-C)");
  command->add_option("--record", options->record,
                      "Write both arms, targets and feedback to this CSV, one row per tick");
  command->add_option("--plot", options->plot,
                      "Write an SVG of the follower's target and position (x, y, z) over time "
                      "and the feedback force");
  command->add_flag("--json", options->json, "Print the summary as one JSON object");
  command->add_flag("--fast", options->fast, "Simulate as fast as possible, not in real time");
  command->add_option("--leader-preset", options->leader_preset,
                      "Leader controller preset (default gravity_compensation)");
  command->add_option("--follower-preset", options->follower_preset,
                      "Follower preset (default cartesian_impedance; joint mode: joint_impedance)");
  command
      ->add_option("--feedback-source", options->feedback_source,
                   "Follower wrench from its F/T sensor (sensor, default) or estimated from "
                   "its external joint torques (estimate)")
      ->check(CLI::IsMember({"sensor", "estimate"}));
  command->add_option("--feedback-gain", options->feedback_gain,
                      "k_fb: fraction of the follower's wrench reflected (default 0.6)");
  command->add_option("--feedback-damping", options->feedback_damping,
                      "kd of the feedback term on the leader (Nm s/rad, default 0.1)");
  command->add_option("--feedback-deadband", options->feedback_deadband,
                      "Follower force (N) or torque (Nm) below which nothing is reflected "
                      "(default 0.1)");
  command->add_option("--feedback-max-torque", options->feedback_max_torque,
                      "Clamp of the feedback torque per leader joint (Nm, default 10)");
  command->add_option("--nullspace-hold", options->nullspace_hold,
                      "Leader nullspace stiffness toward its start joints (Nm/rad, default 2)");
  command->add_option("--scale", options->scale,
                      "Pose mode: follower metres per leader metre (default 1)");
  command->add_option("--workspace-box", options->workspace_box,
                      "Pose mode: keep the follower target within HX,HY,HZ metres of its start");
  command
      ->add_option("--operator", options->operator_path,
                   "Sim: virtual operator path: circle (default), line, pick-place, press, none")
      ->check(CLI::IsMember({"circle", "line", "pick-place", "press", "none"}));
  command->add_option("--operator-stiffness", options->operator_stiffness,
                      "Sim: stiffness of the operator's hand (N/m, default 400)");
  command->add_option("--operator-size", options->operator_size,
                      "Sim: circle radius, line half-length, pick-place lift (m, default 0.1)");
  command->add_option("--operator-period", options->operator_period,
                      "Sim: seconds per circle or line stroke (default 4)");
  command->add_option("--press-depth", options->press_depth,
                      "Sim: how far the press path pushes (m, default scene distance + 0.1)");
  command
      ->add_option("--scene", options->scene,
                   "Sim: the follower's scene: none, floor, table, table-cube or wall "
                   "(default table with --operator press, else none)")
      ->check(CLI::IsMember({"none", "floor", "table", "table-cube", "wall"}));
  command->add_option("--scene-distance", options->scene_distance,
                      "Sim: table or wall distance from the follower's start (m, default 0.1)");
  command->add_option("--stop-after-fault", options->stop_after_fault,
                      "Seconds in the safe state after a fault before stopping (default 1)");
  command->add_option("--stop-damping", options->stop_damping,
                      "On SIGINT/SIGTERM: seconds of both arms' safe-state damping before "
                      "stopping (default 0.5; 0: stop at once; a second signal stops at once)");
  command->add_option("--inject-fault", options->inject_fault,
                      "Test: fault one arm at a time, leader@SECONDS or follower@SECONDS");
  auto* realtime =
      command
          ->add_option("--realtime", options->realtime,
                       "SCHED_FIFO and mlockall for both loops: try (warn) or require (fail)")
          ->expected(0, 1)
          ->type_name("[=try|require]")
          ->check(CLI::IsMember({"try", "require"}));
  command->add_option("--priority", options->priority,
                      "SCHED_FIFO priority with --realtime (1..99, default 80)");
  command->add_flag("--no-status", options->no_status, "No live status line on the terminal");
  addViewOptions(*command, options->view, options->view_control);
  addVideoOptions(*command, options->video);
  if (recording != nullptr) {
    options->recording = *recording;
  } else {
    addRecordingOptions(*command, options->recording);
  }
  command->callback([options, realtime, &exit_code] {
    if (realtime->count() > 0 && options->realtime.empty()) options->realtime = "try";
    exit_code = teleopCommand(*options);
  });
}

}  // namespace crisp::cli
