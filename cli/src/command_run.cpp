// crisp run: the controller in its real-time loop, on the MuJoCo plant or CAN motors,
// tracking a held pose, scripted targets, a demo pattern, targets streamed on stdin or over
// DDS; with a log CSV, a live status line and a summary of tracking and loop timing. The
// robot is assembled and run by the composition layer (session/); this file parses the
// options and prints.
#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "command.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/session/gripper_summary.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/run_session.hpp"
#include "crisp/session/run_ticks.hpp"
#include "file_roles.hpp"
#include "pick_and_place_summary.hpp"
#include "recording_options.hpp"
#include "robot_options.hpp"
#include "stop_signals.hpp"
#include "video_options.hpp"
#include "view_options.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;

struct RunOptions {
  session::RobotSelection robot;
  std::string backend = "sim";
  session::ParameterChoice parameters;
  double rate = 1000.0;
  bool fast = false;
  double limit_margin = 0.05;
  double stall_limit = 0.0;  // 0: the preset's or the backend's default
  const CLI::Option* stall_limit_option = nullptr;
  session::SimulatorChoice sim;
  bool no_plant_friction = false;
  session::CanChoice can;                       // --backend can
  std::vector<const CLI::Option*> can_options;  // given only with --backend can
  double duration = 0.0;
  std::string targets;
  std::string demo;
  double target_rate = 10.0;
  std::string log;
  bool json = false;
  std::string realtime;
  int priority = 80;
  int cpu = -1;
  std::string watchdog;
  double stop_after_fault = 1.0;
  double stop_damping = 0.5;
  bool no_status = false;
  double memory_interval = 60.0;  // s of loop time between RSS samples in the summary
  bool dds = false;
  session::DdsChoice dds_choice;                    // --dds (crisp-run(1), DDS)
  std::vector<const CLI::Option*> network_options;  // --namespace, --domain, --dds-interface
  session::RecordingOptions recording;              // --record-episodes (crisp-record(1))
  std::string view;                                 // --view [ADDRESS:]PORT (crisp-run(1), VIEW)
  bool view_control = false;
  VideoOptions video;  // --video, --video-camera (crisp-run(1), VIDEO)
};

// "0.5" (every kind) or "pose=0.2,joint=0.5,wrench=0.1,stiffness=1" (the kinds named).
loop::WatchdogConfig parseWatchdog(const std::string& text) {
  loop::WatchdogConfig config;
  if (text.empty()) return config;
  const auto seconds = [&](const std::string& value) {
    try {
      std::size_t used = 0;
      const double s = std::stod(value, &used);
      if (used == value.size() && std::isfinite(s) && s >= 0.0) return s;
    } catch (const std::exception&) {
    }
    throw UsageError("--watchdog: '" + value + "' is not a timeout in seconds (>= 0; 0: off)");
  };
  if (text.find('=') == std::string::npos) {
    config.timeout_s.fill(seconds(text));
    return config;
  }
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const auto equals = item.find('=');
    const std::string kind = item.substr(0, equals);
    int index = -1;
    for (int k = 0; k < loop::kTargetKinds; ++k)
      if (kind == loop::targetKindName(static_cast<loop::TargetKind>(k))) index = k;
    if (equals == std::string::npos || index < 0)
      throw UsageError("--watchdog: '" + item +
                       "' is not KIND=SECONDS with KIND pose, joint, wrench or stiffness");
    config.timeout_s[index] = seconds(item.substr(equals + 1));
  }
  return config;
}

std::string flagsText(std::uint32_t flags) {
  std::string text;
  if (flags & loop::kLoopFlagFault) text += " [SAFE STATE]";
  if (flags & loop::kLoopFlagStopping) text += " [stopping]";
  if (flags & loop::kLoopFlagHardLimit) text += " [hard limit]";
  if (flags & loop::kLoopFlagWatchdogPose) text += " [hold pose]";
  if (flags & loop::kLoopFlagWatchdogJoint) text += " [hold joints]";
  if (flags & control::kFlagTorqueClamped) text += " [torque limit]";
  if (flags & control::kFlagErrorClipped) text += " [error clipped]";
  return text;
}

