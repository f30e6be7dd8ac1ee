#pragma once
// Leader/follower teleoperation with force feedback: two rigs, each in its own real-time
// loop, coupled by the teleop bridge (the leader's pose or joints stream into the follower's
// target mailbox, the follower's wrench is reflected to the leader); in simulation a virtual
// operator's hand drives the leader. The session assembles both arms and the coupling,
// starts them (the follower first), spreads a fault from one arm to the other and finishes
// into a TeleopReport. `crisp teleop` and `crisp record --teleop` run it.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/realtime.hpp"
#include "crisp/session/episode_recording.hpp"
#include "crisp/session/live_view.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/video_recording.hpp"
#include "crisp/teleop/teleop_bridge.hpp"

namespace crisp::session {

struct TeleopArm {
  std::string text;  // as the user wrote it, e.g. "fr3:sim"
  RobotDescription robot;
  BackendKind backend = BackendKind::kSim;
  std::string can_interface;  // backend kCan
};

struct TeleopConfig {
  TeleopArm leader, follower;
  double rate_hz = 1000.0;
  bool joint_mode = false;  // the follower tracks the leader's joints, not its end effector
  double stream_rate_hz = 30.0;
  // Pose mode: the follower takes the leader's velocity and acceleration into its law
  // (crisp.feedforward.enabled and .inertia); false: the follower preset's own settings.
  bool feedforward = true;
  control::FeedbackMode feedback_mode = control::FeedbackMode::kWrench;
  teleop::WrenchSource feedback_source = teleop::WrenchSource::kSensor;
  // The leader preset's feedback term, where given (NAN: the preset's value).
  double feedback_gain = NAN, feedback_damping = NAN, feedback_deadband = NAN,
         feedback_max_torque = NAN;
  double nullspace_hold = 2.0;  // the leader's nullspace stiffness toward its start (Nm/rad)
  teleop::PoseMappingConfig mapping;
  std::string operator_path = "circle";  // none: no virtual operator
  double operator_stiffness = 400.0, operator_size = 0.1, operator_period = 4.0;
  double press_depth = NAN;    // NAN: scene distance + 0.1 m
  std::string scene = "none";  // the follower's
  double scene_distance = 0.1;
  double duration_s = 0.0;
  double stop_after_fault_s = 1.0;
  double stop_damping_s = 0.5;
  double inject_fault_at_s = -1.0;  // a test fault on one side (< 0: none)
  teleop::Side inject_fault_side = teleop::Side::kLeader;
  loop::RealtimeOptions realtime;
  bool fast = false;
  std::string leader_preset = "gravity_compensation";
  std::string follower_preset;  // empty: cartesian_impedance (pose), joint_impedance (joint)
  std::string record_path;      // both arms per tick (CSV); empty: none
  std::string plot_path;        // an SVG of the follower's tracking; empty: none
  RecordingOptions recording;   // episodes of the follower
  // --view: the follower in the live view, its target the leader's (read only, or with
  // --view-control a page may stop both arms).
  std::optional<ViewChoice> view;
  // --video: a camera of the follower.
  std::optional<VideoChoice> video;
};

struct TeleopArmReport {
  std::string text, robot, backend, preset;
  std::uint64_t ticks = 0;
  bool safe_state = false;
  std::uint64_t overruns = 0;
  double max_torque_step = 0.0;
};

struct TeleopFaultReport {
  std::string robot;  // leader or follower
  std::string reason;
  std::uint64_t tick = 0;
  double t = 0.0;
  std::string detail;
};

struct TeleopReport {
  TeleopArmReport leader, follower;
  std::vector<TeleopFaultReport> faults;
  teleop::TeleopStatistics coupling;
  control::FeedbackParameters feedback;  // as the leader applied it
  bool has_operator = false;
  double duration_s = 0.0, wall_time_s = 0.0;
  std::string stopped_by;
  std::string record_path;  // empty: none
  std::uint64_t record_rows = 0;
  std::string plot_path;     // empty: none
  nlohmann::json recording;  // null without recording
  bool recording_failed = false;
  nlohmann::json video;  // VideoRecording::finish(); null without --video
  bool video_failed = false;
  std::vector<std::string> realtime_problems;
  nlohmann::json view;  // the live view's URL and counts; null without --view

  bool failed() const { return !faults.empty() || recording_failed || video_failed; }
};

class TeleopSession {
 public:
  // Assembles both arms and the coupling; SpecError for the caller's choices (naming LEADER
  // or FOLLOWER), std::runtime_error for files and devices. Nothing moves yet.
  explicit TeleopSession(const TeleopConfig& config);
  ~TeleopSession();
  TeleopSession(const TeleopSession&) = delete;
  TeleopSession& operator=(const TeleopSession&) = delete;

  // Activates both backends and starts the follower's loop, then the leader's.
  std::vector<std::string> start();
  // One look, every ~10 ms: a fault on one arm puts the other in its safe state. False once
  // both loops have ended.
  bool supervise();
  void requestDampedStop(const std::string& cause);
  void requestStop(const std::string& cause);
  const TeleopReport& finish();

  const loop::ControlLoop& leaderLoop() const;
  const loop::ControlLoop& followerLoop() const;
  const Transform& leaderStartPose() const;
  // The live view's page (TeleopConfig::view), bound from the constructor on; empty: none.
  std::string viewUrl() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
};

}  // namespace crisp::session
