#pragma once
// What a run of the loop measured: timing, events, tracking. Written by the loop thread
// only; read after the loop has stopped.
#include <array>
#include <cmath>
#include <cstdint>

#include "crisp/loop/latency_histogram.hpp"
#include "crisp/loop/safety.hpp"
#include "crisp/loop/watchdog.hpp"

namespace crisp::loop {

// Error between the commanded target and the measured end effector, every tick until a
// fault (in the safe state the arm is not meant to track).
struct TrackingStatistics {
  std::uint64_t samples = 0;
  double position_sum_sq = 0, position_max = 0;  // m
  double rotation_sum_sq = 0, rotation_max = 0;  // rad
  std::uint64_t joint_samples = 0;               // ticks with a joint target given
  double joint_sum_sq = 0, joint_max = 0;        // |q_target - q| (rad)

  void add(double position, double rotation) noexcept {
    ++samples;
    position_sum_sq += position * position;
    rotation_sum_sq += rotation * rotation;
    position_max = std::fmax(position_max, position);
    rotation_max = std::fmax(rotation_max, rotation);
  }
  void addJoint(double error) noexcept {
    ++joint_samples;
    joint_sum_sq += error * error;
    joint_max = std::fmax(joint_max, error);
  }
  double positionRms() const noexcept { return rms(position_sum_sq, samples); }
  double rotationRms() const noexcept { return rms(rotation_sum_sq, samples); }
  double jointRms() const noexcept { return rms(joint_sum_sq, joint_samples); }

 private:
  static double rms(double sum_sq, std::uint64_t n) noexcept {
    return n == 0 ? 0.0 : std::sqrt(sum_sq / static_cast<double>(n));
  }
};

inline constexpr int kMaxFaultEvents = kFaultReasons;  // each reason is recorded once

struct LoopStatistics {
  std::uint64_t ticks = 0;
  double period_s = 0.0;
  bool free_running = false;
  double wall_time_s = 0.0;         // from the first tick to the last
  LatencyHistogram wakeup_latency;  // actual wake-up minus deadline (not when free-running)
  LatencyHistogram compute_time;    // wake-up to torque written
  std::uint64_t overruns = 0;       // ticks that ended after the next deadline
  std::uint64_t missed_ticks = 0;   // deadlines skipped after overruns
  std::uint64_t stalls = 0;         // ticks later than the stall limit (SafetyConfig)
  double longest_stall_s = 0.0;     // the longest: how long a torque stood beyond its period
  std::array<std::uint64_t, kTargetKinds> watchdog_events{};
  std::array<std::uint64_t, kTargetKinds> targets_received{};  // fresh values taken per kind
  std::array<FaultEvent, kMaxFaultEvents> faults{};
  int fault_count = 0;
  std::uint64_t backend_not_ok_ticks = 0;
  std::uint64_t parameter_swaps = 0;
  std::uint64_t parameter_rejections = 0;
  std::uint64_t log_records = 0;  // pushed into the log ring
  std::uint64_t ring_drops = 0;   // records the full ring refused
  std::uint64_t log_waits = 0;    // ticks that waited for ring space (free-running only)
  double max_torque_step = 0.0;   // max_i |tau_cmd_i(k) - tau_cmd_i(k-1)| (Nm per tick)
  double max_torque = 0.0;        // max_i |tau_cmd_i| over the run (Nm)
  // Ticks the hard layer (SafetyConfig::hard) changed the torque: beyond a joint's torque
  // limit, or a step beyond its torque-rate limit.
  std::uint64_t hard_torque_clamped_ticks = 0;
  std::uint64_t hard_rate_clamped_ticks = 0;
  // Trajectories (targets_received[kTrajectory] counts those taken): refused by the loop's own
  // check (a writer should have refused them first), stale, points passed over at their arrival
  // (past, or nearer than crisp.trajectory.min_lead), and the largest change of the reference
  // velocity over the tick of a switch (m/s; the reference is continuous, so this is its
  // acceleration times one period).
  std::uint64_t trajectories_refused = 0;
  std::uint64_t trajectories_stale = 0;  // stamped before the one in force: dropped
  std::uint64_t trajectory_points_skipped = 0;
  double reference_velocity_jump_max = 0.0;
  TrackingStatistics tracking;

  bool faulted() const noexcept { return fault_count > 0; }
};

}  // namespace crisp::loop
