#include "crisp/session/teleop_session.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>

#include "crisp/control/controller.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/signals_blocked.hpp"
#include "crisp/session/run_ticks.hpp"
#include "crisp/session/spec_error.hpp"
#include "crisp/sim/plant_hand.hpp"
#include "crisp/teleop/contact_tap.hpp"
#include "crisp/teleop/coupled_backend.hpp"
#include "crisp/teleop/leader_law.hpp"
#include "crisp/teleop/lockstep.hpp"
#include "crisp/teleop/record_writer.hpp"
#include "crisp/teleop/teleop_plot.hpp"
#include "crisp/teleop/virtual_operator.hpp"

namespace crisp::session {
namespace {

constexpr std::size_t kRecordCapacity = 1u << 13;
constexpr int kPlotEvery = 10;  // the plot shows every 10th tick (100 points a second)

// One arm's rig: the leader in free space (held by the hand), the follower meets the scene.
RigSpec armSpec(const TeleopConfig& c, const TeleopArm& arm, const char* role,
                const std::string& preset, const char* preset_option, bool follower) {
  RigSpec spec;
  spec.robot = arm.robot;
  spec.backend = arm.backend;
  spec.parameters.preset = preset;
  spec.parameters.defaults_without_presets = false;
  spec.parameters.option = preset_option;
  spec.rate_hz = c.rate_hz;
  spec.free_running = c.fast;
  spec.sim.scene = follower ? c.scene : "none";
  spec.sim.scene_distance = follower ? c.scene_distance : 0.1;
  spec.can.interfaces = {arm.can_interface};
  spec.role = fmt::format("{} '{}': ", role, arm.text);
  return spec;
}

// The leader: hand guiding (its preset, gravity compensation by default) with a weak
// nullspace hold and the feedback term.
void makeLeaderParameters(const TeleopConfig& c, Rig& leader) {
  control::ControllerParameters& p = leader.parameters.preset.parameters;
  const int n = leader.model->dof();
  p.nullspace.stiffness = VectorX::Constant(n, c.nullspace_hold);
  p.nullspace.damping = VectorX::Constant(n, -1.0);  // critical
  control::FeedbackParameters& f = p.feedback;
  f.mode = c.feedback_mode;
  if (!std::isnan(c.feedback_gain)) f.gain = c.feedback_gain;
  if (!std::isnan(c.feedback_damping)) f.damping = c.feedback_damping;
  if (!std::isnan(c.feedback_deadband)) f.deadband = c.feedback_deadband;
  if (!std::isnan(c.feedback_max_torque)) f.max_torque = c.feedback_max_torque;
  try {
    control::validateParameters(p, *leader.model);
  } catch (const control::ParameterError& e) {
    throw SpecError(std::string("leader controller: ") + e.what());
  }
}

TeleopArmReport armReport(const TeleopArm& arm, const Rig& rig, const loop::ControlLoop& loop,
                          const char* role, std::vector<TeleopFaultReport>& faults) {
  const loop::LoopStatistics& s = loop.statistics();
  loop::TickRecord last;
  loop.latestState(last);
  for (int i = 0; i < s.fault_count; ++i) {
    const loop::FaultEvent& f = s.faults[i];
    faults.push_back(
        {role, loop::faultReasonName(f.reason), f.tick, f.t,
         loop::describeFault(f, *rig.model, rig.safety.joint_limit_margin, rig.safety.hard)});
  }
  return {arm.text,
          rig.robot.name,
          rig.backend->name(),
          rig.parameters.name,
          s.ticks,
          (last.flags & loop::kLoopFlagFault) != 0,
          s.overruns,
          s.max_torque_step};
}

}  // namespace

struct TeleopSession::Parts {
  TeleopConfig config;
  std::optional<Rig> leader, follower;
  control::Controller leader_controller, follower_controller;
  std::unique_ptr<loop::ControllerLaw> leader_controller_law, follower_law;
  std::unique_ptr<teleop::LeaderLaw> leader_law;
  std::unique_ptr<teleop::VirtualOperator> op;
  std::unique_ptr<sim::PlantHand> hand;
  std::unique_ptr<loop::SpscRing<teleop::TeleopRecord>> ring;
  teleop::ContactTap contact;
  std::unique_ptr<teleop::TeleopBridge> bridge;
  std::unique_ptr<teleop::Lockstep> lockstep;
  std::unique_ptr<loop::ControlLoop> leader_loop, follower_loop;
  std::unique_ptr<EpisodeRecording> recording;
  std::unique_ptr<VideoRecording> video;  // reads the follower's loop: after it
  std::unique_ptr<teleop::RecordWriter> writer;
  std::unique_ptr<view::ViewServer> view;  // --view: the follower
  std::atomic<bool> view_stop{false};
  std::string stop_cause;
  std::chrono::steady_clock::time_point wall_start;
  bool started = false;
  std::optional<TeleopReport> report;
};

TeleopSession::TeleopSession(const TeleopConfig& config) : parts_(std::make_unique<Parts>()) {
  Parts& p = *parts_;
  p.config = config;
  TeleopConfig& c = p.config;
  const std::string follower_preset = !c.follower_preset.empty() ? c.follower_preset
                                      : c.joint_mode             ? "joint_impedance"
                                                                 : "cartesian_impedance";
  const RigSpec leader_spec =
      armSpec(c, c.leader, "LEADER", c.leader_preset, "--leader-preset", false);
  const RigSpec follower_spec =
      armSpec(c, c.follower, "FOLLOWER", follower_preset, "--follower-preset", true);
  checkRigSpec(leader_spec);
  checkRigSpec(follower_spec);
  if (c.joint_mode && c.leader.robot.name != c.follower.robot.name)
    throw SpecError(
        fmt::format("--mode joint needs the same robot on both sides ({} and {}); use --mode pose",
                    c.leader.robot.name, c.follower.robot.name));
  if (c.feedback_mode == control::FeedbackMode::kJoint &&
      c.leader.robot.joints.size() != c.follower.robot.joints.size())
    throw SpecError("--force-feedback joint needs arms with the same joints; use wrench");
  if (c.fast && (c.leader.backend != BackendKind::kSim || c.follower.backend != BackendKind::kSim))
    throw SpecError("--fast needs both arms in simulation (ROBOT:sim)");
  const bool has_operator = c.operator_path != "none" && c.leader.backend == BackendKind::kSim;

  // The arms with their controllers and backends.
  p.leader.emplace(buildRig(leader_spec));
  p.follower.emplace(buildRig(follower_spec));
  Rig& leader = *p.leader;
  Rig& follower = *p.follower;
  makeLeaderParameters(c, leader);
  p.leader_controller.configure(*leader.model, leader.parameters.preset.parameters);
  if (c.feedforward && !c.joint_mode) {
    follower.parameters.preset.parameters.feedforward.enabled = true;
    follower.parameters.preset.parameters.feedforward.inertia = true;
  }
  p.follower_controller.configure(*follower.model, follower.parameters.preset.parameters);

  // The virtual operator, only with a simulated leader: on CAN a person guides it.
  if (has_operator) {
    teleop::OperatorConfig oc;
    try {
      oc.path = teleop::parseOperatorPath(c.operator_path);
    } catch (const std::invalid_argument& e) {
      throw SpecError(std::string("--operator: ") + e.what());
    }
    oc.stiffness = c.operator_stiffness;
    oc.damping = 2.0 * std::sqrt(c.operator_stiffness * 2.0);  // about critical for ~2 kg
    oc.size = c.operator_size;
    oc.period = c.operator_period;
    oc.press_depth = std::isnan(c.press_depth) ? c.scene_distance + 0.1 : c.press_depth;
    if (c.scene == "wall") {
      // Towards the wall: away from the base, horizontally.
      Vector3d out = leader.start_pose.translation;
      out.z() = 0.0;
      oc.press_direction = out.norm() > 1e-6 ? Vector3d(out.normalized()) : Vector3d::UnitX();
    }
    // A cube in the follower's scene: the hand goes down to it (the leader's start maps to
    // the follower's, so the offset carries over) and its trigger closes there.
    if (follower.plant != nullptr && follower.plant->sceneObjects().has_cube) {
      oc.has_pick_offset = true;
      oc.pick_offset =
          follower.plant->sceneObjects().cube_initial.translation - follower.start_pose.translation;
    }
    p.op = std::make_unique<teleop::VirtualOperator>(oc, leader.start_pose);
    p.hand = std::make_unique<sim::PlantHand>(*leader.plant);
  }

  // The coupling.
  teleop::BridgeConfig bridge;
  bridge.mode = c.joint_mode ? teleop::TeleopMode::kJoint : teleop::TeleopMode::kPose;
  bridge.stream_rate_hz = c.stream_rate_hz;
  bridge.period_s = 1.0 / c.rate_hz;
  bridge.feedback = leader.parameters.preset.parameters.feedback;
  bridge.wrench_source = c.feedback_source;
  bridge.mapping = c.mapping;
  bridge.wait_for_record_space = c.fast;  // no deadline: keep every row
  bridge.inject_fault_at_s = c.inject_fault_at_s;
  bridge.inject_fault_side = c.inject_fault_side;
  if (!c.record_path.empty() || !c.plot_path.empty())
    p.ring = std::make_unique<loop::SpscRing<teleop::TeleopRecord>>(kRecordCapacity);
  p.leader_controller_law = std::make_unique<loop::ControllerLaw>(p.leader_controller);
  p.leader_law = std::make_unique<teleop::LeaderLaw>(*p.leader_controller_law);
  p.follower_law = std::make_unique<loop::ControllerLaw>(p.follower_controller);
  p.bridge = std::make_unique<teleop::TeleopBridge>(
      bridge, *leader.model, *follower.model, leader.start_pose, follower.start_pose, *p.leader_law,
      p.contact, p.op.get(), p.hand.get(), p.ring.get());
  if (c.fast) p.lockstep = std::make_unique<teleop::Lockstep>();
  leader.interpose(std::make_unique<teleop::CoupledBackend>(*leader.backend, p.bridge.get(),
                                                            p.lockstep.get(), 0));
  follower.interpose(
      std::make_unique<teleop::CoupledBackend>(*follower.backend, &p.contact, p.lockstep.get(), 1));

  std::optional<CameraDescription> video_camera;
  if (c.video) video_camera = videoCamera(*c.video, follower.robot.cameras, follower.robot.name);
  const auto loopConfig = [&](const Rig& rig, bool is_follower) {
    loop::LoopConfig lc;
    lc.rate_hz = c.rate_hz;
    lc.max_ticks = runTicks(c.duration_s, c.rate_hz, "--duration");
    lc.safety = rig.safety;
    lc.gripper = loopGripper(rig);
    lc.realtime = c.realtime;
    lc.stop_after_fault_s = c.stop_after_fault_s;
    lc.stop_damping_s = c.stop_damping_s;
    // A slow stream must not trip the follower's hold between two targets.
    if (c.stream_rate_hz > 0.0)
      for (const loop::TargetKind kind : {loop::TargetKind::kPose, loop::TargetKind::kJoint})
        lc.watchdog.timeout_s[static_cast<int>(kind)] =
            std::max(lc.watchdog.timeout_s[static_cast<int>(kind)], 3.0 / c.stream_rate_hz);
    if (is_follower) configureRecording(c.recording, lc);
    if (is_follower && video_camera) configureVideo(*video_camera, lc);
    return lc;
  };
  p.leader_loop = std::make_unique<loop::ControlLoop>(*leader.model, leader.driven(), *p.leader_law,
                                                      loopConfig(leader, false));
  p.follower_loop = std::make_unique<loop::ControlLoop>(
      *follower.model, follower.driven(), *p.follower_law, loopConfig(follower, true));
  p.bridge->connect(*p.leader_loop, *p.follower_loop);
  loop::ControlLoop* leader_loop = p.leader_loop.get();
  loop::ControlLoop* follower_loop = p.follower_loop.get();
  p.recording = EpisodeRecording::open(c.recording, *p.follower_loop,
                                       {"teleop",
                                        follower.robot.name,
                                        follower.parameters.name,
                                        follower.backend->name(),
                                        c.rate_hz,
                                        &follower.parameters.preset.parameters,
                                        follower.model.get(),
                                        {{"leader", c.leader.text},
                                         {"follower", c.follower.text},
                                         {"mode", c.joint_mode ? "joint" : "pose"}},
                                        false,
                                        follower.robot.cameras,
                                        follower.plant,
                                        c.fast},
                                       false, [leader_loop, follower_loop] {
                                         leader_loop->requestStop();
                                         follower_loop->requestStop();
                                       });
  if (c.video)
    p.video = VideoRecording::open(*c.video, *video_camera, *p.follower_loop, follower.plant,
                                   follower.backend->name());
  if (p.ring)
    p.writer = std::make_unique<teleop::RecordWriter>(
        c.record_path, leader.model->dof(), follower.model->dof(),
        p.follower_loop->gripper().has_value(), *p.ring, c.plot_path.empty() ? 0 : kPlotEvery);
  if (c.view) {
    // The follower's parameters are not live here: a page may only stop both arms.
    Parts* parts = &p;
    ViewChoice choice = *c.view;
    if (follower.plant != nullptr)
      choice.cameras =
          chooseCameras(follower.robot.cameras, c.recording.cameras, follower.robot.name);
    p.view = openView(follower, *p.follower_loop, choice,
                      [parts, leader_loop, follower_loop](const std::string& message) {
                        return applyViewRequest(message, nullptr, [&] {
                          parts->view_stop = true;
                          leader_loop->requestDampedStop();
                          follower_loop->requestDampedStop();
                        });
                      },
                      {{"leader", c.leader.text},
                       {"follower", c.follower.text},
                       {"mode", c.joint_mode ? "joint" : "pose"}});
  }
}

TeleopSession::~TeleopSession() {
  if (parts_->started && !parts_->report) {
    requestStop("stop");
    finish();
  }
}

std::vector<std::string> TeleopSession::start() {
  Parts& p = *parts_;
  std::vector<std::string> problems;
  p.follower->driven().activate();
  p.leader->driven().activate();
  loop::SignalsBlocked blocked;  // the threads started here leave signals to the caller
  if (p.writer) p.writer->start();
  if (p.recording) p.recording->start();
  if (p.video) p.video->start();
  p.wall_start = std::chrono::steady_clock::now();
  // The follower first: the leader's bridge streams into it from its first tick.
  try {
    for (const std::string& problem : p.follower_loop->start().problems)
      problems.push_back("follower: " + problem);
  } catch (...) {
    if (p.lockstep) p.lockstep->leave(1);
    throw;
  }
  p.started = true;
  try {
    for (const std::string& problem : p.leader_loop->start().problems)
      problems.push_back("leader: " + problem);
  } catch (...) {
    if (p.lockstep) p.lockstep->leave(0);
    p.follower_loop->requestStop();
    throw;
  }
  if (p.view) p.view->start();
  return problems;
}

bool TeleopSession::supervise() {
  Parts& p = *parts_;
  // The bridge spreads a fault while the leader ticks; a loop that ended at its fault tick
  // (--stop-after-fault 0) is caught here. Statistics are final once a loop has finished.
  if (!p.leader_loop->running() && p.leader_loop->statistics().faulted())
    p.follower_loop->requestFault();
  if (!p.follower_loop->running() && p.follower_loop->statistics().faulted())
    p.leader_loop->requestFault();
  return p.leader_loop->running() || p.follower_loop->running();
}

void TeleopSession::requestDampedStop(const std::string& cause) {
  if (parts_->stop_cause.empty()) parts_->stop_cause = cause;
  parts_->leader_loop->requestDampedStop();
  parts_->follower_loop->requestDampedStop();
}

void TeleopSession::requestStop(const std::string& cause) {
  if (parts_->stop_cause.empty()) parts_->stop_cause = cause;
  parts_->leader_loop->requestStop();
  parts_->follower_loop->requestStop();
}

const TeleopReport& TeleopSession::finish() {
  Parts& p = *parts_;
  if (p.report) return *p.report;
  p.leader_loop->join();
  p.follower_loop->join();
  if (p.view) p.view->stop();  // after the last tick: the pages get the final state
  if (p.view_stop && p.stop_cause.empty()) p.stop_cause = "view";
  TeleopReport r;
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - p.wall_start).count();
  r.leader = armReport(p.config.leader, *p.leader, *p.leader_loop, "leader", r.faults);
  r.follower = armReport(p.config.follower, *p.follower, *p.follower_loop, "follower", r.faults);
  r.coupling = p.bridge->statistics();
  r.feedback = p.leader->parameters.preset.parameters.feedback;
  r.has_operator = p.op != nullptr;
  r.duration_s = static_cast<double>(p.leader_loop->statistics().ticks) / p.config.rate_hz;
  r.stopped_by = !p.stop_cause.empty() ? p.stop_cause : !r.faults.empty() ? "fault" : "duration";
  if (p.writer) {
    r.record_rows = p.writer->finish();
    r.record_path = p.config.record_path;
    if (!p.config.plot_path.empty()) {
      teleop::writeTeleopPlot(p.config.plot_path, p.writer->kept());
      r.plot_path = p.config.plot_path;
    }
  }
  if (p.recording) {
    r.recording = p.recording->finish();
    r.recording_failed = p.recording->failed();
  }
  if (p.view) r.view = viewReport(*p.view);
  if (p.video) {
    r.video = p.video->finish();
    r.video_failed = p.video->failed();
  }
  p.report = std::move(r);
  return *p.report;
}

const loop::ControlLoop& TeleopSession::leaderLoop() const { return *parts_->leader_loop; }
const loop::ControlLoop& TeleopSession::followerLoop() const { return *parts_->follower_loop; }
const Transform& TeleopSession::leaderStartPose() const { return parts_->leader->start_pose; }
std::string TeleopSession::viewUrl() const { return parts_->view ? parts_->view->url() : ""; }

}  // namespace crisp::session
