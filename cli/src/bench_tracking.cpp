// The tracking part of `crisp bench controllers`: presets stepping through random targets
// and the policy case, each in the real loop on the MuJoCo plant.
#include "bench_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/run_session.hpp"

namespace crisp::cli {
namespace {

constexpr double kTrackingRateHz = 1000.0;  // the loop rate of `crisp run`

// As `crisp run --fast`: the robot's own plant (its friction, which the preset compensates
// with its values; rotor inertia; for Franka the firmware's gravity compensation), at home.
session::RigSpec benchRig(const session::RobotDescription& robot, const std::string& preset) {
  if (static_cast<int>(robot.home.size()) != static_cast<int>(robot.joints.size()))
    throw std::runtime_error("robot " + robot.name + " has no home configuration in its preset");
  if (session::presetsDirectory(robot).empty())
    throw std::runtime_error("the tracking bench needs a robot with shipped presets (--robot), " +
                             robot.name + " has none");
  session::RigSpec spec;
  spec.robot = robot;
  spec.parameters.preset = preset;
  spec.parameters.defaults_without_presets = false;
  spec.rate_hz = kTrackingRateHz;
  spec.free_running = true;
  return spec;
}

// What a loop run leaves for the metrics: one record per tick.
struct RunRecord {
  TrackingSample sample;
  Vector3d ee_position;
  Vector3d target_position;
};

struct LoopRun {
  std::vector<RunRecord> records;
  double max_torque_rate = 0.0;
  double max_delta_tau = 0.0;
  std::string fault;
  const loop::LoopStatistics* statistics = nullptr;
};

// The preset in the loop on the plant at home, following the schedule for duration_s; with
// records, every tick kept (the ring is drained here, the loop waits for space).
class BenchLoop {
 public:
  BenchLoop(const session::RobotDescription& robot, const std::string& preset_name)
      : rig_(session::buildRig(benchRig(robot, preset_name))) {}

  const Transform& homePose() const { return rig_.start_pose; }
  // crisp.feedforward on for the runs after this (the preset's own value otherwise).
  void enableFeedForward() { rig_.parameters.preset.parameters.feedforward.enabled = true; }

  LoopRun run(const loop::TargetSchedule& schedule, double duration_s, bool keep_records) {
    if (runs_++ > 0) {  // each run starts at home, at rest
      loop::BackendState initial;
      initial.q = rig_.home;
      initial.qd = VectorX::Zero(rig_.model->dof());
      rig_.backend->configure(initial);
    }
    session::SessionConfig config;
    config.duration_s = duration_s;
    config.stop_after_fault_s = 0.2;
    config.keep_log = keep_records;
    config.targets.script = schedule;
    config.targets.script_name = "bench targets";
    session_ = std::make_unique<session::RunSession>(rig_, config);
    loop::ControlLoop& loop = session_->loop();

    LoopRun result;
    result.max_delta_tau = rig_.parameters.preset.parameters.max_delta_tau;
    const int n = rig_.model->dof();
    VectorX previous_tau = VectorX::Zero(n);
    bool first = true;
    const auto take = [&](const loop::TickRecord& r) {
      RunRecord record;
      record.sample = {r.t, r.position_error, r.rotation_error};
      record.ee_position = Vector3d(r.ee_position[0], r.ee_position[1], r.ee_position[2]);
      record.target_position =
          Vector3d(r.target_position[0], r.target_position[1], r.target_position[2]);
      const Eigen::Map<const Eigen::VectorXd> tau(r.tau_cmd, n);
      if (!first)
        result.max_torque_rate =
            std::max(result.max_torque_rate, (tau - previous_tau).cwiseAbs().maxCoeff());
      previous_tau = tau;
      first = false;
      result.records.push_back(record);
    };
    if (keep_records)
      result.records.reserve(static_cast<std::size_t>(std::llround(duration_s * kTrackingRateHz)));
    session_->start();
    loop::TickRecord r;
    while (loop.running()) {
      bool took = false;
      while (keep_records && loop.logRing()->pop(r)) {
        take(r);
        took = true;
      }
      if (!took) std::this_thread::yield();
    }
    const session::RunReport& report = session_->finish();
    while (keep_records && loop.logRing()->pop(r)) take(r);
    rig_.backend->stop();

    const loop::LoopStatistics& stats = *report.statistics;
    // The loop's own measure also sees the first tick against the start.
    result.max_torque_rate = std::max(result.max_torque_rate, stats.max_torque_step);
    if (!report.faults.empty())
      result.fault = report.faults.front().reason + ": " + report.faults.front().detail;
    result.statistics = &stats;
    return result;
  }

