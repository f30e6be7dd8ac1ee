#include "crisp/session/run_session.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "crisp/can/can_backend.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/log_writer.hpp"
#include "crisp/loop/run_length.hpp"
#include "crisp/loop/signals_blocked.hpp"
#include "crisp/session/can_choice.hpp"
#include "crisp/session/live_parameters.hpp"
#include "crisp/session/pick_and_place_run.hpp"
#include "crisp/session/process_memory.hpp"
#include "crisp/session/run_ticks.hpp"
#include "crisp/session/spec_error.hpp"
#ifdef CRISP_WITH_DDS
#include "crisp/dds/robot_bridge.hpp"
#include "crisp/session/camera_broadcast.hpp"
#endif

namespace crisp::session {

bool ddsAvailable() {
#ifdef CRISP_WITH_DDS
  return true;
#else
  return false;
#endif
}

bool RunReport::failed() const {
  // An invalid input line fails the run even when it was read after the loop had ended (a
  // --fast run outruns its stream): the loop had no tick left to fault at.
  return (statistics != nullptr && statistics->faulted()) || !log_error.empty() ||
         recording_failed || !input_error.empty() || video_failed;
}

// What the session owns besides the loop, in the order it is made.
struct RunSession::Parts {
  control::Controller controller;
  std::unique_ptr<loop::ControllerLaw> law;
  std::optional<loop::TargetSchedule> schedule;
  std::unique_ptr<loop::LogWriter> writer;
#ifdef CRISP_WITH_DDS
  std::unique_ptr<dds::RobotBridge> bridge;
  std::unique_ptr<CameraBroadcast> cameras;  // --dds --camera: on the bridge's participant
#endif
  std::unique_ptr<EpisodeRecording> recording;
  std::unique_ptr<VideoRecording> video;  // --video
  // The running parameters, changed by the stream's lines and the bridge's requests.
  std::unique_ptr<LiveParameters> live;
  std::vector<MemorySample> memory;
  std::optional<PickAndPlaceSetup> pick_and_place;  // --demo pick-and-place
  std::unique_ptr<view::ViewServer> view;           // --view
  std::atomic<bool> view_stop{false};               // a page asked to stop (--view-control)
  // The page's refused requests (the view's thread's; read after it has stopped): the count
  // and the first reasons.
  std::uint64_t view_refused = 0;
  std::vector<std::string> view_refusals;
};

namespace {

#ifdef CRISP_WITH_DDS
dds::BridgeConfig bridgeConfig(const DdsChoice& choice, const presets::TopicNames& topics) {
  dds::BridgeConfig config;
  config.topics = {topics.target_pose, topics.target_joint, topics.target_wrench,
                   topics.target_stiffness};
  config.dds.domain = choice.domain;
  config.dds.ns = choice.ns;
  config.dds.interface = choice.interface;
  config.pose_rate_hz = choice.pose_rate_hz;
  config.joint_rate_hz = choice.joint_rate_hz;
  config.report_to_stderr = choice.report_to_stderr;
  try {
    dds::validateBridgeConfig(config);
  } catch (const std::invalid_argument& e) {
    throw SpecError(e.what());
  }
  return config;
}
#endif

CanReport canReport(const can::CanBackend& bus) {
  CanReport report;
  for (int j = 0; j < bus.motorCount(); ++j) {  // the joints' motors, then the gripper's
    const can::MotorStatistics m = bus.statistics(j);
    report.motors.push_back({bus.config().motor(j).joint, bus.config().motor(j).model, m.replies,
                             m.missing, m.late, m.malformed, m.send_failures,
                             m.max_consecutive_misses, m.status, m.temperature});
  }
  report.unknown_frames = bus.unknownFrames();
  if (bus.fault() != can::CanFault::kNone) report.fault = bus.lastError();
  return report;
}

}  // namespace

RunSession::RunSession(Rig& rig, const SessionConfig& config)
    : rig_(rig), config_(config), parts_(std::make_unique<Parts>()) {
  Parts& p = *parts_;
  const Model& model = *rig.model;
  TargetSources& targets = config_.targets;
  if (targets.dds && !ddsAvailable())
    throw SpecError(
        "--dds: this crisp was built without Cyclone DDS (install cyclonedds-dev and "
        "cyclonedds-tools, then configure with -DCRISP_DDS=ON)");
  p.controller.configure(model, rig.parameters.preset.parameters);
  p.law = std::make_unique<loop::ControllerLaw>(p.controller);

  // Scripted targets, from the start pose.
  targets_name_ = "hold the start pose";
  const std::optional<control::GripperParameters> gripper = loopGripper(rig);
  if (targets.demo == kPickAndPlaceDemo) {
    p.pick_and_place = pickAndPlaceSetup(rig, targets.demo_rate_hz);
    p.schedule = p.pick_and_place->schedule;
    targets_name_ = fmt::format("demo {} at {} Hz", targets.demo, targets.demo_rate_hz);
  } else if (!targets.demo.empty()) {
    try {
      p.schedule = loop::demoSchedule(targets.demo, rig.start_pose, targets.demo_rate_hz);
    } catch (const loop::TargetError& e) {
      throw SpecError(std::string("--demo: ") + e.what());
    }
    targets_name_ = fmt::format("demo {} at {} Hz", targets.demo, targets.demo_rate_hz);
  } else if (!targets.csv.empty()) {
    p.schedule = loop::loadTargetCsv(targets.csv, model, gripper ? &*gripper : nullptr);
    targets_name_ = targets.csv;
  } else if (targets.script) {
    p.schedule = std::move(targets.script);
    targets_name_ = targets.script_name;
  } else if (targets.stream) {
    targets_name_ = targets.stream_name;
  } else if (targets.dds) {
    targets_name_ = "DDS topics";
  }
  duration_s_ = config_.duration_s;
  std::uint64_t max_ticks = runTicks(duration_s_, rig.rate_hz, "--duration");
  if (duration_s_ == 0.0 && !targets.csv.empty()) {
    // A file's script ends, then 2 s to settle (its times are within kMaxRunSeconds).
    duration_s_ = std::min(p.schedule->lastTime() + 2.0, loop::kMaxRunSeconds);
    max_ticks = runTicks(duration_s_, rig.rate_hz, "--duration");
  }
  if (duration_s_ == 0.0 && p.pick_and_place) {  // the script, then the cube settles
    duration_s_ = p.pick_and_place->duration_s;
    max_ticks = runTicks(duration_s_, rig.rate_hz, "--duration");
  }

  loop::LoopConfig loop_config;
  loop_config.rate_hz = rig.rate_hz;
  loop_config.max_ticks = max_ticks;
  loop_config.watchdog = config_.watchdog;
  loop_config.safety = rig.safety;
  loop_config.gripper = gripper;
  if (p.pick_and_place) loop_config.probe_times = p.pick_and_place->probe_times;
  loop_config.realtime = config_.realtime;
  loop_config.stop_after_fault_s = config_.stop_after_fault_s;
  loop_config.stop_damping_s = config_.stop_damping_s;
  const bool log_ring = !config_.log_path.empty() || config_.keep_log;
  loop_config.log_capacity = log_ring ? (1u << 14) : 0;
  loop_config.wait_for_log_space = rig.free_running;  // no deadline: keep every row
  loop_config.schedule = p.schedule ? &*p.schedule : nullptr;
  loop_config.schedule_source = targets_name_;
  configureRecording(config_.recording, loop_config);
  std::optional<CameraDescription> video_camera;
  if (config_.video) {
    video_camera = videoCamera(*config_.video, rig.robot.cameras, rig.robot.name);
    configureVideo(*video_camera, loop_config);
  }
  loop_ = std::make_unique<loop::ControlLoop>(model, rig.driven(), *p.law, loop_config);

  // The writers claim their mailboxes first (a second writer of a kind is refused, naming
  // both), so nothing is created on disk for a run that cannot start. Parameters (on the
  // stream and over DDS): applied to a copy of the preset, validated, then published.
  const bool view_control = config_.view && config_.view->control;
  if (targets.stream || targets.dds || view_control)
    p.live = std::make_unique<LiveParameters>(rig, *loop_);
#ifdef CRISP_WITH_DDS
  // Its endpoints exist before the loop starts, so a client may connect early; a script keeps
  // the kinds it writes.
  if (targets.dds) {
    dds::BridgeConfig bridge = bridgeConfig(*targets.dds, rig.parameters.preset.topics);
    if (p.schedule) bridge.targets = loop::TargetKinds::all().without(p.schedule->kinds());
    bridge.parameter_requests = p.live->requests();
    if (rig.robot.gripper) bridge.gripper_joints = rig.robot.gripper->joints;
    p.bridge = std::make_unique<dds::RobotBridge>(*loop_, bridge);
    const std::vector<CameraDescription> cameras =
        chooseCameras(rig.robot.cameras, config_.recording.cameras, rig.robot.name);
    if (!cameras.empty() && rig.plant == nullptr)
      throw SpecError(
          "--camera: cameras are rendered by the simulator (--backend sim); this run's backend "
          "is " +
          rig.driven().name());
    if (!cameras.empty())
      p.cameras = std::make_unique<CameraBroadcast>(*loop_, *rig.plant, *p.bridge, cameras);
  }
#endif
  if (targets.stream)
    stream_ = std::make_unique<loop::TargetStream>(targets.stream_fd, targets.stream_name, *loop_,
                                                   p.live->requests());
  if (!config_.log_path.empty())
    p.writer = std::make_unique<loop::LogWriter>(
        config_.log_path, model.dof(), gripper.has_value(), *loop_->logRing(),
        [loop = loop_.get()] { loop->requestFault(loop::FaultReason::kLogWriteFailed); });
  p.recording = EpisodeRecording::open(
      config_.recording, *loop_,
      {config_.command, rig.robot.name, rig.parameters.name, rig.driven().name(), rig.rate_hz,
       &rig.parameters.preset.parameters, &model, nlohmann::json::object(),
       rig.plant != nullptr && rig.plant->sceneObjects().has_cube, rig.robot.cameras, rig.plant,
       rig.free_running},
      targets.stream && targets.stream_fd == 0, [this] { loop_->requestStop(); });
  if (config_.video)
    p.video =
        VideoRecording::open(*config_.video, *video_camera, *loop_, rig.plant, rig.driven().name());
  memory_interval_s_ = config_.memory_interval_s;
  next_memory_sample_s_ = memory_interval_s_;
  if (config_.view) {
    ViewChoice choice = *config_.view;
    if (rig.plant != nullptr)  // the recording's cameras (it refuses them without a simulator)
      choice.cameras = chooseCameras(rig.robot.cameras, config_.recording.cameras, rig.robot.name);
    p.view = openView(rig, *loop_, choice, [this](const std::string& message) {
      std::string refusal = applyViewRequest(message, parts_->live.get(), [this] {
        parts_->view_stop = true;  // the view's thread: stop_cause_ is the caller's
        loop_->requestDampedStop();
      });
      if (!refusal.empty() && parts_->view_refused++ < loop::TargetStream::kMaxRefusalsKept)
        parts_->view_refusals.push_back(refusal);
      return refusal;
    });
  }
}

std::string RunSession::viewUrl() const { return parts_->view ? parts_->view->url() : ""; }

RunSession::~RunSession() {
  if (started_ && !report_) {
    loop_->requestStop();
    finish();
  }
  // What reads or writes the loop goes before it.
  parts_->view.reset();
  stream_.reset();
  parts_->recording.reset();
  parts_->video.reset();
#ifdef CRISP_WITH_DDS
  parts_->cameras.reset();
  parts_->bridge.reset();
#endif
  parts_->writer.reset();
  parts_->live.reset();
  loop_.reset();
}

LiveParameters* RunSession::liveParameters() noexcept { return parts_->live.get(); }

loop::RealtimeReport RunSession::start() {
  Parts& p = *parts_;
  // Last before the loop: a CAN backend enables its motors here, so nothing may fail between
  // this and the first tick.
  rig_.driven().activate();
  loop::RealtimeReport realtime;
  {
    loop::SignalsBlocked blocked;  // the threads started here leave signals to the caller
    if (p.writer) p.writer->start();
    if (p.video) p.video->start();
    realtime = loop_->start();
    started_ = true;
    if (stream_ && config_.targets.stream_fd >= 0) stream_->start();
#ifdef CRISP_WITH_DDS
    if (p.bridge) p.bridge->start();
    if (p.cameras) p.cameras->start();
#endif
    if (p.recording) p.recording->start();
    if (p.view) p.view->start();
  }
  report_realtime_ = realtime;
  return realtime;
}

void RunSession::sampleMemory() {
  const double loop_time = static_cast<double>(loop_->ticks()) / rig_.rate_hz;
  while (loop_time >= next_memory_sample_s_ - 1e-9) {
    std::vector<MemorySample>& memory = parts_->memory;
    memory.push_back({next_memory_sample_s_, residentSetKb(), peakResidentSetKb()});
    next_memory_sample_s_ += memory_interval_s_;
    if (memory.size() > kMaxMemorySamples) {
      // Every other sample kept (those at 2, 4, 6... intervals): equal spacing, twice apart.
      std::size_t kept = 0;
      for (std::size_t i = 1; i < memory.size(); i += 2) memory[kept++] = memory[i];
      memory.resize(kept);
      memory_interval_s_ *= 2.0;
      next_memory_sample_s_ = memory.back().t_s + memory_interval_s_;
    }
  }
}

bool RunSession::supervise() {
  if (parts_->writer && parts_->writer->failed())
    loop_->requestFault(loop::FaultReason::kLogWriteFailed);
  sampleMemory();
  return loop_->running();
}

void RunSession::requestDampedStop(const std::string& cause) {
  if (stop_cause_.empty()) stop_cause_ = cause;
  loop_->requestDampedStop();
}

void RunSession::requestStop(const std::string& cause) {
  if (stop_cause_.empty()) stop_cause_ = cause;
  loop_->requestStop();
}

const RunReport& RunSession::finish() {
  if (report_) return *report_;
  Parts& p = *parts_;
#ifdef CRISP_WITH_DDS
  if (p.cameras) p.cameras->stop();
  if (p.bridge) p.bridge->stop();
#endif
  loop_->join();
  if (p.view) p.view->stop();  // after the last tick: the pages get the final state
  sampleMemory();              // the last interval, when the run ends on it
  if (stream_) stream_->stop();

  if (p.view_stop && stop_cause_.empty()) stop_cause_ = "view";
  RunReport report;
  const loop::LoopStatistics& stats = loop_->statistics();
  const Model& model = *rig_.model;
  report.robot = rig_.robot.name;
  report.backend = rig_.driven().name();
  report.preset = rig_.parameters.name;
  report.targets = targets_name_;
  report.rate_hz = rig_.rate_hz;
  report.fast = rig_.free_running;
  report.stall_limit_s = rig_.safety.stall_limit_s;
  report.statistics = &stats;
  report.hard = rig_.safety.hard;
  report.realtime = report_realtime_;
  report.stopped_by = !stop_cause_.empty() ? stop_cause_
                      : stats.faulted()    ? "fault"
                      : duration_s_ > 0.0  ? "duration"
                                           : "stop";
  if (p.recording && p.recording->quitRequested()) report.stopped_by = "recording quit";
  for (int i = 0; i < stats.fault_count; ++i) {
    const loop::FaultEvent& f = stats.faults[i];
    report.faults.push_back(
        {loop::faultReasonName(f.reason), f.tick, f.t,
         loop::describeFault(f, model, rig_.safety.joint_limit_margin, rig_.safety.hard)});
  }
  if (stream_ && stream_->failed()) report.input_error = stream_->error();
  if (stream_) {
    report.parameter_refusals = stream_->parameterRefusals();
    report.parameter_refusal_reasons = stream_->refusals();
  }
  // The page's refused requests count as every refused run-time change does.
  report.parameter_refusals += p.view_refused;
  for (const std::string& reason : p.view_refusals)
    if (report.parameter_refusal_reasons.size() < loop::TargetStream::kMaxRefusalsKept)
      report.parameter_refusal_reasons.push_back("view: " + reason);
#ifdef CRISP_WITH_DDS
  if (p.bridge) {
    const dds::ParameterRequestStatistics& requests = p.bridge->statistics().parameter_requests;
    report.parameter_refusals += requests.refused + requests.malformed;
    for (const std::string& reason : requests.refusals)
      if (report.parameter_refusal_reasons.size() < loop::TargetStream::kMaxRefusalsKept)
        report.parameter_refusal_reasons.push_back(reason);
  }
#endif
  if (p.live) report.running_parameters = p.live->runningName();
  if (p.pick_and_place)
    report.pick_and_place = evaluatePickAndPlace(*p.pick_and_place, loop_->probes());
  if (loop_->gripper()) {
    loop::TickRecord last;
    if (loop_->latestState(last) > 0) report.gripper = last;
  }
  if (stats.faulted()) report.backend_error = rig_.driven().lastError();
  if (p.writer) {
    report.log_path = config_.log_path;
    try {
      report.log_rows = p.writer->finish();
    } catch (const std::runtime_error& e) {
      report.log_rows = p.writer->rows();
      report.log_error = e.what();
    }
  }
  report.memory = p.memory;
  report.peak_rss_kb = peakResidentSetKb();
  report.rss_kb = residentSetKb();
  if (const can::CanBackend* bus = findCanBackend(rig_.driven())) report.can = canReport(*bus);
#ifdef CRISP_WITH_DDS
  if (p.bridge) report.dds = dds::toJson(p.bridge->statistics());
  if (p.cameras) report.dds["cameras"] = p.cameras->statistics();
#endif
  if (p.recording) {
    report.recording = p.recording->finish();
    report.recording_failed = p.recording->failed();
  }
  if (p.view) report.view = viewReport(*p.view);
  if (p.video) {
    report.video = p.video->finish();
    report.video_failed = p.video->failed();
  }
  report_ = std::move(report);
  return *report_;
}

}  // namespace crisp::session
