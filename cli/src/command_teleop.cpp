// crisp teleop LEADER FOLLOWER: leader/follower teleoperation with force feedback. Each arm
// runs in its own real-time loop; the leader's pose (or joints) streams into the follower's
// target mailbox at the stream rate, the follower's action on its environment is reflected
// to the leader. In simulation a virtual operator's hand drives the leader.
#include <fmt/core.h>
#include <pthread.h>
#include <signal.h>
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
#include "crisp/algorithms/algorithms.hpp"
#include "crisp/can/can_config.hpp"
#include "crisp/can/can_error.hpp"
#include "crisp/can/can_run_options.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/signals_blocked.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "crisp/sim/plant_hand.hpp"
#include "crisp/teleop/contact_tap.hpp"
#include "crisp/teleop/coupled_backend.hpp"
#include "crisp/teleop/leader_law.hpp"
#include "crisp/teleop/lockstep.hpp"
#include "crisp/teleop/record_writer.hpp"
#include "crisp/teleop/teleop_bridge.hpp"
#include "crisp/teleop/teleop_plot.hpp"
#include "crisp/teleop/virtual_operator.hpp"
#include "episode_recording.hpp"
#include "robot_catalog.hpp"
#include "robot_plant.hpp"

namespace crisp::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// SIGINT and SIGTERM received, counted by the handler; the main thread acts on them: the
// first starts a damped stop of both arms, the second stops them at once.
std::atomic<int> g_teleop_stop_signals{0};
static_assert(std::atomic<int>::is_always_lock_free);  // async-signal-safe
extern "C" void onTeleopSignal(int) { g_teleop_stop_signals.fetch_add(1); }

constexpr double kLoopRate = 1000.0;
constexpr std::size_t kRecordCapacity = 1u << 13;
constexpr int kPlotEvery = 10;  // the plot shows every 10th tick (100 points a second)

struct TeleopOptions {
  std::string leader, follower;
  std::string mode = "pose";
  double stream_rate = 30.0;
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
  RecordingOptions recording;  // --record-episodes: the follower (crisp-record(1))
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

// One arm: its description, model, controller and backend (the MuJoCo plant or the CAN bus).
struct Arm {
  RobotSpec spec;
  RobotDescription robot;
  std::unique_ptr<Model> model;
  std::string preset_name;
  control::ControllerParameters parameters;
  control::Controller controller;
  VectorX home;
  Transform start_pose;
  std::unique_ptr<loop::Backend> backend;
  sim::MujocoPlant* sim = nullptr;  // the backend, when it is the simulator
  can::CanRunOptions can_options;
  std::optional<can::CanConfig> can_config;
  loop::SafetyConfig safety;
};

control::ControllerParameters presetOf(const RobotDescription& robot, const Model& model,
                                       const std::string& name, const char* option) {
  const fs::path directory = fs::path(robot.preset_path).parent_path();
  const std::vector<std::string> known = presets::availablePresets(directory.string());
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw UsageError(fmt::format("{}: unknown preset '{}' for {}; available: {}", option, name,
                                 robot.name, list.empty() ? "none" : list));
  }
  return presets::loadRobotPreset(directory.string(), name, model).parameters;
}

sim::PlantOptions plantOptionsOf(const Arm& arm, const std::string& scene, double distance,
                                 bool fast) {
  sim::PlantOptions plant =
      robotPlantOptions(arm.robot, *arm.model, arm.home, 1.0 / kLoopRate, /*plant_friction=*/true);
  plant.scene = scene;
  plant.scene_distance = distance;
  plant.free_running = fast;
  return plant;
}

void loadArm(Arm& arm, const std::string& spec_text, const char* role) {
  arm.spec = parseSpec(spec_text, role);
  RobotSelection selection;
  selection.robot = arm.spec.robot;
  try {
    arm.robot = selection.resolve();
  } catch (const UsageError& e) {
    throw UsageError(fmt::format("{} '{}': {}", role, spec_text, e.what()));
  }
  arm.model = std::make_unique<Model>(arm.robot.loadModel());
  if (arm.spec.backend == "can") {
    if (arm.robot.preset_path.empty() || !can::hasCanConfig(arm.robot.preset_path))
      throw UsageError(
          fmt::format("{} '{}': robot {} has no CAN joint map (a `can:` block in its preset; see "
                      "crisp-can(1)); robots with one: fr3_can_testarm",
                      role, spec_text, arm.robot.name));
    arm.can_options.interfaces = {arm.spec.interface};
    try {
      arm.can_config = can::applyRunOptions(can::loadCanConfig(arm.robot.preset_path),
                                            arm.can_options, 1.0 / kLoopRate);
    } catch (const can::CanError& e) {
      throw UsageError(fmt::format("{} '{}': {}", role, spec_text, e.what()));
    }
  } else if (arm.robot.mjcf_path.empty()) {
    throw UsageError(fmt::format("{} '{}': {} has no MuJoCo model for the sim backend", role,
                                 spec_text, arm.robot.name));
  }
  arm.home = homeConfiguration(arm.robot, *arm.model);
  Data data(*arm.model);
  arm.start_pose = framePose(*arm.model, data, arm.home, arm.model->end_effector);
  arm.safety = robotSafetyConfig(arm.robot, *arm.model);
}