 private:
  session::Rig rig_;
  std::unique_ptr<session::RunSession> session_;
  int runs_ = 0;
};

StepResult measureStep(const std::vector<RunRecord>& records, std::size_t begin, std::size_t end,
                       double t_begin, const TrackingBenchOptions& options) {
  StepResult step;
  if (begin >= end) return step;
  const Vector3d target = records[begin].target_position;
  const Vector3d travel = target - records[begin].ee_position;
  step.step_m = travel.norm();
  const Vector3d direction = step.step_m > 1e-9 ? Vector3d(travel / step.step_m) : Vector3d::Zero();
  const double band = std::max(options.settle_fraction * step.step_m, options.settle_floor_m);
  const double t_end = records[end - 1].sample.t;
  double steady_position = 0.0, steady_rotation = 0.0;
  int steady_count = 0;
  double last_outside = -1.0;  // time of the last tick outside the band
  for (std::size_t k = begin; k < end; ++k) {
    const RunRecord& r = records[k];
    step.overshoot_m = std::max(step.overshoot_m, (r.ee_position - target).dot(direction));
    if (r.sample.position_error > band) last_outside = r.sample.t;
    if (r.sample.t > t_end - options.steady_window_s) {
      steady_position += r.sample.position_error;
      steady_rotation += r.sample.rotation_error;
      ++steady_count;
    }
  }
  step.steady_position_error_m = steady_position / std::max(steady_count, 1);
  step.steady_rotation_error_rad = steady_rotation / std::max(steady_count, 1);
  step.settled = last_outside < t_end;
  step.settling_time_s =
      step.settled ? std::max(0.0, last_outside + 1.0 / kTrackingRateHz - t_begin) : options.hold_s;
  return step;
}

template <typename Get>
double meanOf(const std::vector<StepResult>& steps, Get get) {
  if (steps.empty()) return 0.0;
  double sum = 0.0;
  for (const StepResult& s : steps) sum += get(s);
  return sum / static_cast<double>(steps.size());
}

template <typename Get>
double maxOf(const std::vector<StepResult>& steps, Get get) {
  double m = 0.0;
  for (const StepResult& s : steps) m = std::max(m, get(s));
  return m;
}

}  // namespace

double PresetTracking::meanSteadyPosition() const {
  return meanOf(steps, [](const StepResult& s) { return s.steady_position_error_m; });
}
double PresetTracking::maxSteadyPosition() const {
  return maxOf(steps, [](const StepResult& s) { return s.steady_position_error_m; });
}
double PresetTracking::meanSteadyRotation() const {
  return meanOf(steps, [](const StepResult& s) { return s.steady_rotation_error_rad; });
}
double PresetTracking::maxSteadyRotation() const {
  return maxOf(steps, [](const StepResult& s) { return s.steady_rotation_error_rad; });
}
double PresetTracking::meanSettlingTime() const {
  return meanOf(steps, [](const StepResult& s) { return s.settling_time_s; });
}
double PresetTracking::maxSettlingTime() const {
  return maxOf(steps, [](const StepResult& s) { return s.settling_time_s; });
}
int PresetTracking::unsettledSteps() const {
  return static_cast<int>(
      std::count_if(steps.begin(), steps.end(), [](const StepResult& s) { return !s.settled; }));
}
double PresetTracking::maxOvershoot() const {
  return maxOf(steps, [](const StepResult& s) { return s.overshoot_m; });
}

std::vector<Transform> randomTargets(const Transform& home_pose,
                                     const TrackingBenchOptions& options) {
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto random_direction = [&] {
    Vector3d v;
    do {
      v = Vector3d(gaussian(rng), gaussian(rng), gaussian(rng));
    } while (v.norm() < 1e-6);
    return Vector3d(v.normalized());
  };
  std::vector<Transform> targets;
  for (int i = 0; i < options.targets; ++i) {
    Transform target = home_pose;
    const double distance = options.max_distance_m * (0.25 + 0.75 * unit(rng));
    target.translation += distance * random_direction();
    const double angle = options.max_angle_rad * unit(rng);
    target.rotation = so3Exp(angle * random_direction()) * home_pose.rotation;
    targets.push_back(target);
  }
  return targets;
}

PresetTracking benchPresetTracking(const session::RobotDescription& robot,
                                   const std::string& preset, const std::vector<Transform>& targets,
                                   const TrackingBenchOptions& options) {
  BenchLoop bench(robot, preset);
  std::vector<loop::ScheduledTarget> samples;
  samples.push_back(loop::ScheduledTarget::poseAt(0.0, bench.homePose()));
  for (std::size_t i = 0; i < targets.size(); ++i)
    samples.push_back(loop::ScheduledTarget::poseAt(
        options.initial_hold_s + static_cast<double>(i) * options.hold_s, targets[i]));
  const loop::TargetSchedule schedule(samples);
  const double duration =
      options.initial_hold_s + static_cast<double>(targets.size()) * options.hold_s;
  LoopRun run = bench.run(schedule, duration, true);

  PresetTracking result;
  result.preset = preset;
  result.max_delta_tau = run.max_delta_tau;
  result.max_torque_rate = run.max_torque_rate;
  result.fault = run.fault;
  // Each hold: the ticks from its target's time (half a tick early, against rounding of
  // tick * period) to the next one's.
  std::size_t begin = 0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const double t_begin = options.initial_hold_s + static_cast<double>(i) * options.hold_s;
    const double t_end = t_begin + options.hold_s;
    while (begin < run.records.size() &&
           run.records[begin].sample.t < t_begin - 0.5 / kTrackingRateHz)
      ++begin;
    std::size_t end = begin;
    while (end < run.records.size() && run.records[end].sample.t < t_end - 0.5 / kTrackingRateHz)
      ++end;
    if (end > begin) result.steps.push_back(measureStep(run.records, begin, end, t_begin, options));
    begin = end;
  }
  result.trace.reserve(run.records.size());
  for (const RunRecord& r : run.records) result.trace.push_back(r.sample);
  return result;
}

