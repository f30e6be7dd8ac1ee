#pragma once
// A target trajectory (an action chunk): up to kMaxTrajectoryPoints future targets, each a pose
// or a joint vector (and a gripper opening when the robot has one) at a time after its stamp.
// The stamp is the robot-clock time of the observation the points were computed from (loop
// time, s: TickRecord::t, the log's t); without one the points count from the trajectory's
// arrival at the loop. Fixed capacity, trivially copyable storage: handed to the loop through a
// mailbox like the other targets, never touching the heap.
#include <array>
#include <cstdint>
#include <string>

#include "crisp/model/model.hpp"

namespace crisp::control {
struct GripperParameters;
}

namespace crisp::loop {

inline constexpr int kMaxTrajectoryPoints = 64;
// Points at most this long after their stamp; a stamp at most this far ahead of the loop.
inline constexpr double kMaxTrajectoryHorizonS = 60.0;
inline constexpr double kMaxStampLeadS = 1.0;

enum class TrajectorySpace : std::uint8_t { kPose, kJoint };

struct TrajectoryPoint {
  double t = 0.0;  // s after the stamp (or the arrival); increasing along the trajectory
  Transform pose;  // kPose: the end-effector target, base frame
  VectorX q;       // kJoint: the joint target (dof values)
  // A velocity the writer knows (a teleop leader's twist, a JointTrajectory's velocities);
  // without it the reference takes the slope through the neighbouring points.
  bool has_velocity = false;
  Vector6 twist = Vector6::Zero();  // kPose: linear, angular (base axes)
  VectorX qd;                       // kJoint
  bool has_gripper = false;
  double gripper_opening = 0.0;  // m, in force from this point's time on
};

struct TargetTrajectory {
  TrajectorySpace space = TrajectorySpace::kPose;
  bool has_stamp = false;
  double stamp = 0.0;  // loop time (s)
  int size = 0;
  std::array<TrajectoryPoint, kMaxTrajectoryPoints> points{};
};

// Why the loop cannot take this trajectory (empty: it can), naming the field as a writer's
// user wrote it ("points[3].t: ..."): no points, more than kMaxTrajectoryPoints, times not
// finite, not increasing, negative or beyond kMaxTrajectoryHorizonS, a stamp not finite or more
// than kMaxStampLeadS ahead of now (loop time; now < 0: not checked), a pose not finite or
// its rotation not orthonormal, a joint vector of the wrong size, not finite or beyond the
// model's limits, a velocity not finite, a gripper opening for a robot without a gripper or
// outside its range.
std::string trajectoryProblem(const TargetTrajectory& trajectory, const Model& model,
                              const control::GripperParameters* gripper, double now = -1.0);

// The same checks without the message, on the loop thread (noexcept, no heap).
bool trajectoryUsable(const TargetTrajectory& trajectory, const Model& model,
                      const control::GripperParameters* gripper, double now) noexcept;

}  // namespace crisp::loop