Vector3d parseBox(const std::string& text) {
  if (text.empty()) return Vector3d::Constant(-1.0);
  const std::vector<double> v = parseVector(text, 3, "--workspace-box");
  for (double x : v)
    if (!(x >= 0.0)) throw UsageError("--workspace-box: half-sizes must be >= 0 m");
  return {v[0], v[1], v[2]};
}

// "leader@2.5" or "follower@1".
void parseInjectedFault(const std::string& text, teleop::BridgeConfig& bridge) {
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
  bridge.inject_fault_side = side == "leader" ? teleop::Side::kLeader : teleop::Side::kFollower;
  bridge.inject_fault_at_s = seconds;
}

void validate(const TeleopOptions& o) {
  if (!(o.stream_rate >= 0.0 && o.stream_rate <= kLoopRate))
    throw UsageError(fmt::format("--stream-rate must be within 0..{} Hz (0: every tick), got {}",
                                 kLoopRate, o.stream_rate));
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration))
    throw UsageError("--duration must be >= 0 s (0: until Ctrl-C)");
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

// On CAN the controller's torque limit is the smaller of the model's and the motor's.
void applyMotorLimits(const Arm& arm, control::ControllerParameters& parameters) {
  if (!arm.can_config) return;
  const int n = arm.model->dof();
  VectorX limits(n);
  for (int i = 0; i < n; ++i) limits[i] = arm.model->joints[i].limits.effort;
  if (parameters.torque_limit.size() == n) limits = parameters.torque_limit;
  parameters.torque_limit = can::smallerTorqueLimits(limits, *arm.can_config);
}

// The backend of an arm: the simulator (the follower with the scene) or the CAN bus.
void makeBackend(Arm& arm, const std::string& scene, double scene_distance, bool fast) {
  if (arm.spec.backend == "sim") {
    auto plant = std::make_unique<sim::MujocoPlant>(
        arm.robot.mjcf_path, *arm.model, plantOptionsOf(arm, scene, scene_distance, fast));
    arm.sim = plant.get();
    arm.backend = std::move(plant);
  } else {
    // A missing interface or kernel support is a failure (exit 1), not bad usage.
    arm.backend = can::makeRunCanBackend(*arm.can_config, arm.can_options, nullptr, false);
  }
  loop::BackendState initial;
  initial.q = arm.home;
  initial.qd = VectorX::Zero(arm.model->dof());
  arm.backend->start(initial);
}

// The leader: hand guiding (its preset, gravity compensation by default) with a weak
// nullspace hold and the feedback term.
control::ControllerParameters leaderParameters(const TeleopOptions& o, const Arm& leader) {
  control::ControllerParameters p =
      presetOf(leader.robot, *leader.model, o.leader_preset, "--leader-preset");
  applyMotorLimits(leader, p);
  const int n = leader.model->dof();
  p.nullspace.stiffness = VectorX::Constant(n, o.nullspace_hold);
  p.nullspace.damping = VectorX::Constant(n, -1.0);  // critical
  control::FeedbackParameters& f = p.feedback;
  f.mode = o.force_feedback == "wrench"  ? control::FeedbackMode::kWrench
           : o.force_feedback == "joint" ? control::FeedbackMode::kJoint
                                         : control::FeedbackMode::kOff;
  if (!std::isnan(o.feedback_gain)) f.gain = o.feedback_gain;
  if (!std::isnan(o.feedback_damping)) f.damping = o.feedback_damping;
  if (!std::isnan(o.feedback_deadband)) f.deadband = o.feedback_deadband;
  if (!std::isnan(o.feedback_max_torque)) f.max_torque = o.feedback_max_torque;
  try {
    control::validateParameters(p, *leader.model);
  } catch (const control::ParameterError& e) {
    throw UsageError(std::string("leader controller: ") + e.what());
  }
  return p;
}

void installTeleopStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onTeleopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // a second Ctrl-C is counted too: it ends the damped stop
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

json armJson(const Arm& arm, const loop::ControlLoop& loop, const char* role, json& faults) {
  const loop::LoopStatistics& s = loop.statistics();
  loop::TickRecord last;
  loop.latestState(last);
  for (int i = 0; i < s.fault_count; ++i) {
    const loop::FaultEvent& f = s.faults[i];
    faults.push_back(
        {{"robot", role},
         {"reason", loop::faultReasonName(f.reason)},
         {"tick", f.tick},
         {"t", f.t},
         {"detail", loop::describeFault(f, *arm.model, arm.safety.joint_limit_margin)}});
  }
  return {{"spec", arm.spec.text},
          {"robot", arm.robot.name},
          {"backend", arm.backend->name()},
          {"preset", arm.preset_name},
          {"ticks", s.ticks},
          {"safe_state", (last.flags & loop::kLoopFlagFault) != 0},
          {"overruns", s.overruns},
          {"max_torque_step_nm", s.max_torque_step}};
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
                        const control::FeedbackParameters& feedback, double duration) {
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
  result["contact"] = {{"scene", o.scene},
                       {"follower_force_rms_n", rms(s.contact_sum_sq)},
                       {"follower_force_max_n", s.contact_max}};
}