PolicyTracking benchPolicyTracking(const session::RobotDescription& robot,
                                   const std::string& preset, double rate_hz,
                                   const TrackingBenchOptions& options) {
  BenchLoop bench(robot, preset);
  const loop::TargetSchedule schedule =
      loop::demoSchedule("figure-eight", bench.homePose(), rate_hz);
  const LoopRun run = bench.run(schedule, options.policy_duration_s, false);
  PolicyTracking result;
  result.rate_hz = rate_hz;
  result.preset = preset;
  result.position_rms_m = run.statistics->tracking.positionRms();
  result.position_max_m = run.statistics->tracking.position_max;
  result.rotation_rms_rad = run.statistics->tracking.rotationRms();
  result.max_torque_rate = run.max_torque_rate;
  result.max_delta_tau = run.max_delta_tau;
  result.fault = run.fault;
  return result;
}

constexpr double kChunkSettleS = 1.0;

ChunkTracking benchChunkTracking(const session::RobotDescription& robot, const std::string& preset,
                                 const TrackingBenchOptions& options) {
  BenchLoop bench(robot, preset);
  bench.enableFeedForward();
  loop::ChunkPolicyOptions chunks;
  chunks.seed = options.seed;
  chunks.duration_s = options.policy_duration_s;
  const Transform start = bench.homePose();
  const loop::TargetSchedule schedule = loop::demoChunkSchedule("figure-eight", start, chunks);
  const LoopRun run = bench.run(schedule, options.policy_duration_s, true);
  ChunkTracking result;
  result.preset = preset;
  // From the second second on: the path starts moving at t = 0, and until its first chunk
  // arrives (50 to 150 ms) the policy has said nothing to follow.
  double sum_sq = 0.0;
  std::size_t samples = 0;
  for (const RunRecord& r : run.records) {
    if (r.sample.t < kChunkSettleS) continue;
    const double error =
        (r.ee_position - loop::demoPathPose("figure-eight", start, r.sample.t).translation).norm();
    sum_sq += error * error;
    result.position_max_m = std::max(result.position_max_m, error);
    ++samples;
  }
  if (samples > 0) result.position_rms_m = std::sqrt(sum_sq / static_cast<double>(samples));
  result.max_torque_step = run.max_torque_rate;
  result.reference_velocity_jump_m_s = run.statistics->reference_velocity_jump_max;
  result.points_skipped = run.statistics->trajectory_points_skipped;
  result.fault = run.fault;
  return result;
}

}  // namespace crisp::cli
