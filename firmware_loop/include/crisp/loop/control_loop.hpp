#pragma once
// The real-time loop: a thread named crisp-loop that, every period (absolute deadlines on
// CLOCK_MONOTONIC), reads the backend, updates the control law with the newest targets
// and parameters, runs the safety stage and writes the torque.
//
// Crossings, all lock-free and single-writer:
//   in:  pose, joint, wrench, stiffness, gripper and trajectory target mailboxes and a parameter
//        mailbox
//        (triple buffers: the loop takes the newest value at a tick boundary, never waits);
//   out: a state mailbox (seqlock, any number of readers) and an SPSC ring of TickRecords
//        for a log writer (full ring: counted, never waited for).
// A writer claims the mailboxes it writes before the loop starts (claimTargets,
// claimParameters) and publishes through what the claim returns; a second claim of a held
// mailbox is refused (ClaimError naming both sources). Different mailboxes may have
// different writers. A scripted schedule (LoopConfig::schedule) is such a writer too: the
// loop claims its kinds at construction and publishes its samples at the start of a tick.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/control/controller.hpp"
#include "crisp/control/gripper.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/joint_target.hpp"
#include "crisp/loop/loop_statistics.hpp"
#include "crisp/loop/parameter_publisher.hpp"
#include "crisp/loop/realtime.hpp"
#include "crisp/loop/reference_trajectory.hpp"
#include "crisp/loop/safety.hpp"
#include "crisp/loop/sample_clock.hpp"
#include "crisp/loop/seqlock.hpp"
#include "crisp/loop/spsc_ring.hpp"
#include "crisp/loop/target_kinds.hpp"
#include "crisp/loop/target_publisher.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "crisp/loop/tick_record.hpp"
#include "crisp/loop/triple_buffer.hpp"
#include "crisp/loop/watchdog.hpp"
#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"

namespace crisp::loop {

struct LoopConfig {
  double rate_hz = 1000.0;
  std::uint64_t max_ticks = 0;  // stop after this many ticks; 0: run until requestStop()
  WatchdogConfig watchdog;
  SafetyConfig safety;
  RealtimeOptions realtime;
  // After a fault, stop this many seconds later (logging the safe state meanwhile);
  // < 0: stay in the safe state until stopped.
  double stop_after_fault_s = -1.0;
  // requestDampedStop(): this many seconds of the safe state's torque (damping, reached at the
  // torque-rate limit) before the loop ends, so an arm in motion comes to rest first.
  double stop_damping_s = 0.0;
  std::size_t log_capacity = 0;  // TickRecords in the log ring (power of two); 0: no ring
  // With a free-running backend only: wait for ring space instead of dropping, so that no
  // record is lost (there is no deadline to miss).
  bool wait_for_log_space = false;
  // Samples for an episode recorder: the ticks at sample_fps (sampleTick) also go to a
  // second SPSC ring of this capacity (power of two; 0: none). A free-running loop waits
  // while 64 samples (or a full ring) wait there (no deadline to miss; it keeps near the
  // recorder), a real-time one drops and counts.
  double sample_fps = 0.0;
  std::size_t sample_capacity = 0;
  // An episode recorder's 1 kHz control stream: every tick also goes to a third SPSC ring of
  // this capacity (power of two; 0: none), waited for like the sample ring.
  std::size_t control_capacity = 0;
  // Frames for a video (crisp-run(1), --video): the ticks at frame_fps go to a third SPSC ring
  // of this capacity (power of two; 0: none), for a thread that renders and encodes them. The
  // same policy as the samples': a free-running loop waits, a real-time one drops and counts.
  double frame_fps = 0.0;
  std::size_t frame_capacity = 0;
  // Scripted targets; must outlive the loop. The loop claims the pose and joint mailboxes
  // its samples write, under schedule_source. Its samples do not arm the watchdog (a script
  // is never silent) and do not count as targets_received.
  const TargetSchedule* schedule = nullptr;
  std::string schedule_source = "scripted targets";
  // Called on the loop thread just before the first tick and just after the last (for
  // instrumentation such as allocation counters). Plain function pointers: no heap.
  void (*on_ticks_begin)() = nullptr;
  void (*on_ticks_end)() = nullptr;
  // The robot's gripper, run beside the arm when the backend has one (hasGripper()); a
  // gripper here and none in the backend (or the reverse) is a configuration error.
  std::optional<control::GripperParameters> gripper;
  // Probes: at the first tick at or after each of these loop times (s, increasing), that
  // tick's record is kept (probes() after join()): what a script's phases ended in (the
  // object lifted, held, placed) without keeping a log. At most kMaxProbes.
  std::vector<double> probe_times;
};
inline constexpr std::size_t kMaxProbes = 16;

class ControlLoop {
 public:
  // model, backend and law must outlive the loop. Throws std::invalid_argument for a bad
  // configuration (rate, sizes), ClaimError if the schedule's mailboxes are taken.
  ControlLoop(const Model& model, Backend& backend, ControlLaw& law, const LoopConfig& config);
  ~ControlLoop();  // stops and joins
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // Reads the backend once (the initial state: filters and targets start there), starts the
  // crisp-loop thread with the real-time settings and returns what they came to. Throws
  // std::runtime_error if the first read fails, or if settings are refused with kRequire.
  RealtimeReport start();
  void requestStop() noexcept;  // ends the loop after the current tick
  // Brings the arm to rest first: stop_damping_s of the safe state's torque (flag
  // kLoopFlagStopping, not a fault), then the loop ends. Async-signal-safe.
  void requestDampedStop() noexcept;
  // A fault from outside the loop: kExternal when a target stream found invalid input,
  // kLogWriteFailed when the log writer failed. The first request's reason is reported.
  void requestFault(FaultReason reason = FaultReason::kExternal) noexcept;
  bool running() const noexcept;  // started and not finished
  void join();                    // waits for the thread; statistics() are final after it