int teleopCommand(TeleopOptions o) {
  validate(o);
  teleop::BridgeConfig bridge_config;
  parseInjectedFault(o.inject_fault, bridge_config);
  Arm leader, follower;
  loadArm(leader, o.leader, "LEADER");
  loadArm(follower, o.follower, "FOLLOWER");
  const bool joint_mode = o.mode == "joint";
  if (joint_mode && leader.robot.name != follower.robot.name)
    throw UsageError(
        fmt::format("--mode joint needs the same robot on both sides ({} and {}); "
                    "use --mode pose",
                    leader.robot.name, follower.robot.name));
  if (o.force_feedback == "joint" && leader.model->dof() != follower.model->dof())
    throw UsageError("--force-feedback joint needs arms with the same joints; use wrench");
  if (follower.spec.backend == "can" && o.force_feedback != "off")
    std::cerr << "crisp teleop: warning: " << follower.spec.text
              << " reports neither an F/T wrench nor an external torque estimate: nothing will "
                 "be reflected to the leader\n";
  if (o.fast && (leader.spec.backend != "sim" || follower.spec.backend != "sim"))
    throw UsageError("--fast needs both arms in simulation (ROBOT:sim)");
  const bool has_operator = o.operator_path != "none" && leader.spec.backend == "sim";
  if (o.scene.empty()) o.scene = o.operator_path == "press" ? "table" : "none";

  // Controllers.
  leader.preset_name = o.leader_preset;
  leader.parameters = leaderParameters(o, leader);
  leader.controller.configure(*leader.model, leader.parameters);
  follower.preset_name = !o.follower_preset.empty() ? o.follower_preset
                         : joint_mode               ? "joint_impedance"
                                                    : "cartesian_impedance";
  follower.parameters =
      presetOf(follower.robot, *follower.model, follower.preset_name, "--follower-preset");
  applyMotorLimits(follower, follower.parameters);
  follower.controller.configure(*follower.model, follower.parameters);

  // Backends: the follower meets the scene, the leader is in free space (held by the hand).
  makeBackend(leader, "none", 0.1, o.fast);
  makeBackend(follower, o.scene, o.scene_distance, o.fast);

  // The virtual operator.
  std::unique_ptr<teleop::VirtualOperator> op;
  std::unique_ptr<sim::PlantHand> hand;
  if (has_operator) {  // only with a simulated leader: on CAN a person guides it
    teleop::OperatorConfig oc;
    try {
      oc.path = teleop::parseOperatorPath(o.operator_path);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--operator: ") + e.what());
    }
    oc.stiffness = o.operator_stiffness;
    oc.damping = 2.0 * std::sqrt(o.operator_stiffness * 2.0);  // about critical for ~2 kg
    oc.size = o.operator_size;
    oc.period = o.operator_period;
    oc.press_depth = std::isnan(o.press_depth) ? o.scene_distance + 0.1 : o.press_depth;
    if (o.scene == "wall") {
      // Towards the wall: away from the base, horizontally.
      Vector3d out = leader.start_pose.translation;
      out.z() = 0.0;
      oc.press_direction = out.norm() > 1e-6 ? Vector3d(out.normalized()) : Vector3d::UnitX();
    }
    op = std::make_unique<teleop::VirtualOperator>(oc, leader.start_pose);
    hand = std::make_unique<sim::PlantHand>(*leader.sim);
  }

  // Coupling.
  bridge_config.mode = joint_mode ? teleop::TeleopMode::kJoint : teleop::TeleopMode::kPose;
  bridge_config.stream_rate_hz = o.stream_rate;
  bridge_config.period_s = 1.0 / kLoopRate;
  bridge_config.feedback = leader.parameters.feedback;
  bridge_config.wrench_source = o.feedback_source == "estimate" ? teleop::WrenchSource::kEstimate
                                                                : teleop::WrenchSource::kSensor;
  bridge_config.mapping.scale = o.scale;
  bridge_config.mapping.box_half_size = parseBox(o.workspace_box);
  bridge_config.wait_for_record_space = o.fast;  // no deadline: keep every row
  std::unique_ptr<loop::SpscRing<teleop::TeleopRecord>> ring;
  if (!o.record.empty() || !o.plot.empty())
    ring = std::make_unique<loop::SpscRing<teleop::TeleopRecord>>(kRecordCapacity);
  loop::ControllerLaw leader_controller_law(leader.controller);
  teleop::LeaderLaw leader_law(leader_controller_law);
  loop::ControllerLaw follower_law(follower.controller);
  teleop::ContactTap contact;
  teleop::TeleopBridge bridge(bridge_config, *leader.model, *follower.model, leader.start_pose,
                              follower.start_pose, leader_law, contact, op.get(), hand.get(),
                              ring.get());
  std::unique_ptr<teleop::Lockstep> lockstep;
  if (o.fast) lockstep = std::make_unique<teleop::Lockstep>();
  teleop::CoupledBackend leader_backend(*leader.backend, &bridge, lockstep.get(), 0);
  teleop::CoupledBackend follower_backend(*follower.backend, &contact, lockstep.get(), 1);

  const loop::RealtimeMode realtime_mode = o.realtime.empty()        ? loop::RealtimeMode::kOff
                                           : o.realtime == "require" ? loop::RealtimeMode::kRequire
                                                                     : loop::RealtimeMode::kTry;
  const auto loopConfig = [&](const Arm& arm) {
    loop::LoopConfig config;
    config.rate_hz = kLoopRate;
    config.max_ticks = static_cast<std::uint64_t>(std::llround(o.duration * kLoopRate));
    config.safety = arm.safety;
    config.realtime.mode = realtime_mode;
    config.realtime.priority = o.priority;
    config.stop_after_fault_s = o.stop_after_fault;
    config.stop_damping_s = o.stop_damping;
    // A slow stream must not trip the follower's hold between two targets.
    if (o.stream_rate > 0.0)
      for (const loop::TargetKind kind : {loop::TargetKind::kPose, loop::TargetKind::kJoint})
        config.watchdog.timeout_s[static_cast<int>(kind)] =
            std::max(config.watchdog.timeout_s[static_cast<int>(kind)], 3.0 / o.stream_rate);
    if (&arm == &follower) configureRecording(o.recording, config);
    return config;
  };
  loop::ControlLoop leader_loop(*leader.model, leader_backend, leader_law, loopConfig(leader));
  loop::ControlLoop follower_loop(*follower.model, follower_backend, follower_law,
                                  loopConfig(follower));
  bridge.connect(leader_loop, follower_loop);
  const std::unique_ptr<EpisodeRecording> recording =
      EpisodeRecording::open(o.recording, follower_loop,
                             {"teleop",
                              follower.robot.name,
                              follower.preset_name,
                              follower.backend->name(),
                              kLoopRate,
                              &follower.parameters,
                              follower.model.get(),
                              {{"leader", o.leader}, {"follower", o.follower}, {"mode", o.mode}}},
                             false, [&leader_loop, &follower_loop] {
                               leader_loop.requestStop();
                               follower_loop.requestStop();
                             });

  std::unique_ptr<teleop::RecordWriter> writer;
  if (ring)
    writer =
        std::make_unique<teleop::RecordWriter>(o.record, leader.model->dof(), follower.model->dof(),
                                               *ring, o.plot.empty() ? 0 : kPlotEvery);

  g_teleop_stop_signals.store(0);
  installTeleopStopHandlers();
  std::vector<std::string> problems;
  {
    loop::SignalsBlocked blocked;  // the threads started here leave signals to this one
    if (writer) writer->start();
    if (recording) recording->start();
    // The follower first: the leader's bridge streams into it from its first tick.
    try {
      for (const std::string& p : follower_loop.start().problems)
        problems.push_back("follower: " + p);
    } catch (...) {
      if (lockstep) lockstep->leave(1);
      throw;
    }
    try {
      for (const std::string& p : leader_loop.start().problems) problems.push_back("leader: " + p);
    } catch (...) {
      if (lockstep) lockstep->leave(0);
      follower_loop.requestStop();
      throw;
    }
  }
  for (const std::string& problem : problems)
    std::cerr << "crisp teleop: warning: " << problem << "\n";

  const bool status = !o.no_status && !o.json && isatty(STDERR_FILENO);
  const auto wall_start = std::chrono::steady_clock::now();
  bool by_signal = false;
  while (leader_loop.running() || follower_loop.running()) {
    const int stop_signals = g_teleop_stop_signals.load();
    if (stop_signals >= 1 && !by_signal) {
      by_signal = true;
      leader_loop.requestDampedStop();
      follower_loop.requestDampedStop();
    }
    if (stop_signals >= 2) {
      leader_loop.requestStop();
      follower_loop.requestStop();
    }
    // The bridge spreads a fault while the leader ticks; a loop that ended at its fault tick
    // (--stop-after-fault 0) is caught here. Statistics are final once a loop has finished.
    if (!leader_loop.running() && leader_loop.statistics().faulted()) follower_loop.requestFault();
    if (!follower_loop.running() && follower_loop.statistics().faulted())
      leader_loop.requestFault();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (status) printStatusLine(leader_loop, follower_loop, leader.start_pose);
  }
  leader_loop.join();
  follower_loop.join();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (status) fmt::print(stderr, "\n");
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);

  const teleop::TeleopStatistics& s = bridge.statistics();
  const double duration = static_cast<double>(leader_loop.statistics().ticks) / kLoopRate;
  json faults = json::array();
  json result;
  result["leader"] = armJson(leader, leader_loop, "leader", faults);
  result["follower"] = armJson(follower, follower_loop, "follower", faults);
  const bool faulted = !faults.empty();
  result["mode"] = o.mode;
  result["fast"] = o.fast;
  result["duration_s"] = duration;
  result["wall_time_s"] = wall;
  result["stopped_by"] = by_signal ? "signal" : faulted ? "fault" : "duration";
  addCouplingResults(result, s, o, leader.parameters.feedback, duration);
  result["operator"] = has_operator ? json{{"path", o.operator_path},
                                           {"stiffness_n_per_m", o.operator_stiffness},
                                           {"hand_force_max_n", s.hand_max}}
                                    : json(nullptr);
  result["faults"] = faults;
  result["record"] = nullptr;
  result["plot"] = nullptr;
  if (writer) {
    const std::uint64_t rows = writer->finish();
    if (!o.record.empty())
      result["record"] = {{"path", o.record}, {"rows", rows}, {"dropped", s.record_drops}};
    if (s.record_drops > 0)
      std::cerr << "crisp teleop: warning: the recording lost " << s.record_drops << " rows\n";
    if (!o.plot.empty()) {
      teleop::writeTeleopPlot(o.plot, writer->kept());
      result["plot"] = o.plot;
    }
  }
  if (recording) result["recording"] = recording->finish();
  if (o.json) {
    printJson(result);
  } else {
    printTeleopSummary(result);
    if (recording) printRecordingSummary(result["recording"]);
  }
  return faulted || (recording && recording->failed()) ? kExitFailure : 0;
}

}  // namespace

void addTeleopCommand(CLI::App& app, int& exit_code) {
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
                   "Sim: the follower's scene: none, floor, table or wall "
                   "(default table with --operator press, else none)")
      ->check(CLI::IsMember({"none", "floor", "table", "wall"}));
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
  addRecordingOptions(*command, options->recording);
  command->callback([options, realtime, &exit_code] {
    if (realtime->count() > 0 && options->realtime.empty()) options->realtime = "try";
    exit_code = teleopCommand(*options);
  });
}

}  // namespace crisp::cli