void printStatusLine(const loop::TickRecord& r) {
  double tau_max = 0.0;
  for (int i = 0; i < r.dof; ++i) tau_max = std::max(tau_max, std::abs(r.tau_cmd[i]));
  fmt::print(stderr,
             "\r  t {:8.3f} s   error {:7.2f} mm {:7.4f} rad   |tau_cmd| {:6.2f} Nm{}\x1b[K", r.t,
             r.position_error * 1e3, r.rotation_error, tau_max, flagsText(r.flags));
  std::fflush(stderr);
}

json percentiles(const loop::LatencyHistogram& histogram) {
  const loop::LatencyHistogram::Summary s = histogram.summary();
  return {{"p50", s.p50_us}, {"p99", s.p99_us},   {"p999", s.p999_us},
          {"max", s.max_us}, {"mean", s.mean_us}, {"count", histogram.count()}};
}

const char* realtimeModeName(loop::RealtimeMode mode) {
  switch (mode) {
    case loop::RealtimeMode::kOff:
      return "off";
    case loop::RealtimeMode::kTry:
      return "try";
    case loop::RealtimeMode::kRequire:
      return "require";
  }
  return "off";
}

json canJson(const session::CanReport& can) {
  json motors = json::array();
  for (const session::CanMotorReport& m : can.motors)
    motors.push_back({{"joint", m.joint},
                      {"model", m.model},
                      {"replies", m.replies},
                      {"missing", m.missing},
                      {"late", m.late},
                      {"malformed", m.malformed},
                      {"send_failures", m.send_failures},
                      {"max_consecutive_misses", m.max_consecutive_misses},
                      {"status", m.status},
                      {"temperature_c", m.temperature_c}});
  return {{"motors", motors},
          {"unknown_frames", can.unknown_frames},
          {"fault", can.fault.empty() ? json(nullptr) : json(can.fault)}};
}

