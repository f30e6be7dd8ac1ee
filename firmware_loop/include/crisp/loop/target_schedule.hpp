#pragma once
// Scripted targets applied sample-and-hold: from a CSV file (`crisp run --targets FILE`)
// or a built-in demo pattern. The loop looks the current sample up each tick (no heap) and
// publishes it when it changes, as the writer of the kinds() it holds; a script is never
// silent, so the watchdog does not apply to it.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "crisp/control/gripper.hpp"
#include "crisp/loop/target_kinds.hpp"
#include "crisp/loop/target_trajectory.hpp"
#include "crisp/model/model.hpp"

namespace crisp::loop {

class TargetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScheduledTarget {
  double t = 0.0;  // s from the start of the run
  bool has_pose = false;
  Transform pose;  // base frame
  bool has_joint = false;
  VectorX q;
  // The gripper command in force from this sample on (m, m/s, N; speed and force 0: the
  // gripper's defaults); a script repeats it in every sample after its first, so that a loop
  // slower than the samples still gets it. Published when it changes.
  bool has_gripper = false;
  control::GripperCommand gripper;
  // A trajectory delivered at t (a scripted policy's chunk; its stamp on the schedule's clock,
  // shifted by each repeat); checked with trajectoryProblem() by whoever builds the schedule.
  std::shared_ptr<const TargetTrajectory> trajectory;

  // A pose target at t and nothing else.
  static ScheduledTarget poseAt(double t, const Transform& pose) {
    ScheduledTarget sample;
    sample.t = t;
    sample.has_pose = true;
    sample.pose = pose;
    return sample;
  }
};

class TargetSchedule {
 public:
  TargetSchedule() = default;
  // Samples in non-decreasing t; repeat_period > 0 replays them every repeat_period s.
  TargetSchedule(std::vector<ScheduledTarget> samples, double repeat_period = 0.0);

  // The sample in force at time t (the last one with sample.t <= t), nullptr before the
  // first. cursor is the caller's position (start at 0), so that lookups at increasing
  // times cost O(1).
  const ScheduledTarget* at(double t, std::size_t& cursor) const noexcept;
  // The samples from the one at `cursor` (as at() left it for time t) on, as a trajectory of
  // up to kMaxTrajectoryPoints points stamped at that sample's time on the loop's clock
  // (repeating schedules wrap into the next period): joint targets when the schedule has them,
  // else poses (the gripper commands stay the samples'). False when none has (nothing to
  // follow).
  bool window(double t, std::size_t cursor, TargetTrajectory& out) const noexcept;

  const std::vector<ScheduledTarget>& samples() const { return samples_; }
  double repeatPeriod() const { return repeat_period_; }
  bool empty() const { return samples_.empty(); }
  bool hasJointTargets() const;
  // What its samples write: pose, joint, gripper, trajectory; none when empty.
  TargetKinds kinds() const;
  // The end of the script (last sample time), or 0 when it repeats.
  double lastTime() const;

 private:
  std::vector<ScheduledTarget> samples_;
  double repeat_period_ = 0.0;
  bool has_joint_ = false;
};

// The CSV of timed targets: header `t,x,y,z,qx,qy,qz,qw` (poses in the base frame, unit
// quaternion x y z w) or `t,q1,...,qn` (joint targets; the pose target follows as their
// forward kinematics), or both (`t,x,...,qw,q1,...,qn`); any of them may end in a
// `gripper` column (normalized, 0 closed, 1 open, as crisp_py's value) when the robot has a
// gripper (gripper: its figures). Throws TargetError naming the file, line and column of the
// first problem (a non-number, NaN or Inf, a wrong column count, t decreasing, a quaternion
// far from unit norm, a joint beyond its limits, a gripper value outside [0, 1] or a
// gripper column for a robot without one).
TargetSchedule loadTargetCsv(const std::string& path, const Model& model,
                             const control::GripperParameters* gripper = nullptr);
TargetSchedule parseTargetCsv(const std::string& text, const std::string& source,
                              const Model& model,
                              const control::GripperParameters* gripper = nullptr);

// Built-in patterns around a start pose (usually the home pose's end effector), sampled
// at rate_hz and held, repeating: "figure-eight" (a 0.1 m by 0.05 m lemniscate in the
// base y-z plane, 8 s per loop), "circle" (0.05 m radius, y-z plane, 6 s), "step" (1 s at
// the start, then 3 s at +5 cm x, -5 cm y, +5 cm z turned 0.2 rad about z, then 3 s back;
// every 6 s).
TargetSchedule demoSchedule(const std::string& name, const Transform& start, double rate_hz);
std::vector<std::string> demoNames();
// The continuous path of "figure-eight" or "circle" at time t (s): what demoSchedule samples.
// Throws TargetError for another name.
Transform demoPathPose(const std::string& name, const Transform& start, double t);

// A policy's action chunks along a demo path, as a diffusion policy sends them: every
// 1/rate_hz s an observation is taken (the stamp), `points` poses point_dt apart are computed
// from it (the path from the stamp on), and the chunk arrives `latency` later, uniform in
// [latency_min_s, latency_max_s] (seeded). Samples at the arrivals, up to duration_s.
struct ChunkPolicyOptions {
  double rate_hz = 10.0;
  int points = 16;
  double point_dt = 0.1;
  double latency_min_s = 0.05;
  double latency_max_s = 0.15;
  unsigned seed = 1;
  double duration_s = 16.0;
};
TargetSchedule demoChunkSchedule(const std::string& name, const Transform& start,
                                 const ChunkPolicyOptions& options);

}  // namespace crisp::loop
