#include "crisp/loop/control_loop.hpp"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/algorithms/lie.hpp"

namespace crisp::loop {
namespace {

// A free-running loop waits while this many samples wait for the recorder (2 s at 30 fps).
constexpr std::size_t kFreeRunningSampleLead = 64;

std::int64_t nowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec toTimespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

bool finiteOfSize(const VectorX& v, int n) noexcept { return v.size() == n && v.allFinite(); }

void copyVector(const VectorX& from, double* to, int n) noexcept {
  for (int i = 0; i < n; ++i) to[i] = i < from.size() ? from[i] : 0.0;
}

// Touches the stack the loop will use, so that its pages fault in before the first tick.
__attribute__((noinline)) void prefaultStack() noexcept {
  volatile unsigned char stack[64 * 1024];
  for (std::size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
}

}  // namespace

ControlLoop::ControlLoop(const Model& model, Backend& backend, ControlLaw& law,
                         const LoopConfig& config)
    : model_(model),
      backend_(backend),
      law_(law),
      config_(config),
      data_(model),
      watchdog_(config.watchdog) {
  if (!(config.rate_hz >= 1.0 && config.rate_hz <= 100000.0))
    throw std::invalid_argument("loop rate must be within 1..100000 Hz, got " +
                                std::to_string(config.rate_hz));
  const int n = model.dof();
  if (backend.dof() != n)
    throw std::invalid_argument("backend " + backend.name() + " has " +
                                std::to_string(backend.dof()) + " joints, the model " +
                                std::to_string(n));
  const SafetyConfig& safety = config.safety;
  if (safety.safe_state == SafeState::kJointDamping && safety.safe_damping.size() != 0 &&
      safety.safe_damping.size() != n)
    throw std::invalid_argument("safe_damping has " + std::to_string(safety.safe_damping.size()) +
                                " values; expected one per joint (" + std::to_string(n) + ")");
  if (safety.backend_timeout_ticks < 1)
    throw std::invalid_argument("backend timeout must be at least 1 tick");
  if (!(safety.stall_limit_s >= 0.0) || !std::isfinite(safety.stall_limit_s))
    throw std::invalid_argument("the stall limit must be >= 0 s (0: off), got " +
                                std::to_string(safety.stall_limit_s));
  stall_limit_ns_ = std::llround(safety.stall_limit_s * 1e9);
  for (const auto& [name, values] :
       {std::pair<const char*, const VectorX*>{"torque", &safety.hard.torque},
        {"torque_rate", &safety.hard.torque_rate},
        {"velocity", &safety.hard.velocity}}) {
    if (values->size() != 0 && values->size() != n)
      throw std::invalid_argument(std::string("hard limits: ") + name + " has " +
                                  std::to_string(values->size()) +
                                  " values; expected one per joint (" + std::to_string(n) + ")");
    if (values->size() != 0 && !(values->minCoeff() >= 0.0 && values->allFinite()))
      throw std::invalid_argument(std::string("hard limits: ") + name +
                                  " must be finite and >= 0 (0: none)");
  }
  period_s_ = 1.0 / config.rate_hz;
  period_ns_ = std::llround(1e9 / config.rate_hz);
  if (config.gripper.has_value() != backend.hasGripper())
    throw std::invalid_argument(config.gripper ? "the robot has a gripper but backend " +
                                                     backend.name() + " drives none"
                                               : "backend " + backend.name() +
                                                     " drives a gripper the robot does not "
                                                     "declare (gripper: in its preset)");
  if (config.gripper) {
    if (const char* problem = control::gripperParametersProblem(*config.gripper); *problem)
      throw std::invalid_argument(std::string("gripper: ") + problem);
    gripper_active_ = true;
    gripper_ = control::GripperControl(*config.gripper);
  }
  if (config.probe_times.size() > kMaxProbes)
    throw std::invalid_argument("at most " + std::to_string(kMaxProbes) + " probe times, got " +
                                std::to_string(config.probe_times.size()));
  for (std::size_t i = 0; i < config.probe_times.size(); ++i)
    if (!std::isfinite(config.probe_times[i]) ||
        (i > 0 && config.probe_times[i] < config.probe_times[i - 1]))
      throw std::invalid_argument("probe times must be finite and increasing");
  if (config.log_capacity > 0) ring_ = std::make_unique<SpscRing<TickRecord>>(config.log_capacity);
  if (config.sample_capacity > 0) {
    if (!(config.sample_fps > 0.0 && config.sample_fps <= config.rate_hz))
      throw std::invalid_argument("sample rate must be within 0..loop rate (" +
                                  std::to_string(config.rate_hz) + " Hz), got " +
                                  std::to_string(config.sample_fps));
    sample_ring_ = std::make_unique<SpscRing<TickRecord>>(config.sample_capacity);
  }
  if (config.control_capacity > 0)
    control_ring_ = std::make_unique<SpscRing<TickRecord>>(config.control_capacity);
  if (config.frame_capacity > 0) {
    if (!(config.frame_fps > 0.0 && config.frame_fps <= config.rate_hz))
      throw std::invalid_argument("frame rate must be within 0..loop rate (" +
                                  std::to_string(config.rate_hz) + " Hz), got " +
                                  std::to_string(config.frame_fps));
    frame_ring_ = std::make_unique<SpscRing<TickRecord>>(config.frame_capacity);
  }
  tau_cmd_ = VectorX::Zero(n);
  tau_previous_ = VectorX::Zero(n);
  safe_tau_ = VectorX::Zero(n);
  hard_step_ = hardTorqueStep(safety.hard, n, config.rate_hz);
  record_.dof = n;
  takeTrajectorySettings();
  if (config.schedule != nullptr) {
    scripted_kinds_ = config.schedule->kinds();
    // An interpolated script follows its samples as trajectories.
    if (interpolate_schedule_ && (scripted_kinds_.contains(TargetKind::kPose) ||
                                  scripted_kinds_.contains(TargetKind::kJoint))) {
      scripted_kinds_ = scripted_kinds_ | TargetKind::kTrajectory;
    }
    if (scripted_kinds_.contains(TargetKind::kTrajectory))
      script_trajectory_ = std::make_unique<TargetTrajectory>();
    if (!scripted_kinds_.empty())
      schedule_publisher_.emplace(claimTargets(config.schedule_source, scripted_kinds_));
  }
}

ControlLoop::~ControlLoop() {
  requestStop();
  if (thread_.joinable()) {
    if (go_.load() == 0) {
      go_.store(-1);
      go_.notify_one();
    }
    thread_.join();
  }
}

RealtimeReport ControlLoop::start() {
  if (started_) throw std::logic_error("ControlLoop::start called twice");
  const int n = model_.dof();
  free_running_ = backend_.freeRunning();

  if (const BackendStatus status = backend_.read(initial_state_); status != BackendStatus::kOk) {
    const std::string why = backend_.lastError();
    throw std::runtime_error("backend " + backend_.name() + ": the first read failed" +
                             (why.empty() ? std::string() : ": " + why));
  }
  int joint = -1;
  double value = 0.0;
  if (const FaultReason reason =
          checkMeasuredState(model_, config_.safety, initial_state_, joint, value);
      reason != FaultReason::kNone) {
    FaultEvent event;
    event.reason = reason;
    event.joint = joint;
    event.value = value;
    throw std::runtime_error(
        "not starting: the initial state is unsafe: " +
        describeFault(event, model_, config_.safety.joint_limit_margin, config_.safety.hard));
  }
  if (initial_state_.q.size() != n || initial_state_.qd.size() != n)
    throw std::runtime_error("backend " + backend_.name() + ": the first read gave " +
                             std::to_string(initial_state_.q.size()) + " positions, expected " +
                             std::to_string(n));
  backend_state_ = initial_state_;
  law_.reset(initial_state_);
  max_delta_tau_ = law_.maxDeltaTau();

  initial_pose_ = framePose(model_, data_, initial_state_.q, model_.end_effector);
  targets_.pose = initial_pose_;
  targets_.q = initial_state_.q;
  targets_.qd = VectorX::Zero(n);
  targets_.wrench.setZero();
  targets_.stiffness.setZero();
  targets_.has_stiffness = false;
  targets_.feedback_torque = VectorX::Zero(n);
  targets_.reference_qd.resize(0);
  law_reference_pose_ = initial_pose_;
  if (gripper_active_) {
    const GripperReading& g = initial_state_.gripper;
    if (!g.present || !std::isfinite(g.opening))
      throw std::runtime_error("backend " + backend_.name() +
                               ": the first read gave no gripper opening");
    gripper_.reset(g.opening);
  }
  stats_.period_s = period_s_;
  stats_.free_running = free_running_;

  RealtimeReport report;
  report.mode = config_.realtime.mode;
  lockMemory(config_.realtime, report);
  thread_ = std::thread([this] {
    int go = 0;
    while ((go = go_.load(std::memory_order_acquire)) == 0) go_.wait(0, std::memory_order_acquire);
    if (go > 0) {
      run();
    } else {
      finished_.store(true, std::memory_order_release);
    }
  });
  pthread_setname_np(thread_.native_handle(), "crisp-loop");
  applyThreadSettings(thread_.native_handle(), config_.realtime, report);
  if (config_.realtime.mode == RealtimeMode::kRequire && !report.complete()) {
    go_.store(-1, std::memory_order_release);
    go_.notify_one();
    thread_.join();
    std::string message = "--realtime=require: not starting:";
    for (const std::string& problem : report.problems) message += "\n  " + problem;
    throw std::runtime_error(message);
  }
  started_ = true;
  go_.store(1, std::memory_order_release);
  go_.notify_one();
  return report;
}

void ControlLoop::requestStop() noexcept { stop_.store(true, std::memory_order_release); }
void ControlLoop::requestDampedStop() noexcept {
  damped_stop_.store(true, std::memory_order_release);
}

void ControlLoop::requestFault(FaultReason reason) noexcept {
  FaultReason none = FaultReason::kNone;
  external_fault_.compare_exchange_strong(none, reason, std::memory_order_acq_rel);
}

bool ControlLoop::running() const noexcept {
  return started_ && !finished_.load(std::memory_order_acquire);
}

void ControlLoop::join() {
  if (thread_.joinable()) thread_.join();
}

std::vector<TickRecord> ControlLoop::probes() const {
  const std::size_t taken = finished_.load(std::memory_order_acquire) ? probes_taken_ : 0;
  return {probes_.begin(), probes_.begin() + static_cast<std::ptrdiff_t>(taken)};
}

TargetPublisher ControlLoop::claimTargets(const std::string& source, TargetKinds kinds) {
  // Claimed one by one into the publisher: if one is refused, the ones before it are
  // released with it.
  TargetPublisher publisher(model_.dof());
  if (kinds.contains(TargetKind::kPose)) publisher.pose_.emplace(pose_in_.claimWriter(source));
  if (kinds.contains(TargetKind::kJoint)) publisher.joint_.emplace(joint_in_.claimWriter(source));
  if (kinds.contains(TargetKind::kWrench))
    publisher.wrench_.emplace(wrench_in_.claimWriter(source));
  if (kinds.contains(TargetKind::kStiffness))
    publisher.stiffness_.emplace(stiffness_in_.claimWriter(source));
  if (kinds.contains(TargetKind::kGripper))
    publisher.gripper_.emplace(gripper_in_.claimWriter(source));
  if (kinds.contains(TargetKind::kTrajectory))
    publisher.trajectory_.emplace(trajectory_in_.claimWriter(source));
  return publisher;
}

ParameterPublisher ControlLoop::claimParameters(const std::string& source) {
  return ParameterPublisher(parameters_in_.claimWriter(source));
}

std::string ControlLoop::targetWriter(TargetKind kind) const {
  switch (kind) {
    case TargetKind::kPose:
      return pose_in_.writer();
    case TargetKind::kJoint:
      return joint_in_.writer();
    case TargetKind::kWrench:
      return wrench_in_.writer();
    case TargetKind::kStiffness:
      return stiffness_in_.writer();
    case TargetKind::kGripper:
      return gripper_in_.writer();
    case TargetKind::kTrajectory:
      return trajectory_in_.writer();
  }
  return {};
}

const Transform& ControlLoop::measuredPose(const VectorX& q) noexcept {
  return framePose(model_, data_, q, model_.end_effector);
}

void ControlLoop::enterFault(const FaultEvent& event) noexcept {
  const auto bit = 1u << static_cast<unsigned>(event.reason);
  if ((fault_reasons_seen_ & bit) == 0 && stats_.fault_count < kMaxFaultEvents) {
    fault_reasons_seen_ |= bit;
    stats_.faults[stats_.fault_count++] = event;
  }
  if (!faulted_) {
    faulted_ = true;
    fault_stop_tick_ =
        event.tick + static_cast<std::uint64_t>(std::llround(
                         std::fmax(0.0, config_.stop_after_fault_s) * config_.rate_hz));
  }
}

void ControlLoop::takeTargets(double now, std::uint32_t& flags) noexcept {
  // Scripted targets: the sample in force now, published when it changes (the schedule is
  // one more writer; it runs here, on the loop's clock, so that --fast runs repeat exactly).
  if (schedule_publisher_) {
    const ScheduledTarget* sample = config_.schedule->at(now, schedule_cursor_);
    if (sample != nullptr && sample != schedule_sample_) {
      schedule_sample_ = sample;
      publishScript(*sample, now);
    }
  }
  // Mailboxes: a fresh value resets its kind's watchdog, unless a script wrote it.
  const auto received = [&](TargetKind kind) {
    if (scripted_kinds_.contains(kind)) return;
    watchdog_.fresh(kind, now);
    ++stats_.targets_received[static_cast<int>(kind)];
  };
  if (pose_in_.update()) {
    // A single target takes over from a trajectory (the target filter starts where its
    // reference was).
    if (reference_.active() && reference_.space() == TrajectorySpace::kPose) reference_.stop();
    targets_.pose = pose_in_.read();
    if (estimate_held_velocity_) estimateHeldVelocity(targets_.pose, now);
    received(TargetKind::kPose);
  }
  if (joint_in_.update()) {
    if (reference_.active() && reference_.space() == TrajectorySpace::kJoint) reference_.stop();
    targets_.q = joint_in_.read().q;
    targets_.qd = joint_in_.read().qd;
    joint_target_given_ = true;
    received(TargetKind::kJoint);
  }
  if (wrench_in_.update()) {
    targets_.wrench = wrench_in_.read();
    received(TargetKind::kWrench);
  }
  if (stiffness_in_.update()) {
    targets_.stiffness = stiffness_in_.read();
    targets_.has_stiffness = true;
    received(TargetKind::kStiffness);
  }
  if (gripper_in_.update()) {
    if (gripper_active_) gripper_.command(gripper_in_.read());
    received(TargetKind::kGripper);
  }
  if (trajectory_in_.update()) {
    const TargetTrajectory& trajectory = trajectory_in_.read();
    const double stamp = trajectory.has_stamp ? trajectory.stamp : now;
    if (reference_.active() && stamp < reference_stamp_) {
      ++stats_.trajectories_stale;  // overtaken in transit by a newer one
    } else if (trajectoryUsable(trajectory, model_,
                                gripper_active_ ? &gripper_.parameters() : nullptr, now)) {
      reference_stamp_ = stamp;
      startTrajectory(trajectory, now);
      received(TargetKind::kTrajectory);
    } else {
      ++stats_.trajectories_refused;
    }
  }
  followReference(now, flags);
  // Silent kinds: hold what is measured now. A pose or joint target that a trajectory drives is
  // the trajectory's to hold.
  const bool pose_followed = reference_.active() && reference_.space() == TrajectorySpace::kPose;
  const bool joint_followed = reference_.active() && reference_.space() == TrajectorySpace::kJoint;
  if (!pose_followed && watchdog_.goesStale(TargetKind::kPose, now) &&
      backend_state_.q.allFinite()) {
    targets_.pose = measuredPose(backend_state_.q);
    held_pose_time_ = -1.0;
    targets_.has_reference_motion = false;
  }
  if (!joint_followed && watchdog_.goesStale(TargetKind::kJoint, now) &&
      backend_state_.q.allFinite()) {
    targets_.q = backend_state_.q;
    targets_.qd.setZero();
  }
  if (watchdog_.goesStale(TargetKind::kTrajectory, now) && reference_.active()) {
    reference_.stop();
    targets_.smooth_reference = false;
    targets_.has_reference_motion = false;
    targets_.reference_qd.resize(0);
    if (backend_state_.q.allFinite()) {
      targets_.pose = measuredPose(backend_state_.q);
      targets_.q = backend_state_.q;
      targets_.qd.setZero();
    }
  }
  if (watchdog_.holding(TargetKind::kTrajectory)) flags |= kLoopFlagWatchdogTrajectory;
  if (watchdog_.goesStale(TargetKind::kWrench, now)) targets_.wrench.setZero();
  if (watchdog_.goesStale(TargetKind::kStiffness, now)) targets_.has_stiffness = false;
  (void)watchdog_.goesStale(TargetKind::kGripper, now);  // counted; the target is held
  if (watchdog_.holding(TargetKind::kPose)) flags |= kLoopFlagWatchdogPose;
  if (watchdog_.holding(TargetKind::kJoint)) flags |= kLoopFlagWatchdogJoint;
  if (watchdog_.holding(TargetKind::kWrench)) flags |= kLoopFlagWatchdogWrench;
  if (watchdog_.holding(TargetKind::kStiffness)) flags |= kLoopFlagWatchdogStiffness;
}

void ControlLoop::publishScript(const ScheduledTarget& sample, double now) noexcept {
  TargetPublisher& publisher = *schedule_publisher_;
  if (sample.trajectory) {
    // A repeating script's chunks come again each period, stamped on this period's clock.
    const TargetTrajectory& chunk = *sample.trajectory;
    const double period = config_.schedule->repeatPeriod();
    if (period > 0.0 && chunk.has_stamp) {
      TargetTrajectory& shifted = *script_trajectory_;
      shifted.space = chunk.space;
      shifted.has_stamp = true;
      shifted.stamp = chunk.stamp + (now - std::fmod(now, period));
      shifted.size = chunk.size;
      std::copy_n(chunk.points.begin(), chunk.size, shifted.points.begin());
      publisher.publishTrajectory(shifted);
    } else {
      publisher.publishTrajectory(chunk);
    }
  }
  // Interpolated: the samples from this one on, as a trajectory; else sample and hold.
  const bool interpolated = interpolate_schedule_ && script_trajectory_ &&
                            publisher.kinds().contains(TargetKind::kTrajectory) &&
                            (sample.has_pose || sample.has_joint) &&
                            config_.schedule->window(now, schedule_cursor_, *script_trajectory_);
  if (interpolated) {
    publisher.publishTrajectory(*script_trajectory_);
  } else {
    if (sample.has_pose) publisher.publishPose(sample.pose);
    if (sample.has_joint) publisher.publishJoint(sample.q, VectorX());
  }
  const control::GripperCommand& g = sample.gripper;
  if (sample.has_gripper &&
      (!schedule_gripper_sent_ || g.opening != schedule_gripper_.opening ||
       g.speed != schedule_gripper_.speed || g.force != schedule_gripper_.force)) {
    publisher.publishGripper(g);
    schedule_gripper_ = g;
    schedule_gripper_sent_ = true;
  }
}

void ControlLoop::takeTrajectorySettings() noexcept {
  const control::ControllerParameters* p = law_.parameters();
  const control::ControllerParameters defaults;
  const control::ControllerParameters& active = p != nullptr ? *p : defaults;
  reference_limits_.min_lead = active.trajectory.min_lead;
  reference_limits_.max_acceleration = active.trajectory.max_acceleration;
  interpolate_schedule_ = active.trajectory.interpolate_timed_targets;
  estimate_held_velocity_ = active.feedforward.held_target_velocity;
}

void ControlLoop::startTrajectory(const TargetTrajectory& trajectory, double now) noexcept {
  const int n = model_.dof();
  // The first knot: the reference in force now, so that nothing jumps at the switch.
  ReferenceState& from = reference_state_;
  if (reference_.active() && reference_.space() == trajectory.space) {
    reference_.evaluate(now, from);
  } else if (trajectory.space == TrajectorySpace::kPose) {
    from.pose = law_reference_pose_;
    from.twist = targets_.has_reference_motion ? targets_.reference_twist : Vector6::Zero();
    from.acceleration.setZero();
  } else {
    from.q = targets_.q;
    from.qd = targets_.qd.size() == n ? targets_.qd : VectorX(VectorX::Zero(n));
    from.qdd = VectorX::Zero(n);
  }
  stats_.trajectory_points_skipped +=
      static_cast<std::uint64_t>(reference_.start(trajectory, now, from, reference_limits_));
  trajectory_switched_ = true;
}

void ControlLoop::followReference(double now, std::uint32_t& flags) noexcept {
  if (!reference_.active()) {
    targets_.smooth_reference = false;
    // A held target's estimate lasts while the stream does (3 intervals), then it is at rest.
    if (!estimate_held_velocity_ || held_pose_time_ < 0.0 ||
        now - held_pose_time_ > 3.0 * held_interval_) {
      targets_.has_reference_motion = false;
    }
    previous_reference_twist_ =
        targets_.has_reference_motion ? targets_.reference_twist : Vector6::Zero();
    return;
  }
  flags |= kLoopFlagTrajectory;
  ReferenceState& r = reference_state_;
  reference_.evaluate(now, r);
  targets_.smooth_reference = true;
  targets_.has_reference_motion = true;
  if (reference_.space() == TrajectorySpace::kPose) {
    targets_.pose = r.pose;
    targets_.reference_twist = r.twist;
    targets_.reference_acceleration = r.acceleration;
    targets_.reference_qd.resize(0);
  } else {
    // The pose target follows the joint reference: its forward kinematics, twist J qd and
    // acceleration J qdd + (dJ/dt) qd (the last by a central difference along qd).
    targets_.q = r.q;
    targets_.qd.setZero();
    targets_.reference_qd = r.qd;
    targets_.pose = measuredPose(r.q);
    constexpr double kStep = 1e-4;  // s
    const Matrix6X& jacobian =
        frameJacobian(model_, data_, r.q, model_.end_effector, ReferenceFrame::kLocalWorldAligned);
    targets_.reference_twist = jacobian * r.qd;
    targets_.reference_acceleration = jacobian * r.qdd;
    const VectorX ahead = r.q + kStep * r.qd;
    const Vector6 twist_ahead = frameJacobian(model_, data_, ahead, model_.end_effector,
                                              ReferenceFrame::kLocalWorldAligned) *
                                r.qd;
    const VectorX behind = r.q - kStep * r.qd;
    const Vector6 twist_behind = frameJacobian(model_, data_, behind, model_.end_effector,
                                               ReferenceFrame::kLocalWorldAligned) *
                                 r.qd;
    targets_.reference_acceleration += (twist_ahead - twist_behind) / (2.0 * kStep);
    joint_target_given_ = true;
  }
  if (trajectory_switched_) {
    stats_.reference_velocity_jump_max = std::fmax(
        stats_.reference_velocity_jump_max,
        (targets_.reference_twist.head<3>() - previous_reference_twist_.head<3>()).norm());
    trajectory_switched_ = false;
  }
  previous_reference_twist_ = targets_.reference_twist;
  // Until its last point a trajectory is fresh; after it, a held target for the watchdog.
  if (now <= reference_.endTime() && !scripted_kinds_.contains(TargetKind::kTrajectory))
    watchdog_.fresh(TargetKind::kTrajectory, now);
  double opening = 0.0;
  if (gripper_active_ && reference_.gripperAt(now, opening) && opening != trajectory_gripper_) {
    gripper_.command(control::GripperCommand{opening, 0.0, 0.0});
    trajectory_gripper_ = opening;
  }
}

void ControlLoop::estimateHeldVelocity(const Transform& pose, double now) noexcept {
  // The velocity of a stream of single targets: their difference over the interval between
  // arrivals; a target after a long silence (over 3 intervals) starts from rest.
  const double interval = now - held_pose_time_;
  const bool streaming = held_pose_time_ >= 0.0 && interval > 0.0 &&
                         (held_interval_ <= 0.0 || interval <= 3.0 * held_interval_);
  if (streaming) {
    targets_.reference_twist << (pose.translation - held_pose_previous_.translation) / interval,
        so3Log(pose.rotation * held_pose_previous_.rotation.transpose()) / interval;
    targets_.has_reference_motion = true;
  } else {
    targets_.reference_twist.setZero();
    targets_.has_reference_motion = false;
  }
  targets_.reference_acceleration.setZero();
  targets_.reference_qd.resize(0);
  held_interval_ = held_pose_time_ >= 0.0 ? interval : 0.0;
  held_pose_previous_ = pose;
  held_pose_time_ = now;
}

void ControlLoop::checkGripperReading(FaultEvent event) noexcept {
  const GripperReading& g = backend_state_.gripper;
  const control::GripperParameters& p = gripper_.parameters();
  constexpr double kRangeMargin = 0.005;  // m
  const bool usable = g.present && std::isfinite(g.opening) && std::isfinite(g.speed) &&
                      std::isfinite(g.force) && g.opening >= p.opening_min - kRangeMargin &&
                      g.opening <= p.opening_max + kRangeMargin;
  if (usable || backend_not_ok_run_ > 0) return;  // a silent backend's reading is stale
  event.reason = FaultReason::kGripper;
  event.value = g.opening;
  event.joint = -1;
  enterFault(event);
}

void ControlLoop::commandGripper(std::uint32_t& flags) noexcept {
  flags |= kLoopFlagGripper;
  const GripperReading& g = backend_state_.gripper;
  const control::GripperParameters& p = gripper_.parameters();
  if (!faulted_) {
    gripper_force_ = gripper_.update(g.opening, g.speed, period_s_);
  } else {
    // The safe state: by default the force it had (an object stays held).
    switch (config_.safety.gripper_safe_state) {
      case GripperSafeState::kHold:
        break;
      case GripperSafeState::kOpen:
        gripper_force_ = -p.force_continuous;
        break;
      case GripperSafeState::kRelax:
        gripper_force_ = 0.0;
        break;
    }
    if (!std::isfinite(gripper_force_)) gripper_force_ = 0.0;
  }
  backend_.commandGripper(gripper_force_);
}

void ControlLoop::run() noexcept {
  prefaultStack();
  if (config_.on_ticks_begin != nullptr) config_.on_ticks_begin();
  const std::int64_t start = nowNs();
  std::int64_t deadline = start + period_ns_;
  std::int64_t previous_wake = 0;  // the last tick's start
  bool overrun = false;
  std::uint64_t index = 0;
  for (;; ++index) {
    if (stop_.load(std::memory_order_acquire)) break;
    if (config_.max_ticks != 0 && index >= config_.max_ticks) break;
    if (faulted_ && config_.stop_after_fault_s >= 0.0 && index >= fault_stop_tick_) break;
    if (!stopping_ && damped_stop_.load(std::memory_order_acquire)) {
      stopping_ = true;
      stopping_end_tick_ = index + static_cast<std::uint64_t>(std::llround(
                                       std::fmax(0.0, config_.stop_damping_s) * config_.rate_hz));
    }
    if (stopping_ && index >= stopping_end_tick_) break;
    std::int64_t wake = 0, latency = 0, lateness = 0;
    if (!free_running_) {
      const timespec ts = toTimespec(deadline);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      wake = nowNs();
      latency = wake - deadline;
      // How long the last torque stood beyond one period: a late wake-up, or a tick that ran
      // long (then the deadlines it overran were skipped). One stall counts once.
      lateness = index == 0 ? latency : wake - (previous_wake + period_ns_);
      previous_wake = wake;
      stats_.wakeup_latency.record(latency);
    } else {
      wake = nowNs();
    }
    tick(index, latency, lateness, wake, overrun);
    const std::int64_t end = nowNs();
    overrun = false;
    if (!free_running_) {
      deadline += period_ns_;
      if (end > deadline) {
        ++stats_.overruns;
        overrun = true;
        // Skip the deadlines already past rather than catching up with a burst of ticks.
        while (deadline < end) {
          deadline += period_ns_;
          ++stats_.missed_ticks;
        }
      }
    }
    ticks_done_.store(index + 1, std::memory_order_release);
  }
  stats_.ticks = index;
  stats_.wall_time_s = static_cast<double>(nowNs() - start) * 1e-9;
  backend_.stop();
  for (int k = 0; k < kTargetKinds; ++k)
    stats_.watchdog_events[k] = watchdog_.events(static_cast<TargetKind>(k));
  if (ring_) stats_.ring_drops = ring_->drops();
  if (config_.on_ticks_end != nullptr) config_.on_ticks_end();
  finished_.store(true, std::memory_order_release);
}

void ControlLoop::tick(std::uint64_t index, std::int64_t latency_ns, std::int64_t lateness_ns,
                       std::int64_t wake_ns, bool overrun) noexcept {
  const int n = model_.dof();
  const double now = static_cast<double>(index) * period_s_;
  std::uint32_t flags = overrun ? kLoopFlagOverrun : 0u;
  FaultEvent event;
  event.tick = index;
  event.t = now;

  // 1. Read.
  const BackendStatus read_status = backend_.read(backend_state_);
  const bool backend_ok = read_status == BackendStatus::kOk;

  // 2. Parameters and targets, at the tick boundary.
  if (parameters_in_.update()) {
    if (law_.setParameters(parameters_in_.read())) {
      ++stats_.parameter_swaps;
      max_delta_tau_ = law_.maxDeltaTau();
      takeTrajectorySettings();
      flags |= kLoopFlagParameters;
    } else {
      ++stats_.parameter_rejections;
    }
  }
  takeTargets(now, flags);

  // 3. Backend health: errors fault at once, silence after N ticks (at once when the backend
  // has already given up: a CAN bus past its motors' miss limit).
  if (!backend_ok) {
    ++backend_not_ok_run_;
    flags |= kLoopFlagBackendNotOk;
    ++stats_.backend_not_ok_ticks;
    event.status = read_status;
    if (read_status == BackendStatus::kError || read_status == BackendStatus::kDisconnected) {
      event.reason = FaultReason::kBackendError;
      enterFault(event);
    } else if (read_status == BackendStatus::kSilent ||
               backend_not_ok_run_ >= config_.safety.backend_timeout_ticks) {
      event.reason = FaultReason::kBackendTimeout;
      enterFault(event);
    }
  } else {
    backend_not_ok_run_ = 0;
  }

  // 4. Control law, unless the state is unusable or the loop is already in its safe state.
  int joint = -1;
  double value = 0.0;
  const FaultReason state_fault =
      checkMeasuredState(model_, config_.safety, backend_state_, joint, value);
  if (state_fault != FaultReason::kNone) {
    event.reason = state_fault;
    event.joint = joint;
    event.value = value;
    enterFault(event);
  }
  if (gripper_active_) checkGripperReading(event);
  const control::ControllerOutput* output = nullptr;
  if (!faulted_ && !stopping_) {
    output = &law_.update(backend_state_, targets_, period_s_);
    flags |= output->flags & 0xffffu;
    if (output->flags & control::kFlagInvalidState) {
      event.reason = FaultReason::kControllerInvalidState;
      enterFault(event);
    } else if (!finiteOfSize(output->tau, n)) {
      event.reason = FaultReason::kNonFiniteTorque;
      enterFault(event);
    } else {
      tau_cmd_ = output->tau;
      law_reference_pose_ = output->reference_pose;
    }
  }
  // A stall: the torque of the last tick was held for longer than the limit with nobody
  // watching; whatever the state is now, the run cannot vouch for what happened meanwhile.
  if (stall_limit_ns_ > 0 && !free_running_ && lateness_ns > stall_limit_ns_) {
    ++stats_.stalls;
    stats_.longest_stall_s =
        std::fmax(stats_.longest_stall_s, static_cast<double>(lateness_ns) * 1e-9);
    event.reason = FaultReason::kLoopStall;
    event.value = static_cast<double>(lateness_ns) * 1e-9;
    event.bound = static_cast<double>(stall_limit_ns_) * 1e-9;
    enterFault(event);
  }
  if (const FaultReason requested = external_fault_.load(std::memory_order_acquire);
      requested != FaultReason::kNone) {
    event.reason = requested;
    enterFault(event);
  }

  // 5. Safety: the safe state's torque, reached at the torque-rate limit (also in a damped
  // stop).
  if (faulted_ || stopping_) {
    flags |= faulted_ ? kLoopFlagFault : kLoopFlagStopping;
    safeTorque(model_, config_.safety, backend_state_.qd, safe_tau_);
    if (max_delta_tau_ > 0.0) {
      for (int i = 0; i < n; ++i) {
        const double step =
            std::fmax(-max_delta_tau_, std::fmin(max_delta_tau_, safe_tau_[i] - tau_previous_[i]));
        tau_cmd_[i] = tau_previous_[i] + step;
      }
    } else {
      tau_cmd_ = safe_tau_;
    }
  }

  // 6. The hard layer, last before the write and in every mode: the robot description's torque
  // and torque-rate limits, whatever the law's limit_torques and max_delta_tau say. The first
  // tick's step is free (the torque before it is the robot's own, not ours), as in
  // max_torque_step.
  const HardLimitResult hard =
      applyHardLimits(config_.safety.hard, hard_step_, tau_previous_, index > 0, tau_cmd_);
  if (hard.torque_clamped) ++stats_.hard_torque_clamped_ticks;
  if (hard.rate_clamped) ++stats_.hard_rate_clamped_ticks;
  if (hard.torque_clamped || hard.rate_clamped) flags |= kLoopFlagHardLimit;

  // 7. Write: the gripper's force, then the torque (a simulator steps on the torque).
  if (gripper_active_) commandGripper(flags);
  const BackendStatus write_status = backend_.write(tau_cmd_);
  const std::int64_t written = nowNs();
  if (write_status != BackendStatus::kOk && backend_ok) {
    flags |= kLoopFlagBackendNotOk;
    ++stats_.backend_not_ok_ticks;
    ++backend_not_ok_run_;
    if (write_status == BackendStatus::kError || write_status == BackendStatus::kDisconnected) {
      event.reason = FaultReason::kBackendError;
      event.status = write_status;
      enterFault(event);
    } else if (write_status == BackendStatus::kSilent) {
      event.reason = FaultReason::kBackendTimeout;
      event.status = write_status;
      enterFault(event);
    }
  }
  stats_.compute_time.record(written - wake_ns);
  if (index > 0) {
    stats_.max_torque_step =
        std::fmax(stats_.max_torque_step, (tau_cmd_ - tau_previous_).cwiseAbs().maxCoeff());
  }
  stats_.max_torque = std::fmax(stats_.max_torque, tau_cmd_.cwiseAbs().maxCoeff());
  tau_previous_ = tau_cmd_;

  // 8. Record: state mailbox, log ring, tracking.
  TickRecord& r = record_;
  r.tick = index;
  r.t = now;
  r.flags = flags;
  copyVector(backend_state_.q, r.q, n);
  copyVector(backend_state_.qd, r.qd, n);
  copyVector(backend_state_.tau_measured, r.tau, n);
  copyVector(tau_cmd_, r.tau_cmd, n);
  copyPose(targets_.pose, r.target_position, r.target_quaternion);
  for (int i = 0; i < 6; ++i)
    r.reference_twist[i] = targets_.has_reference_motion ? targets_.reference_twist[i] : 0.0;
  for (int i = 0; i < 6; ++i)
    r.external_wrench[i] = backend_state_.has_wrench ? backend_state_.wrench[i] : 0.0;
  if (backend_state_.q.allFinite()) {
    const Transform& ee = measuredPose(backend_state_.q);
    copyPose(ee, r.ee_position, r.ee_quaternion);
    r.position_error = (targets_.pose.translation - ee.translation).norm();
    r.rotation_error = so3Log(targets_.pose.rotation * ee.rotation.transpose()).norm();
  }
  for (int i = 0; i < 6; ++i) r.pose_error[i] = output != nullptr ? output->pose_error[i] : 0.0;
  if (gripper_active_) {
    const GripperReading& g = backend_state_.gripper;
    r.gripper_opening = g.opening;
    r.gripper_speed = g.speed;
    r.gripper_force = g.force;
    r.gripper_target = gripper_.target();
    r.gripper_force_cmd = gripper_force_;
    r.gripper_force_limit = gripper_.forceLimit();
    r.gripper_grasp = static_cast<std::uint32_t>(gripper_.grasp());
  }
  if (backend_state_.has_object) {
    r.flags |= kLoopFlagObject;
    copyPose(backend_state_.object_pose, r.object_position, r.object_quaternion);
  }
  r.wakeup_latency_us = static_cast<double>(latency_ns) * 1e-3;
  r.compute_us = static_cast<double>(written - wake_ns) * 1e-3;
  r.overruns = stats_.overruns;
  r.fault_reason = stats_.fault_count > 0 ? static_cast<std::uint32_t>(stats_.faults[0].reason) : 0;
  if (!faulted_) {
    stats_.tracking.add(r.position_error, r.rotation_error);
    if (joint_target_given_ && targets_.q.size() == n)
      stats_.tracking.addJoint((targets_.q - backend_state_.q).norm());
  }
  state_.store(r);
  while (probes_taken_ < config_.probe_times.size() &&
         now >= config_.probe_times[probes_taken_] - 0.5 * period_s_)
    probes_[probes_taken_++] = r;
  if (ring_) {
    if (config_.wait_for_log_space && free_running_) {
      const timespec pause = toTimespec(50'000);
      while (ring_->full() && !stop_.load(std::memory_order_relaxed)) {
        ++stats_.log_waits;
        nanosleep(&pause, nullptr);
      }
    }
    if (ring_->push(r)) ++stats_.log_records;
  }
  // Before the sample ring: a recorder that has a sample's tick finds its control row queued.
  if (control_ring_) {
    if (free_running_) {
      const timespec pause = toTimespec(50'000);
      while (control_ring_->full() && !stop_.load(std::memory_order_relaxed))
        nanosleep(&pause, nullptr);
    }
    control_ring_->push(r);  // a full ring counts a drop; the recorder sees the gap in ticks
  }
  if (sample_ring_ && index >= next_sample_tick_) {
    if (free_running_) {
      const timespec pause = toTimespec(50'000);
      // Not more than kFreeRunningSampleLead ahead of the recorder: --episodes stops a --fast run
      // near the last episode's end, however long the recorder takes to write.
      while (sample_ring_->queued() >= std::min(sample_ring_->capacity(), kFreeRunningSampleLead) &&
             !stop_.load(std::memory_order_relaxed))
        nanosleep(&pause, nullptr);
    }
    sample_ring_->push(r);  // a full ring counts a drop; the recorder sees the gap in ticks
    ++samples_taken_;
    next_sample_tick_ = sampleTick(samples_taken_, config_.rate_hz, config_.sample_fps);
  }
  if (frame_ring_ && index >= next_frame_tick_) {
    if (free_running_) {
      const timespec pause = toTimespec(50'000);
      while (frame_ring_->full() && !stop_.load(std::memory_order_relaxed))
        nanosleep(&pause, nullptr);
    }
    frame_ring_->push(r);  // a full ring counts a dropped frame
    ++frames_taken_;
    next_frame_tick_ = sampleTick(frames_taken_, config_.rate_hz, config_.frame_fps);
  }
}

}  // namespace crisp::loop
