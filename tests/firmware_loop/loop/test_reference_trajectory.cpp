// The reference through a target trajectory: continuity at points and switches, latency
// compensation, the hold after the last point, the acceleration bound, derivatives that agree
// with the motion they describe, and the checks that refuse bad trajectories by field.
#include <gtest/gtest.h>

#include <cmath>

#include "crisp/algorithms/lie.hpp"
#include "crisp/control/gripper.hpp"
#include "crisp/loop/reference_trajectory.hpp"
#include "loop_test_support.hpp"

namespace crisp::loop {
namespace {

// A smooth pose path: a lemniscate in y-z with a slow turn about z, around a start pose.
Transform pathPose(double t) {
  Transform pose;
  pose.translation = Vector3d(0.5, 0.05 * std::sin(0.8 * t), 0.4 + 0.025 * std::sin(1.6 * t));
  pose.rotation =
      so3Exp(Vector3d(0.1 * std::sin(0.5 * t), 0.0, 0.3 * t)) * so3Exp(Vector3d(M_PI, 0.0, 0.0));
  return pose;
}

TargetTrajectory pathChunk(double stamp, int points, double dt) {
  TargetTrajectory chunk;
  chunk.has_stamp = true;
  chunk.stamp = stamp;
  chunk.size = points;
  for (int i = 0; i < points; ++i) {
    chunk.points[static_cast<std::size_t>(i)].t = i * dt;
    chunk.points[static_cast<std::size_t>(i)].pose = pathPose(stamp + i * dt);
  }
  return chunk;
}

// The path's own pose and twist at t (the reference of an earlier chunk along it).
ReferenceState movingAlong(double t) {
  constexpr double h = 1e-6;
  ReferenceState state;
  state.pose = pathPose(t);
  state.twist << (pathPose(t + h).translation - pathPose(t - h).translation) / (2 * h),
      so3Log(pathPose(t + h).rotation * pathPose(t - h).rotation.transpose()) / (2 * h);
  return state;
}

ReferenceState restingAt(const Transform& pose) {
  ReferenceState state;
  state.pose = pose;
  return state;
}

double rotationDistance(const Matrix3d& a, const Matrix3d& b) {
  return so3Log(a * b.transpose()).norm();
}

TEST(ReferenceTrajectory, PassesThroughThePointsAheadAndSkipsThosePast) {
  const TargetTrajectory chunk = pathChunk(1.0, 16, 0.1);
  ReferenceTrajectory reference;
  // Arrives 0.13 s after its stamp: points 0 and 1 are past, point 2 is 0.07 s ahead (beyond
  // the 0.05 s lead).
  const int skipped = reference.start(chunk, 1.13, movingAlong(1.13), {});
  EXPECT_EQ(skipped, 2);
  ReferenceState r;
  for (int i = 2; i < 15; ++i) {
    const double t = 1.0 + 0.1 * i;
    reference.evaluate(t, r);
    EXPECT_LT((r.pose.translation - pathPose(t).translation).norm(), 1e-12) << "point " << i;
    EXPECT_LT(rotationDistance(r.pose.rotation, pathPose(t).rotation), 1e-12) << "point " << i;
  }
}

TEST(ReferenceTrajectory, PositionAndVelocityAreContinuousAtEveryPoint) {
  ReferenceTrajectory reference;
  reference.start(pathChunk(0.0, 16, 0.1), 0.0, restingAt(pathPose(0.0)), {});
  ReferenceState before, after;
  constexpr double kEps = 1e-7;
  for (int i = 1; i < 15; ++i) {
    const double t = 0.1 * i;
    reference.evaluate(t - kEps, before);
    reference.evaluate(t + kEps, after);
    EXPECT_LT((after.pose.translation - before.pose.translation).norm(), 1e-6) << i;
    EXPECT_LT((after.twist - before.twist).norm(), 1e-5) << i;  // velocity: no jump
  }
}

TEST(ReferenceTrajectory, TwistAndAccelerationAreTheDerivativesOfThePose) {
  ReferenceTrajectory reference;
  reference.start(pathChunk(0.0, 16, 0.1), 0.0, restingAt(pathPose(0.0)), {});
  constexpr double h = 1e-5;
  ReferenceState r, ahead, behind;
  for (const double t : {0.23, 0.51, 0.88, 1.17}) {
    reference.evaluate(t - h, behind);
    reference.evaluate(t + h, ahead);
    reference.evaluate(t, r);
    const Vector3d linear = (ahead.pose.translation - behind.pose.translation) / (2 * h);
    // World angular velocity: Log(R(t+h) R(t-h)^T) / 2h.
    const Vector3d angular =
        so3Log(ahead.pose.rotation * behind.pose.rotation.transpose()) / (2 * h);
    EXPECT_LT((r.twist.head<3>() - linear).norm(), 1e-7) << t;
    EXPECT_LT((r.twist.tail<3>() - angular).norm(), 1e-7) << t;
    const Vector6 rate = (ahead.twist - behind.twist) / (2 * h);
    EXPECT_LT((r.acceleration - rate).norm(), 1e-5) << t;
  }
}

TEST(ReferenceTrajectory, ANewTrajectoryTakesOverWithoutAJumpInPositionOrVelocity) {
  ReferenceTrajectory reference;
  reference.start(pathChunk(0.0, 16, 0.1), 0.0, restingAt(pathPose(0.0)), {});
  ReferenceState at_switch, before;
  reference.evaluate(0.6 - 1e-3, before);
  reference.evaluate(0.6, at_switch);
  // The next chunk disagrees with the first (the policy changed its mind by 2 cm).
  TargetTrajectory next = pathChunk(0.5, 16, 0.1);
  for (int i = 0; i < next.size; ++i)
    next.points[static_cast<std::size_t>(i)].pose.translation.z() += 0.02;
  reference.start(next, 0.6, at_switch, {});
  ReferenceState r, after;
  reference.evaluate(0.6, r);
  EXPECT_LT((r.pose.translation - at_switch.pose.translation).norm(), 1e-15);
  EXPECT_LT(rotationDistance(r.pose.rotation, at_switch.pose.rotation), 1e-15);
  EXPECT_LT((r.twist - at_switch.twist).norm(), 1e-12);
  // One tick later the velocity has moved by at most the acceleration bound times the tick.
  reference.evaluate(0.601, after);
  EXPECT_LE((after.twist.head<3>() - r.twist.head<3>()).norm(), 2.0 * 1e-3 * 1.01);
  // And the acceleration: the segment from the switch starts with the old reference's.
  EXPECT_LT((r.acceleration - at_switch.acceleration).norm(), 1e-9);
  (void)before;
}

TEST(ReferenceTrajectory, TheAccelerationIsContinuousAtTheFirstPointAfterASwitch) {
  ReferenceTrajectory reference;
  reference.start(pathChunk(0.0, 16, 0.1), 0.0, movingAlong(0.0), {});
  const double first_point = 0.1;  // 0.0 is nearer than the lead
  ReferenceState before, after;
  reference.evaluate(first_point - 1e-7, before);
  reference.evaluate(first_point + 1e-7, after);
  EXPECT_LT((after.acceleration - before.acceleration).norm(), 1e-4);
}

TEST(ReferenceTrajectory, TheSegmentFromTheSwitchStaysWithinTheAccelerationBound) {
  // A target 0.3 m away, 0.06 s ahead, would need ~500 m/s^2: later points are taken instead.
  TargetTrajectory far;
  far.size = 3;
  for (int i = 0; i < 3; ++i) {
    TrajectoryPoint& p = far.points[static_cast<std::size_t>(i)];
    p.t = 0.06 + 0.2 * i;
    p.pose = pathPose(0.0);
    p.pose.translation.x() += 0.3;
  }
  ReferenceTrajectory reference;
  const ReferenceLimits limits{0.05, 4.0};
  reference.start(far, 0.0, restingAt(pathPose(0.0)), limits);
  ReferenceState r;
  double largest = 0.0;
  for (double t = 0.0; t <= reference.endTime() + 0.1; t += 1e-3) {
    reference.evaluate(t, r);
    largest = std::max(largest, r.acceleration.head<3>().norm());
  }
  EXPECT_LE(largest, 4.0 * 1.01);  // the bound is checked on 33 samples of the segment
  reference.evaluate(reference.endTime() + 1.0, r);
  EXPECT_LT((r.pose.translation - far.points[2].pose.translation).norm(), 1e-12);
}

TEST(ReferenceTrajectory, HoldsTheLastPointAtRestAndComesToRestSmoothly) {
  ReferenceTrajectory reference;
  reference.start(pathChunk(0.0, 8, 0.1), 0.0, restingAt(pathPose(0.0)), {});
  ReferenceState end, later, just_before;
  reference.evaluate(reference.endTime() - 1e-6, just_before);
  reference.evaluate(reference.endTime(), end);
  reference.evaluate(reference.endTime() + 5.0, later);
  EXPECT_LT((later.pose.translation - pathPose(0.7).translation).norm(), 1e-12);
  EXPECT_EQ(later.twist.norm(), 0.0);
  EXPECT_LT(just_before.twist.norm(), 1e-4);  // the velocity reaches zero continuously
}

TEST(ReferenceTrajectory, AWhollyPastTrajectoryGoesToItsLastPoint) {
  ReferenceTrajectory reference;
  const int skipped = reference.start(pathChunk(0.0, 4, 0.1), 2.0, restingAt(pathPose(2.0)), {});
  EXPECT_EQ(skipped, 3);
  EXPECT_GE(reference.endTime(), 2.05);
  ReferenceState r;
  reference.evaluate(10.0, r);
  EXPECT_LT((r.pose.translation - pathPose(0.3).translation).norm(), 1e-12);
}

TEST(ReferenceTrajectory, JointTrajectoriesAreContinuousAndUseGivenVelocities) {
  TargetTrajectory joints;
  joints.space = TrajectorySpace::kJoint;
  joints.size = 4;
  for (int i = 0; i < 4; ++i) {
    TrajectoryPoint& p = joints.points[static_cast<std::size_t>(i)];
    p.t = 0.1 * (i + 1);
    p.q = VectorX::Constant(7, 0.1 * i);
    p.has_velocity = true;
    p.qd = VectorX::Constant(7, 1.0);
  }
  ReferenceState from;
  from.q = VectorX::Zero(7);
  from.qd = VectorX::Zero(7);
  ReferenceTrajectory reference;
  reference.start(joints, 0.0, from, {0.05, 100.0});
  ReferenceState r;
  reference.evaluate(0.2, r);  // a point with a given velocity
  EXPECT_NEAR(r.q[0], 0.1, 1e-12);
  EXPECT_NEAR(r.qd[0], 1.0, 1e-12);
  reference.evaluate(0.0, r);
  EXPECT_NEAR(r.qd[3], 0.0, 1e-12);  // starts from the velocity in force
  reference.evaluate(0.4, r);
  EXPECT_NEAR(r.qd[0], 0.0, 1e-12);  // the last point: at rest
}

TEST(ReferenceTrajectory, TheGripperCommandInForceIsTheLatestPointsAlsoWhenPast) {
  TargetTrajectory chunk = pathChunk(0.0, 4, 0.1);
  chunk.points[0].has_gripper = true;
  chunk.points[0].gripper_opening = 0.08;
  chunk.points[2].has_gripper = true;
  chunk.points[2].gripper_opening = 0.01;
  ReferenceTrajectory reference;
  reference.start(chunk, 0.15, restingAt(pathPose(0.15)), {});
  double opening = -1.0;
  ASSERT_TRUE(reference.gripperAt(0.15, opening));
  EXPECT_EQ(opening, 0.08);  // point 0 is past, its command is due
  ASSERT_TRUE(reference.gripperAt(0.2, opening));
  EXPECT_EQ(opening, 0.01);
}

class TrajectoryChecks : public ::testing::Test {
 protected:
  Model model = test::loadFr3();
  control::GripperParameters hand;
};

TEST_F(TrajectoryChecks, ABadTrajectoryIsRefusedNamingTheField) {
  TargetTrajectory chunk = pathChunk(0.0, 4, 0.1);
  EXPECT_EQ(trajectoryProblem(chunk, model, nullptr), "");
  EXPECT_TRUE(trajectoryUsable(chunk, model, nullptr, 0.0));

  TargetTrajectory order = chunk;
  order.points[2].t = 0.1;
  EXPECT_EQ(trajectoryProblem(order, model, nullptr),
            "points[2].t: 0.1 s is not after the previous point's 0.1 s (times must increase)");
  EXPECT_FALSE(trajectoryUsable(order, model, nullptr, 0.0));

  TargetTrajectory nan = chunk;
  nan.points[1].t = std::nan("");
  EXPECT_EQ(trajectoryProblem(nan, model, nullptr), "points[1].t: nan is not a finite time");

  TargetTrajectory future = chunk;
  future.stamp = 100.0;
  EXPECT_NE(trajectoryProblem(future, model, nullptr, 5.0).find("stamp: 100 s is 95 s ahead"),
            std::string::npos);
  EXPECT_EQ(trajectoryProblem(future, model, nullptr), "");  // no clock given: not checked

  TargetTrajectory horizon = chunk;
  horizon.points[3].t = 61.0;
  EXPECT_EQ(trajectoryProblem(horizon, model, nullptr),
            "points[3].t: 61 s is beyond 60 s after the stamp");

  TargetTrajectory overflow = chunk;
  overflow.size = kMaxTrajectoryPoints + 1;
  EXPECT_EQ(trajectoryProblem(overflow, model, nullptr),
            "points: 65 points, at most 64 fit a trajectory (send the rest in the next one)");

  TargetTrajectory empty = chunk;
  empty.size = 0;
  EXPECT_EQ(trajectoryProblem(empty, model, nullptr),
            "points: a trajectory needs at least one point");

  TargetTrajectory skewed = chunk;
  skewed.points[0].pose.rotation *= 1.1;
  EXPECT_NE(trajectoryProblem(skewed, model, nullptr).find("points[0].pose: the orientation"),
            std::string::npos);

  TargetTrajectory grip = chunk;
  grip.points[1].has_gripper = true;
  grip.points[1].gripper_opening = 0.2;
  EXPECT_EQ(trajectoryProblem(grip, model, nullptr),
            "points[1].gripper: the robot " + model.name + " has no gripper");
  EXPECT_EQ(trajectoryProblem(grip, model, &hand),
            "points[1].gripper: opening 0.2 m is outside the gripper's range [0, 0.08] m");
}

TEST_F(TrajectoryChecks, JointTrajectoriesAreCheckedAgainstTheModel) {
  TargetTrajectory joints;
  joints.space = TrajectorySpace::kJoint;
  joints.size = 2;
  joints.points[0].q = test::fr3Home();
  joints.points[1].t = 0.5;
  joints.points[1].q = test::fr3Home();
  EXPECT_EQ(trajectoryProblem(joints, model, nullptr), "");
  joints.points[1].q[3] = 1.0;  // fr3_joint4 is within [-3.07, -0.07]
  EXPECT_NE(trajectoryProblem(joints, model, nullptr).find("points[1].q: joint fr3_joint4 = 1"),
            std::string::npos);
  joints.points[1].q = VectorX::Zero(6);
  EXPECT_EQ(trajectoryProblem(joints, model, nullptr),
            "points[1].q: 6 values where the robot has 7 joints");
}

}  // namespace
}  // namespace crisp::loop
