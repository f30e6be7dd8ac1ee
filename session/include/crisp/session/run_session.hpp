#pragma once
// A run: a rig's robot under its controller in the real-time loop, with what feeds it and
// what it leaves. The session owns the controller, the loop, the target sources (a script, a
// stream of JSON lines, the DDS bridge), the log writer and the episode recording; it starts
// them in order (the backend is activated last before the first tick), supervises the run
// and finishes it into a RunReport. Every command that runs one arm, and the Python module,
// run it through here.
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/realtime.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "crisp/loop/target_stream.hpp"
#include "crisp/loop/watchdog.hpp"
#include "crisp/session/episode_recording.hpp"
#include "crisp/session/live_parameters.hpp"
#include "crisp/session/live_view.hpp"
#include "crisp/session/pick_and_place_run.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/video_recording.hpp"

namespace crisp::session {

// Where `crisp run --dds` publishes and listens (crisp-run(1), DDS).
struct DdsChoice {
  int domain = 0;
  std::string ns;
  std::string interface;  // empty: loopback
  double pose_rate_hz = 500.0;
  double joint_rate_hz = 1000.0;
  bool report_to_stderr = true;
};

// True when this build has the DDS bridge (Cyclone DDS); without it a DDS choice is refused.
bool ddsAvailable();

// What writes the targets. At most one writer per kind of target: the loop refuses a second.
struct TargetSources {
  std::string demo;  // a built-in pattern: figure-eight, circle, step
  double demo_rate_hz = 10.0;
  std::string csv;  // a CSV file of timed targets
  // A script of the caller's (e.g. an excitation trajectory), named for the summary.
  std::optional<loop::TargetSchedule> script;
  std::string script_name;
  // JSON lines: read from stream_fd on a thread of their own (stdin: 0), or, with fd -1,
  // handed to stream() one at a time by the caller.
  bool stream = false;
  int stream_fd = 0;
  std::string stream_name = "stdin";
  std::optional<DdsChoice> dds;
};

struct SessionConfig {
  double duration_s = 0.0;  // 0: until stopped (a CSV script: its last time + 2 s)
  loop::WatchdogConfig watchdog;
  loop::RealtimeOptions realtime;
  double stop_after_fault_s = 1.0;  // < 0: stay in the safe state until stopped
  double stop_damping_s = 0.5;
  std::string log_path;   // the log CSV; empty: none
  bool keep_log = false;  // without a log file: keep the log ring for the caller to drain
  // Loop time between RSS samples; doubled (every other sample dropped) whenever the report
  // would hold more than kMaxMemorySamples, so any run and interval give a bounded summary.
  double memory_interval_s = 60.0;
  TargetSources targets;
  RecordingOptions recording;
  std::string command = "run";     // what the episode file's env_args name
  std::optional<ViewChoice> view;  // --view: the live view in a browser
  // --video: a camera's video of the run.
  std::optional<VideoChoice> video;
};

struct FaultReport {
  std::string reason;
  std::uint64_t tick = 0;
  double t = 0.0;
  std::string detail;
};

inline constexpr std::size_t kMaxMemorySamples = 256;

struct MemorySample {
  double t_s = 0.0;
  long rss_kb = -1, peak_rss_kb = -1;
};

struct CanMotorReport {
  std::string joint, model;
  std::uint64_t replies = 0, missing = 0, late = 0, malformed = 0, send_failures = 0;
  std::uint64_t max_consecutive_misses = 0;
  int status = 0;
  int temperature_c = 0;
};

struct CanReport {
  std::vector<CanMotorReport> motors;
  std::uint64_t unknown_frames = 0;
  std::string fault;  // empty: none
};

struct RunReport {
  std::string robot, backend, preset, targets;
  std::string stopped_by;  // duration, stop, fault, signal, recording quit
  double rate_hz = 0.0;
  bool fast = false;
  double stall_limit_s = 0.0;  // the loop_stall bound in force (not checked when fast)
  const loop::LoopStatistics* statistics = nullptr;  // the loop's, final
  loop::HardLimits hard;                             // the hard layer the loop applied (the rig's)
  std::vector<FaultReport> faults;
  loop::RealtimeReport realtime;
  std::string input_error;  // the target stream's first invalid line
  // Run-time parameter changes refused (the running parameters kept), and why (the first
  // loop::TargetStream::kMaxRefusalsKept).
  std::uint64_t parameter_refusals = 0;  // on the stream, over DDS and from the view
  std::vector<std::string> parameter_refusal_reasons;
  // What ran at the end: the preset's name (a switch_preset's), a load_parameters file's
  // path; empty when the run took no parameter changes (no stream, no DDS).
  std::string running_parameters;
  std::string backend_error;  // why the backend failed, after a fault
  std::string log_path;       // empty: no log
  std::uint64_t log_rows = 0;
  std::string log_error;
  long peak_rss_kb = -1, rss_kb = -1;
  std::vector<MemorySample> memory;
  std::optional<CanReport> can;
  nlohmann::json dds;        // the bridge's statistics; null without DDS
  nlohmann::json recording;  // crisp-record(1)'s summary; null without recording
  nlohmann::json view;       // the live view's URL and counts; null without --view
  nlohmann::json video;      // VideoRecording::finish(); null without --video
  bool recording_failed = false;
  bool video_failed = false;
  // --demo pick-and-place: how it went.
  std::optional<PickAndPlaceReport> pick_and_place;
  // With a gripper: the last tick's record (its gripper_* fields), for the summary.
  std::optional<loop::TickRecord> gripper;

