#pragma once
// The reference the loop tracks through a target trajectory: a Hermite spline from the reference
// in force when the trajectory arrives through its points still ahead, coming to rest at the
// last point and held there. Position and velocity are continuous everywhere; so is the
// acceleration at a switch and at the first point (the first segment is quintic, matching the
// old reference's acceleration and the next segment's), which operational space turns into
// force through Lambda: a step there would be a torque step.
//
// - Latency compensation: point times resolve to loop time (stamp + t, or arrival + t); points
//   already past, and those nearer than min_lead, are passed over.
// - The switch: the spline's first knot is the old reference's position and velocity at the
//   arrival tick, so a new trajectory replaces the rest of the old one without a jump. Its first
//   segment is lengthened (further points taken) until its acceleration is within
//   max_acceleration.
// - Tangents: the writer's velocity where a point has one, else the slope through the
//   neighbouring points (Catmull-Rom on uneven times); zero at the last point.
// - Poses are splined as position and rotation vector relative to the orientation at the
//   switch (R = R_s Exp(phi)); turning further than pi from it within one trajectory is
//   unwrapped point to point.
// Fixed capacity, no heap; start() and evaluate() are noexcept and run on the loop thread.
#include <array>

#include "crisp/loop/target_trajectory.hpp"

namespace crisp::loop {

// The reference at one time.
struct ReferenceState {
  // kPose: the end-effector reference, its twist and acceleration (linear, angular; base axes).
  Transform pose;
  Vector6 twist = Vector6::Zero();
  Vector6 acceleration = Vector6::Zero();
  // kJoint: the joint reference, velocity and acceleration.
  VectorX q;
  VectorX qd;
  VectorX qdd;
};

struct ReferenceLimits {
  double min_lead = 0.05;          // s
  double max_acceleration = 2.0;  // m/s^2 (position), rad/s^2 (rotation, joints)
};

class ReferenceTrajectory {
 public:
  // A new reference at loop time now from `from` (the reference in force now: pose and twist,
  // or q and qd, for the trajectory's space) through the trajectory's points (which
  // trajectoryUsable() accepted). Returns the number of points passed over.
  int start(const TargetTrajectory& trajectory, double now, const ReferenceState& from,
            const ReferenceLimits& limits) noexcept;
  void stop() noexcept { active_ = false; }
  bool active() const noexcept { return active_; }
  TrajectorySpace space() const noexcept { return space_; }
  double startTime() const noexcept { return times_[0]; }
  double endTime() const noexcept { return times_[static_cast<std::size_t>(knots_ - 1)]; }
  // The reference at t (t >= startTime(); later calls at later times are O(1)); past the end,
  // the last point at rest.
  void evaluate(double t, ReferenceState& out) noexcept;
  // The gripper opening in force at t: that of the latest point at or before t that has one
  // (points already past at the arrival included: their command is due). False: none yet.
  bool gripperAt(double t, double& opening) const noexcept;

 private:
  static constexpr std::size_t kMaxKnots = kMaxTrajectoryPoints + 1;
  using Knot = VectorX;  // pose: (position, rotation vector from anchor_); joint: q

  // Position, velocity and acceleration of the spline at t, in knot coordinates.
  void evaluateKnots(double t, Knot& x, Knot& v, Knot& a) noexcept;
  // The largest acceleration of the quintic first segment (x0, v0, a0) -> (x1, v1, a1) over h,
  // by the bound's measure (position and rotation norms for poses, the largest joint).
  double segmentAcceleration(const Knot& x0, const Knot& v0, const Knot& a0, const Knot& x1,
                             const Knot& v1, const Knot& a1, double h) const noexcept;
  // The acceleration a cubic segment (x0, m0) -> (x1, m1) over h starts with.
  static Knot cubicStartAcceleration(const Knot& x0, const Knot& m0, const Knot& x1, const Knot& m1,
                                     double h) noexcept;

  bool active_ = false;
  TrajectorySpace space_ = TrajectorySpace::kPose;
  int dimension_ = 0;
  int knots_ = 0;
  std::size_t segment_ = 0;  // the cursor of evaluate()
  Matrix3d anchor_ = Matrix3d::Identity();
  std::array<double, kMaxKnots> times_{};
  std::array<Knot, kMaxKnots> positions_{};
  std::array<Knot, kMaxKnots> velocities_{};
  Knot start_acceleration_, first_knot_acceleration_;  // the quintic segment's ends
  // The trajectory's points converted once (all of them: tangents look at past neighbours).
  std::array<double, kMaxTrajectoryPoints> point_times_{};
  std::array<Knot, kMaxTrajectoryPoints> point_positions_{};
  std::array<Knot, kMaxTrajectoryPoints> point_velocities_{};
  std::array<double, kMaxTrajectoryPoints> gripper_times_{};
  std::array<double, kMaxTrajectoryPoints> gripper_openings_{};
  int gripper_points_ = 0;
};

}  // namespace crisp::loop