// The summary's JSON (crisp-run(1), JSON OUTPUT).
json summaryJson(const session::RunReport& run) {
  const loop::LoopStatistics& s = *run.statistics;
  const double duration = static_cast<double>(s.ticks) * s.period_s;
  json tracking = {{"position_rms_m", s.tracking.positionRms()},
                   {"position_max_m", s.tracking.position_max},
                   {"rotation_rms_rad", s.tracking.rotationRms()},
                   {"rotation_max_rad", s.tracking.rotation_max},
                   {"samples", s.tracking.samples}};
  if (s.tracking.joint_samples > 0) {
    tracking["joint_rms_rad"] = s.tracking.jointRms();
    tracking["joint_max_rad"] = s.tracking.joint_max;
  }
  json faults = json::array();
  for (const session::FaultReport& f : run.faults)
    faults.push_back({{"reason", f.reason}, {"tick", f.tick}, {"t", f.t}, {"detail", f.detail}});
  json watchdog = json::object();
  for (int k = 0; k < loop::kTargetKinds; ++k)
    watchdog[loop::targetKindName(static_cast<loop::TargetKind>(k))] = s.watchdog_events[k];
  json realtime = {{"mode", realtimeModeName(run.realtime.mode)},
                   {"sched_fifo", run.realtime.fifo},
                   {"priority", run.realtime.priority},
                   {"memory_locked", run.realtime.memory_locked},
                   {"cpu", run.realtime.cpu},
                   {"problems", run.realtime.problems}};
  json log = nullptr;
  if (!run.log_path.empty()) {
    log = {{"path", run.log_path}, {"rows", run.log_rows}};
    if (!run.log_error.empty()) log["error"] = run.log_error;
  }
  json memory_samples = json::array();
  for (const session::MemorySample& m : run.memory)
    memory_samples.push_back(
        {{"t_s", m.t_s}, {"rss_kb", m.rss_kb}, {"peak_rss_kb", m.peak_rss_kb}});
  const loop::HardLimits& hard = run.hard;
  const auto values = [](const VectorX& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  json hard_limit = {{"torque_clamped_ticks", s.hard_torque_clamped_ticks},
                     {"rate_clamped_ticks", s.hard_rate_clamped_ticks},
                     {"torque_nm", values(hard.torque)},
                     {"torque_rate_nm_s", values(hard.torque_rate)},
                     {"velocity_rad_s", values(hard.velocity)},
                     {"velocity_fault_factor", hard.velocity_fault_factor},
                     {"target_force_n", hard.target_force},
                     {"target_moment_nm", hard.target_moment}};
  json result = {
      {"robot", run.robot},
      {"backend", run.backend},
      {"preset", run.preset},
      {"targets", run.targets},
      {"rate_hz", run.rate_hz},
      {"fast", run.fast},
      {"ticks", s.ticks},
      {"duration_s", duration},
      {"wall_time_s", s.wall_time_s},
      {"speed", s.wall_time_s > 0.0 ? duration / s.wall_time_s : 0.0},
      {"stopped_by", run.stopped_by},
      {"tracking", tracking},
      {"loop",
       {{"wakeup_latency_us", percentiles(s.wakeup_latency)},
        {"compute_us", percentiles(s.compute_time)},
        {"overruns", s.overruns},
        {"missed_ticks", s.missed_ticks},
        {"stall_limit_s", run.stall_limit_s},
        {"stalls", s.stalls},
        {"longest_stall_s", s.longest_stall_s},
        {"free_running", s.free_running}}},
      {"max_torque_step_nm", s.max_torque_step},
      {"max_torque_nm", s.max_torque},
      {"hard_limit", hard_limit},
      {"watchdog", watchdog},
      {"trajectories",
       {{"received", s.targets_received[static_cast<int>(loop::TargetKind::kTrajectory)]},
        {"refused", s.trajectories_refused},
        {"stale", s.trajectories_stale},
        {"points_skipped", s.trajectory_points_skipped},
        {"reference_velocity_jump_max_m_s", s.reference_velocity_jump_max}}},
      {"faults", faults},
      {"ring_drops", s.ring_drops},
      {"log", log},
      {"parameter_changes", s.parameter_swaps},
      {"parameter_changes_refused", run.parameter_refusals},
      {"parameter_refusals", run.parameter_refusal_reasons},
      {"running_parameters",
       run.running_parameters.empty() ? json(run.preset) : json(run.running_parameters)},
      {"backend_not_ok_ticks", s.backend_not_ok_ticks},
      {"realtime", realtime},
      {"memory",
       {{"peak_rss_kb", run.peak_rss_kb}, {"rss_kb", run.rss_kb}, {"rss_kb_at", memory_samples}}},
  };
  if (!run.input_error.empty()) result["input_error"] = run.input_error;
  if (run.can) result["can"] = canJson(*run.can);
  if (!run.backend_error.empty()) result["backend_error"] = run.backend_error;
  if (!run.dds.is_null()) result["dds"] = run.dds;
  if (!run.recording.is_null()) result["recording"] = run.recording;
  if (!run.view.is_null()) result["view"] = run.view;
  if (!run.video.is_null()) result["video"] = run.video;
  if (run.pick_and_place) result["pick_and_place"] = pickAndPlaceJson(*run.pick_and_place);
  if (run.gripper) result["gripper"] = session::gripperSummary(*run.gripper);
  return result;
}

std::string percentileText(const loop::LatencyHistogram& histogram) {
  const loop::LatencyHistogram::Summary s = histogram.summary();
  return fmt::format("p50 {:.1f} us, p99 {:.1f} us, p99.9 {:.1f} us, max {:.1f} us", s.p50_us,
                     s.p99_us, s.p999_us, s.max_us);
}

void printDdsSummary(const json& dds) {
  for (const auto& [topic, t] : dds["targets"].items())
    if (t["received"].get<std::uint64_t>() > 0)
      fmt::print("  dds        {}: {} received, {} accepted, {} invalid, {} ignored (publishers)\n",
                 topic, t["received"].get<std::uint64_t>(), t["accepted"].get<std::uint64_t>(),
                 t["invalid"].get<std::uint64_t>(),
                 t["ignored_multiple_publishers"].get<std::uint64_t>());
  for (const auto& [topic, t] : dds["targets"].items())
    if (t["incompatible_qos_publishers"].get<int>() > 0)
      fmt::print("  dds        {}: {} publisher(s) never matched ({} incompatible)\n", topic,
                 t["incompatible_qos_publishers"].get<int>(),
                 t["incompatible_qos_policy"].get<std::string>());
  if (dds.contains("cameras"))
    for (const json& c : dds["cameras"])
      fmt::print(
          "  dds        camera {} on {}: {} frames published, {} skipped, render {:.1f} ms "
          "mean\n",
          c["name"].get<std::string>(), c["image_topic"].get<std::string>(),
          c["frames_published"].get<std::uint64_t>(), c["frames_skipped"].get<std::uint64_t>(),
          c["render_ms_mean"].get<double>());
  const json& latency = dds["latency_us"]["to_tick"];
  if (latency["count"].get<std::uint64_t>() > 0)
    fmt::print("  dds        target to tick p50 {:.1f} us, p99 {:.1f} us ({} targets)\n",
               latency["p50"].get<double>(), latency["p99"].get<double>(),
               latency["count"].get<std::uint64_t>());
}

void printRunSummary(const session::RunReport& run) {
  const loop::LoopStatistics& s = *run.statistics;
  const double duration = static_cast<double>(s.ticks) * s.period_s;
  fmt::print("crisp run: {} on {} ({}), preset {}, {} Hz\n", run.robot, run.backend,
             run.fast ? "as fast as possible" : "real time", run.preset, run.rate_hz);
  fmt::print(
      "  ticks      {} ({:.3f} s simulated, {:.3f} s wall, {:.1f}x real time), stopped by {}\n",
      s.ticks, duration, s.wall_time_s, s.wall_time_s > 0.0 ? duration / s.wall_time_s : 0.0,
      run.stopped_by);
  fmt::print(
      "  tracking   position rms {:.3f} mm, max {:.3f} mm; rotation rms {:.4f} rad, max {:.4f} rad"
      " (targets: {})\n",
      s.tracking.positionRms() * 1e3, s.tracking.position_max * 1e3, s.tracking.rotationRms(),
      s.tracking.rotation_max, run.targets);
  if (s.tracking.joint_samples > 0)
    fmt::print("             joints rms {:.4f} rad, max {:.4f} rad\n", s.tracking.jointRms(),
               s.tracking.joint_max);
  if (!s.free_running) fmt::print("  wake-up    {}\n", percentileText(s.wakeup_latency));
  fmt::print("  compute    {}\n", percentileText(s.compute_time));
  fmt::print("  overruns   {} (missed ticks {}); max torque step {:.3f} Nm per tick\n", s.overruns,
             s.missed_ticks, s.max_torque_step);
  fmt::print("  hard layer max |tau| {:.3f} Nm; torque clamped {} ticks, rate clamped {} ticks\n",
             s.max_torque, s.hard_torque_clamped_ticks, s.hard_rate_clamped_ticks);
  if (s.parameter_swaps > 0 || run.parameter_refusals > 0)
    fmt::print("  parameters {} change(s) applied, {} refused, running {}{}\n", s.parameter_swaps,
               run.parameter_refusals,
               run.running_parameters.empty() ? run.preset : run.running_parameters,
               run.parameter_refusal_reasons.empty()
                   ? std::string()
                   : " (first: " + run.parameter_refusal_reasons.front() + ")");
  std::string watchdog;
  for (int k = 0; k < loop::kTargetKinds; ++k)
    if (s.watchdog_events[k] > 0)
      watchdog +=
          fmt::format("{}{} {}", watchdog.empty() ? "" : ", ",
                      loop::targetKindName(static_cast<loop::TargetKind>(k)), s.watchdog_events[k]);
  fmt::print("  watchdog   {}\n", watchdog.empty() ? "no hold" : watchdog + " hold(s)");
  if (const std::uint64_t received =
          s.targets_received[static_cast<int>(loop::TargetKind::kTrajectory)];
      received > 0 || s.trajectories_refused > 0 || s.trajectories_stale > 0)
    fmt::print(
        "  trajectories {} taken ({} points passed over), {} refused, {} stale; "
        "reference velocity jump at a switch {:.4f} m/s\n",
        received, s.trajectory_points_skipped, s.trajectories_refused, s.trajectories_stale,
        s.reference_velocity_jump_max);
  if (run.faults.empty()) fmt::print("  faults     none\n");
  for (const session::FaultReport& f : run.faults)
    fmt::print("  FAULT      {} at tick {} ({:.3f} s): {}\n", f.reason, f.tick, f.t, f.detail);
  if (!run.backend_error.empty()) fmt::print("  backend    {}\n", run.backend_error);
  if (run.can)
    for (const session::CanMotorReport& m : run.can->motors)
      fmt::print("  can        {} ({}): {} replies, {} missing, {} late, {} malformed\n", m.joint,
                 m.model, m.replies, m.missing, m.late, m.malformed);
  if (!run.input_error.empty()) fmt::print("  input      {}\n", run.input_error);
  if (run.gripper)
    fmt::print("  gripper    {}\n",
               session::gripperSummaryText(session::gripperSummary(*run.gripper)));
  if (run.pick_and_place) printPickAndPlace(*run.pick_and_place);
  if (!run.dds.is_null()) printDdsSummary(run.dds);
  if (!run.log_path.empty())
    fmt::print("  log        {}: {} rows, {} dropped\n", run.log_path, run.log_rows, s.ring_drops);
  if (!run.log_error.empty()) fmt::print("  log        {}\n", run.log_error);
  std::string samples;
  for (const session::MemorySample& m : run.memory)
    samples += fmt::format("; at {:.0f} s {} kB (peak {} kB)", m.t_s, m.rss_kb, m.peak_rss_kb);
  fmt::print("  memory     peak RSS {} kB{}\n", run.peak_rss_kb, samples);
  const loop::RealtimeReport& rt = run.realtime;
  if (rt.mode != loop::RealtimeMode::kOff) {
    fmt::print("  realtime   SCHED_FIFO {}, memory {}, CPU {}\n",
               rt.fifo ? fmt::format("priority {}", rt.priority) : "refused",
               rt.memory_locked ? "locked" : "not locked",
               rt.cpu >= 0 ? std::to_string(rt.cpu) : "any");
  }
  if (!run.recording.is_null()) printRecordingSummary(run.recording);
  if (!run.video.is_null()) printVideoSummary(run.video);
}

void validateOptions(const RunOptions& o) {
  if (o.backend != "sim" && o.backend != "can")
    throw UsageError("--backend: unknown backend '" + o.backend + "'; available: sim, can");
  if (o.backend != "can" && std::any_of(o.can_options.begin(), o.can_options.end(),
                                        [](const CLI::Option* c) { return c->count() > 0; }))
    throw UsageError("the --can-* options need --backend can");
  if (!(o.rate >= 100.0 && o.rate <= 10000.0))
    throw UsageError("--rate must be within 100..10000 Hz, got " + fmt::format("{}", o.rate));
  if (!(o.duration >= 0.0) || !std::isfinite(o.duration))
    throw UsageError("--duration must be >= 0 s (0: until Ctrl-C)");
  session::runTicks(o.duration, o.rate, "--duration");  // within a year, and a tick at least
  if (!(o.target_rate > 0.0 && o.target_rate <= o.rate))
    throw UsageError("--target-rate must be within (0, --rate] Hz, got " +
                     fmt::format("{}", o.target_rate));
  if (o.priority < 1 || o.priority > 99) throw UsageError("--priority must be within 1..99");
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  if (o.cpu >= cpus)
    throw UsageError("--cpu " + std::to_string(o.cpu) + ": this machine has CPUs 0.." +
                     std::to_string(cpus - 1));
  if (!(o.stop_after_fault >= 0.0)) throw UsageError("--stop-after-fault must be >= 0 s");
  if (!(o.stop_damping >= 0.0 && o.stop_damping <= 10.0))
    throw UsageError("--stop-damping must be within 0..10 s");
  if (!(o.limit_margin >= 0.0)) throw UsageError("--limit-margin must be >= 0 rad");
  if (o.stall_limit_option != nullptr && o.stall_limit_option->count() > 0 &&
      (!(o.stall_limit > 0.0) || !std::isfinite(o.stall_limit)))
    throw UsageError(
        "--stall-limit must be a time in seconds > 0 (default: the preset's "
        "stall_limit, else 0.5 on the sim and the emulated bus, 0.01 on motors)");
  if (!(o.sim.payload_kg >= 0.0)) throw UsageError("--payload must be >= 0 kg");
  if (!(o.memory_interval > 0.0)) throw UsageError("--memory-interval must be > 0 s");
  // The cameras are recorded into episodes or published on ROS 2 topics.
  if (!o.recording.cameras.empty() && o.recording.directory.empty() && !o.dds)
    throw UsageError(
        "--camera requires --record-episodes DIR or --dds (the cameras are recorded into "
        "episodes or published on ROS 2 topics)");
  for (const CLI::Option* network : o.network_options)
    if (network->count() > 0 && !o.dds && o.recording.wire_cameras.empty())
      throw UsageError(network->get_name() +
                       " requires --dds or --wire-camera (where the topics are published or "
                       "the cameras subscribed)");
}

session::RigSpec rigSpec(const RunOptions& o) {
  session::RigSpec spec;
  spec.robot = o.robot.resolve();
  spec.backend = o.backend == "can" ? session::BackendKind::kCan : session::BackendKind::kSim;
  spec.parameters = o.parameters;
  spec.rate_hz = o.rate;
  spec.free_running = o.fast;
  spec.sim = o.sim;
  spec.sim.plant_friction = !o.no_plant_friction;
  spec.can = o.can;
  spec.joint_limit_margin = o.limit_margin;
  spec.stall_limit = o.stall_limit;
  return spec;
}

session::SessionConfig sessionConfig(const RunOptions& o) {
  session::SessionConfig config;
  config.duration_s = o.duration;
  config.watchdog = parseWatchdog(o.watchdog);
  config.realtime.mode = parseRealtimeMode(o.realtime);
  config.realtime.priority = o.priority;
  config.realtime.cpu = o.cpu;
  config.stop_after_fault_s = o.stop_after_fault;
  config.stop_damping_s = o.stop_damping;
  config.log_path = o.log;
  config.memory_interval_s = o.memory_interval;
  config.recording = o.recording;
  const session::DdsChoice& network = o.dds_choice;  // given with or without --dds
  config.recording.wire_network = {network.domain, network.ns, network.interface};
  session::TargetSources& targets = config.targets;
  targets.demo = o.demo;
  // The pick-and-place is a script of smooth moves, not a policy's pattern: 100 Hz samples.
  targets.demo_rate_hz = o.demo == session::kPickAndPlaceDemo ? 100.0 : o.target_rate;
  if (o.targets == "-") {
    targets.stream = true;
  } else {
    targets.csv = o.targets;
  }
  if (o.dds) targets.dds = o.dds_choice;
  if (!o.view.empty()) config.view = viewChoice(o.view, o.view_control);
  config.video = videoChoice(o.video);
  return config;
}

int runCommand(const RunOptions& options) {
  validateOptions(options);
  std::vector<NamedFile> inputs = {{"--targets", options.targets},
                                   {"--commands", options.recording.commands}};
  addRobotInputs(inputs, options.robot, options.parameters);
  refuseOutputsOverInputs(inputs, {{"--log", options.log}, {"--video", options.video.path}});
  const session::SessionConfig config = sessionConfig(options);
  // Everything that can be wrong is checked before the robot moves.
  session::Rig rig = session::buildRig(rigSpec(options));
  session::RunSession run(rig, config);
  if (config.view) std::cerr << "crisp run: view at " << run.viewUrl() << "\n";
  if (config.targets.stream && options.fast)
    std::cerr << "crisp run: warning: --fast with targets on stdin: the simulation outruns the "
                 "stream, so the watchdog may hold between targets\n";

  StopSignals signals;
  for (const std::string& problem : run.start().problems)
    std::cerr << "crisp run: warning: " << problem << "\n";
  const bool status = !options.no_status && isatty(STDERR_FILENO);
  auto last_status = std::chrono::steady_clock::now();
  bool damping = false;
  while (run.supervise()) {
    const int received = signals.received();
    if (received >= 1 && !damping) {
      damping = true;
      run.requestDampedStop("signal");
    }
    if (received >= 2) {
      run.requestStop("signal");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (status && std::chrono::steady_clock::now() - last_status > std::chrono::milliseconds(100)) {
      last_status = std::chrono::steady_clock::now();
      loop::TickRecord record;
      if (run.loop().latestState(record) > 0) printStatusLine(record);
    }
  }
  const session::RunReport& report = run.finish();
  if (status) fmt::print(stderr, "\n");
  signals.restoreDefaults();  // a signal now ends the process as usual

  if (options.json) {
    printJson(summaryJson(report));
  } else {
    printRunSummary(report);
  }
  const loop::LoopStatistics& stats = *report.statistics;
  if (stats.ring_drops > 0)
    std::cerr << "crisp run: warning: the log ring overflowed: " << stats.ring_drops
              << " rows are missing from " << options.log << "\n";
  if (!report.input_error.empty() && options.json)
    std::cerr << "crisp run: " << report.input_error << "\n";
  if (!report.log_error.empty() && options.json)
    std::cerr << "crisp run: " << report.log_error << "\n";
  return report.failed() ? kExitFailure : 0;
}

}  // namespace

void addRunCommand(CLI::App& app, int& exit_code, const session::RecordingOptions* recording) {
  auto* command = app.add_subcommand(
      "run", "Run the controller in its real-time loop on the MuJoCo plant (Ctrl-C stops)");
  auto options = std::make_shared<RunOptions>();
  addRobotOptions(*command, options->robot);
  command->add_option("--backend", options->backend,
                      "Plant or robot: sim (default, MuJoCo) or can (MIT-protocol motors)");
  auto* preset = command->add_option(
      "--preset", options->parameters.preset,
      "Controller preset of the robot (default cartesian_impedance; see crisp-presets(5))");
  preset->excludes(addPresetFileOptions(*command, options->parameters));
  command->add_option("--duration", options->duration,
                      "Seconds of loop time to run (default 0: until Ctrl-C)");
  auto* targets = command->add_option(
      "--targets", options->targets,
      "Timed targets: a CSV file (t,x,y,z,qx,qy,qz,qw or t,q1..qn), or - for JSON lines on stdin");
  auto* demo = command->add_option("--demo", options->demo,
                                   "Built-in target pattern: figure-eight, circle, step, or "
                                   "pick-and-place (with --scene table-cube)");
  targets->excludes(demo);
  command->add_option("--target-rate", options->target_rate,
                      "Rate at which --demo targets are sampled and held (Hz, default 10)");
  command->add_option("--log", options->log, "Write the log CSV, one row per tick");
  command->add_flag("--json", options->json, "Print the summary as one JSON object");
  auto* realtime =
      command
          ->add_option("--realtime", options->realtime,
                       "SCHED_FIFO, mlockall, --cpu: try (warn if refused) or require (fail)")
          ->expected(0, 1)
          ->type_name("[=try|require]")
          ->check(CLI::IsMember({"try", "require"}));
  command->add_option("--priority", options->priority,
                      "SCHED_FIFO priority with --realtime (1..99, default 80)");
  command->add_option("--cpu", options->cpu, "Pin the loop thread to this CPU (with --realtime)");
  command->add_flag("--fast", options->fast, "Simulate as fast as possible, not in real time");
  command->add_option("--rate", options->rate, "Loop rate (Hz, 100..10000, default 1000)");
  command->add_option("--watchdog", options->watchdog,
                      "Target timeout: SECONDS for all kinds, or pose=S,joint=S,wrench=S,"
                      "stiffness=S (default pose, joint, stiffness 0.5, wrench 0.2; 0: off)");
  command->add_option("--stop-after-fault", options->stop_after_fault,
                      "Seconds in the safe state after a fault before stopping (default 1)");
  command->add_option("--stop-damping", options->stop_damping,
                      "On SIGINT/SIGTERM: seconds of the safe state's damping before stopping "
                      "(default 0.5; 0: stop at once; a second signal stops at once)");
  command->add_option("--limit-margin", options->limit_margin,
                      "Joint position beyond a limit that faults (rad, default 0.05)");
  options->stall_limit_option = command->add_option(
      "--stall-limit", options->stall_limit,
      "A tick starting this late after its deadline is a loop_stall fault (s; default the "
      "preset's stall_limit, else 0.5 on the sim and the emulated bus, 0.01 on motors)");
  command->add_option("--payload", options->sim.payload_kg,
                      "Sim: extra mass at the end effector, unknown to the controller (kg)");
  command->add_option("--scene", options->sim.scene, "Sim: none, floor, table, table-cube or wall")
      ->check(CLI::IsMember({"none", "floor", "table", "table-cube", "wall"}));
  command->add_flag("--no-plant-friction", options->no_plant_friction,
                    "Sim: no joint friction in the plant");
  command->add_option("--seed", options->sim.seed,
                      "Sim: seed of the measurement noise and of the table-cube scene's cube pose");
  command->add_flag("--no-status", options->no_status, "No live status line on the terminal");
  command->add_option("--memory-interval", options->memory_interval,
                      "Seconds of loop time between RSS samples in the summary (default 60)");
  // --backend can (crisp-can(1)).
  session::CanChoice& c = options->can;
  std::vector<const CLI::Option*>& can_options = options->can_options;
  can_options.push_back(
      command->add_option("--can-interface", c.interfaces,
                          "CAN: NAME for every joint, or OLD=NEW per bus of the joint map"));
  can_options.push_back(
      command->add_option("--can-reply-timeout", c.reply_timeout,
                          "CAN: reply deadline after the commands (s; default: the preset's)"));
  can_options.push_back(
      command->add_option("--can-max-misses", c.max_misses,
                          "CAN: ticks in a row without a usable reply that fault a motor"));
  can_options.push_back(
      command->add_flag("--can-clear-errors", c.clear_errors,
                        "CAN: clear Damiao motor errors at start-up instead of refusing to start"));
  can_options.push_back(
      command->add_flag("--can-emulate", c.emulate,
                        "CAN: an emulated motor bus whose joints the MuJoCo plant moves"));
  can_options.push_back(
      command->add_option("--can-emulate-drop", c.drop, "CAN emulator: fraction of replies lost"));
  can_options.push_back(
      command->add_option("--can-emulate-delay", c.delay, "CAN emulator: reply delay (s)"));
  can_options.push_back(command->add_option(
      "--can-emulate-corrupt", c.corrupt, "CAN emulator: fraction of replies with a flipped bit"));
  can_options.push_back(command->add_option(
      "--can-emulate-after", c.after,
      "CAN emulator: the drop, delay and corrupt faults begin after S seconds"));
  can_options.push_back(command->add_option("--can-emulate-silence-after", c.silence_after,
                                            "CAN emulator: every reply stops after S seconds"));
  can_options.push_back(
      command->add_option("--can-emulate-error", c.error,
                          "CAN emulator: JOINT:CODE[@S], a motor error code (at S seconds)"));
  can_options.push_back(command->add_option(
      "--can-emulate-absent", c.absent, "CAN emulator: a motor that never answers (repeatable)"));
  can_options.push_back(
      command->add_option("--can-emulate-joint", c.joint,
                          "CAN emulator: drop, delay, corrupt and silence only this joint"));
  can_options.push_back(
      command->add_option("--can-emulate-seed", c.seed, "CAN emulator: seed of the random faults"));
  // --dds: the network bridge (crisp-run(1), DDS).
  session::DdsChoice& d = options->dds_choice;
  auto* dds_flag = command->add_flag("--dds", options->dds,
                                     "Targets in and state out on ROS 2 topics over Cyclone DDS");
  // Also where --wire-camera subscribes: checked in validateOptions.
  options->network_options = {
      command->add_option("--namespace", d.ns,
                          "DDS: ROS 2 namespace of the topics (default: none)"),
      command->add_option("--domain", d.domain, "DDS: domain id (ROS_DOMAIN_ID, default 0)"),
      command->add_option("--dds-interface", d.interface,
                          "DDS: network interface to use (default: loopback only)")};
  command
      ->add_option("--dds-pose-rate", d.pose_rate_hz,
                   "DDS: current_pose, current_twist, external_wrench rate (Hz, default 500)")
      ->needs(dds_flag);
  command
      ->add_option("--dds-joint-rate", d.joint_rate_hz, "DDS: joint_states rate (Hz, default 1000)")
      ->needs(dds_flag);
  addViewOptions(*command, options->view, options->view_control);
  addVideoOptions(*command, options->video);
  if (recording != nullptr) {
    options->recording = *recording;
  } else {
    addRecordingOptions(*command, options->recording, false);
  }
  command->callback([options, realtime, &exit_code] {
    if (realtime->count() > 0 && options->realtime.empty()) options->realtime = "try";
    exit_code = runCommand(*options);
  });
}

}  // namespace crisp::cli