  bool failed() const;  // a fault, a lost log or episode, an invalid input line, a video not
                        // written
};

class RunSession {
 public:
  // Everything that can be wrong is checked here (SpecError for the caller's choices,
  // std::runtime_error for files and DDS), before the robot moves. The rig must outlive the
  // session.
  RunSession(Rig& rig, const SessionConfig& config);
  ~RunSession();  // stops
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  // Activates the backend (a CAN bus enables its motors: nothing fails after it), starts the
  // log writer, the loop, the target sources and the recording; signals are left to the
  // calling thread. Returns what the real-time settings came to.
  loop::RealtimeReport start();
  // One look at the run, every few tens of milliseconds: a failed log writer is a fault
  // (an unrecorded run is not what was asked for), memory is sampled. False once it ended.
  bool supervise();
  // Brings the arm to rest first, then stops (the safe state's damping); `cause` is what the
  // report's stopped_by says (e.g. "signal").
  void requestDampedStop(const std::string& cause);
  void requestStop(const std::string& cause);
  // Waits for the loop, closes the log and the recording; idempotent.
  const RunReport& finish();

  loop::ControlLoop& loop() noexcept { return *loop_; }
  const loop::ControlLoop& loop() const noexcept { return *loop_; }
  // The JSON-lines parser (TargetSources::stream), e.g. to hand it lines at chosen ticks.
  loop::TargetStream* stream() noexcept { return stream_.get(); }
  // The running parameters' owner (with a stream or DDS; else null): run-time requests.
  LiveParameters* liveParameters() noexcept;
  const std::string& targetsName() const noexcept { return targets_name_; }
  double durationS() const noexcept { return duration_s_; }
  // The live view's page (SessionConfig::view), bound from the constructor on; empty: none.
  std::string viewUrl() const;

 private:
  struct Parts;
  void sampleMemory();

  Rig& rig_;
  SessionConfig config_;
  std::string targets_name_;
  double duration_s_ = 0.0;
  std::unique_ptr<Parts> parts_;
  std::unique_ptr<loop::ControlLoop> loop_;
  std::unique_ptr<loop::TargetStream> stream_;
  std::string stop_cause_;
  loop::RealtimeReport report_realtime_;
  double next_memory_sample_s_ = 0.0;
  double memory_interval_s_ = 0.0;
  bool started_ = false;
  std::optional<RunReport> report_;
};

}  // namespace crisp::session