  // Mailboxes in: the write ends, for a writer named source ("stdin", "DDS topics"), held
  // until the publisher is destroyed. At configuration time (before start(), never from the
  // tick). Throws ClaimError naming both sources when one of the kinds already has a writer
  // (then nothing is claimed).
  TargetPublisher claimTargets(const std::string& source, TargetKinds kinds);
  ParameterPublisher claimParameters(const std::string& source);
  // Who writes a kind's targets now; empty: nobody.
  std::string targetWriter(TargetKind kind) const;

  // Out. The newest tick's record; returns the number of ticks published so far.
  std::uint64_t latestState(TickRecord& out) const noexcept { return state_.load(out); }
  SpscRing<TickRecord>* logRing() noexcept { return ring_.get(); }
  SpscRing<TickRecord>* sampleRing() noexcept { return sample_ring_.get(); }
  SpscRing<TickRecord>* controlRing() noexcept { return control_ring_.get(); }
  SpscRing<TickRecord>* frameRing() noexcept { return frame_ring_.get(); }
  std::uint64_t ticks() const noexcept { return ticks_done_.load(std::memory_order_acquire); }

  double period() const noexcept { return period_s_; }
  const Model& model() const noexcept { return model_; }
  // The state read by start() and the end-effector pose there.
  const BackendState& initialState() const noexcept { return initial_state_; }
  const Transform& initialPose() const noexcept { return initial_pose_; }
  const LoopStatistics& statistics() const noexcept { return stats_; }
  // The records of LoopConfig::probe_times the run reached; empty until the loop has ended.
  std::vector<TickRecord> probes() const;
  const SafetyConfig& safety() const noexcept { return config_.safety; }
  // The gripper the loop runs (LoopConfig::gripper), if any.
  const std::optional<control::GripperParameters>& gripper() const noexcept {
    return config_.gripper;
  }

 private:
  void run() noexcept;
  // lateness_ns: how much longer than a period since the previous tick's start (the first
  // tick: its wake-up latency), i.e. how long the last torque stood beyond its period.
  void tick(std::uint64_t index, std::int64_t latency_ns, std::int64_t lateness_ns,
            std::int64_t wake_ns, bool overrun) noexcept;
  void takeTargets(double now, std::uint32_t& flags) noexcept;
  void publishScript(const ScheduledTarget& sample, double now) noexcept;
  // Trajectories: a new one starts from the reference in force now; each tick, the reference
  // becomes the targets (and the gripper's command), or a held pose its velocity estimate.
  void startTrajectory(const TargetTrajectory& trajectory, double now) noexcept;
  void followReference(double now, std::uint32_t& flags) noexcept;
  void estimateHeldVelocity(const Transform& pose, double now) noexcept;
  // How to follow trajectories, from the law's active parameters.
  void takeTrajectorySettings() noexcept;
  void enterFault(const FaultEvent& event) noexcept;
  const Transform& measuredPose(const VectorX& q) noexcept;
  // The gripper's stages of a tick: its reading checked with the arm's state (a fault puts
  // both in the safe state at this tick), its force computed and handed to the backend.
  void checkGripperReading(FaultEvent event) noexcept;
  void commandGripper(std::uint32_t& flags) noexcept;

