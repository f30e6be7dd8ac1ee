#pragma once
// The tracking part of `crisp bench controllers`: the CRISP paper's Figure 2 experiment in
// simulation. A shipped preset in the real loop (loop::ControlLoop, free-running) on the
// MuJoCo plant, as `crisp run --fast` runs it, steps through seeded random targets near
// home; and the policy case, a figure-eight sampled and held at a policy's rate.
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/model/model.hpp"
#include "crisp/session/robot_catalog.hpp"

namespace crisp::cli {

struct TrackingBenchOptions {
  int targets = 8;                  // random target poses, visited in turn
  double hold_s = 3.0;              // each held this long
  double initial_hold_s = 1.0;      // home held first, as the paper's step comes at t = 1 s
  unsigned seed = 1;                // of the random targets
  double max_distance_m = 0.1;      // targets within this distance of home ...
  double max_angle_rad = 0.3;       // ... and this rotation
  double steady_window_s = 0.5;     // steady state: the last part of each hold
  double settle_fraction = 0.02;    // settled: within this fraction of the step ...
  double settle_floor_m = 1e-3;     // ... or this distance, whichever is larger
  double policy_duration_s = 16.0;  // two loops of the figure-eight
};

// One tick, as much as the metrics and the plot need.
struct TrackingSample {
  double t = 0.0;
  double position_error = 0.0;  // m, against the commanded target
  double rotation_error = 0.0;  // rad
};

struct StepResult {
  double step_m = 0.0;                   // distance from the end effector to the new target
  double steady_position_error_m = 0.0;  // mean over the steady window
  double steady_rotation_error_rad = 0.0;
  double settling_time_s = 0.0;  // the hold length when it never settles
  bool settled = false;
  double overshoot_m = 0.0;  // furthest past the target along the step direction
};

struct PresetTracking {
  std::string preset;
  double max_delta_tau = 0.0;  // the preset's rate limit (Nm per tick; 0: none)
  std::vector<StepResult> steps;
  double max_torque_rate = 0.0;  // max over ticks and joints of |tau_cmd[k] - tau_cmd[k-1]|
  std::string fault;             // empty: no fault
  std::vector<TrackingSample> trace;

  double meanSteadyPosition() const;
  double maxSteadyPosition() const;
  double meanSteadyRotation() const;
  double maxSteadyRotation() const;
  double meanSettlingTime() const;
  double maxSettlingTime() const;
  int unsettledSteps() const;
  double maxOvershoot() const;
};

struct PolicyTracking {
  double rate_hz = 0.0;
  std::string preset;
  double position_rms_m = 0.0;  // against the held target, over the whole run
  double position_max_m = 0.0;
  double rotation_rms_rad = 0.0;
  double max_torque_rate = 0.0;
  double max_delta_tau = 0.0;
  std::string fault;
};

// The chunked policy case: the figure-eight as a diffusion policy sends it (chunks of 16
// points 0.1 s apart, one every 0.1 s, each computed from the path at its stamp and delivered
// 50 to 150 ms later, seeded), with crisp.feedforward on; errors against the path itself.
struct ChunkTracking {
  std::string preset;
  double position_rms_m = 0.0;  // against the figure-eight at each tick's time, after 1 s
  double position_max_m = 0.0;
  double max_torque_step = 0.0;              // Nm per tick, as the held cases' dtau_max
  double reference_velocity_jump_m_s = 0.0;  // the largest, over the tick of a switch
  std::uint64_t points_skipped = 0;          // past (latency) or nearer than min_lead
  std::string fault;
};

// The random targets: home's end-effector pose moved by a random direction a distance in
// [max_distance / 4, max_distance] and turned about a random axis by up to max_angle.
std::vector<Transform> randomTargets(const Transform& home_pose,
                                     const TrackingBenchOptions& options);

PresetTracking benchPresetTracking(const session::RobotDescription& robot,
                                   const std::string& preset, const std::vector<Transform>& targets,
                                   const TrackingBenchOptions& options);

PolicyTracking benchPolicyTracking(const session::RobotDescription& robot,
                                   const std::string& preset, double rate_hz,
                                   const TrackingBenchOptions& options);

ChunkTracking benchChunkTracking(const session::RobotDescription& robot, const std::string& preset,
                                 const TrackingBenchOptions& options);

}  // namespace crisp::cli