  const Model& model_;
  Backend& backend_;
  ControlLaw& law_;
  LoopConfig config_;
  double period_s_;
  std::int64_t period_ns_;
  std::int64_t stall_limit_ns_ = 0;  // 0: not checked
  bool free_running_ = false;

  // Mailboxes.
  TripleBuffer<Transform> pose_in_{"pose targets"};
  TripleBuffer<JointTarget> joint_in_{"joint targets"};
  TripleBuffer<Vector6> wrench_in_{"wrench targets"};
  TripleBuffer<Matrix6> stiffness_in_{"stiffness targets"};
  TripleBuffer<control::GripperCommand> gripper_in_{"gripper targets"};
  TripleBuffer<TargetTrajectory> trajectory_in_{"trajectory targets"};
  TripleBuffer<control::ControllerParameters> parameters_in_{"controller parameters"};
  Seqlock<TickRecord> state_;
  std::unique_ptr<SpscRing<TickRecord>> ring_;
  std::unique_ptr<SpscRing<TickRecord>> sample_ring_;
  std::unique_ptr<SpscRing<TickRecord>> control_ring_;
  std::uint64_t samples_taken_ = 0;
  std::uint64_t next_sample_tick_ = 0;
  std::unique_ptr<SpscRing<TickRecord>> frame_ring_;
  std::uint64_t frames_taken_ = 0;
  std::uint64_t next_frame_tick_ = 0;

  // Loop-thread state.
  Data data_;
  BackendState backend_state_;
  BackendState initial_state_;
  Transform initial_pose_;
  control::Targets targets_;
  VectorX tau_cmd_;
  VectorX tau_previous_;
  VectorX safe_tau_;
  VectorX hard_step_;  // the hard torque-rate limit as Nm per tick at this rate
  Watchdog watchdog_;
  bool gripper_active_ = false;
  control::GripperControl gripper_;
  double gripper_force_ = 0.0;  // written to the backend this tick
  // The schedule's writer (after the mailboxes: released before they go) and the kinds it
  // writes, whose values neither arm the watchdog nor count as received.
  std::optional<TargetPublisher> schedule_publisher_;
  TargetKinds scripted_kinds_;
  std::size_t schedule_cursor_ = 0;
  const ScheduledTarget* schedule_sample_ = nullptr;
  bool schedule_gripper_sent_ = false;
  control::GripperCommand schedule_gripper_;  // the script's last published
  bool joint_target_given_ = false;
  // Trajectories.
  ReferenceTrajectory reference_;
  ReferenceState reference_state_;
  ReferenceLimits reference_limits_;
  bool interpolate_schedule_ = false;
  bool estimate_held_velocity_ = false;
  bool trajectory_switched_ = false;  // a trajectory started at this tick
  double reference_stamp_ = 0.0;      // the stamp (or arrival) of the one in force
  Transform law_reference_pose_;      // the law's filtered target at the last tick
  Vector6 previous_reference_twist_ = Vector6::Zero();
  Transform held_pose_previous_;      // the single pose target before the newest
  double held_pose_time_ = -1.0;      // the newest's arrival (s; < 0: none yet)
  double held_interval_ = 0.0;        // between the last two arrivals
  double trajectory_gripper_ = -1.0;  // the opening a trajectory commanded last (m)
  std::unique_ptr<TargetTrajectory> script_trajectory_;  // an interpolated script's window
  double max_delta_tau_ = 0.0;
  int backend_not_ok_run_ = 0;
  bool faulted_ = false;
  std::uint64_t fault_stop_tick_ = 0;
  bool stopping_ = false;  // in a damped stop, until stopping_end_tick_
  std::uint64_t stopping_end_tick_ = 0;
  std::uint32_t fault_reasons_seen_ = 0;
  LoopStatistics stats_;
  TickRecord record_;
  std::array<TickRecord, kMaxProbes> probes_{};
  std::size_t probes_taken_ = 0;

  std::thread thread_;
  std::atomic<int> go_{0};  // 0: wait, 1: tick, -1: leave without ticking
  std::atomic<bool> stop_{false};
  std::atomic<bool> damped_stop_{false};
  std::atomic<FaultReason> external_fault_{FaultReason::kNone};  // the first request's reason
  std::atomic<bool> finished_{false};
  std::atomic<std::uint64_t> ticks_done_{0};
  bool started_ = false;
};

}  // namespace crisp::loop
