// The gripper's position loop with a force limit, against an analytic finger plant: it
// reaches a target at its speed limit, squeezes an object with exactly the force limit and
// says so, lets go when opened, notices an object slipping out, and never exceeds its
// peak force for longer than allowed.
#include "crisp/control/gripper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/finger_plant.hpp"

namespace crisp::control {
namespace {

constexpr double kDt = 0.001;

struct Rig {
  GripperParameters p;
  GripperControl control;
  test::FingerPlant plant;
  double max_speed_seen = 0.0;

  explicit Rig(double opening = 0.08) : control(p) {
    plant.x = opening;
    control.reset(opening);
  }
  void run(double seconds) {
    const int ticks = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < ticks; ++i) {
      plant.step(control.update(plant.x, plant.v, kDt), kDt);
      max_speed_seen = std::fmax(max_speed_seen, std::abs(plant.v));
    }
  }
  // Seconds until the opening is within tol of x (at most limit_s).
  double timeTo(double x, double tol, double limit_s) {
    for (double t = 0.0; t < limit_s; t += kDt) {
      if (std::abs(plant.x - x) < tol) return t;
      plant.step(control.update(plant.x, plant.v, kDt), kDt);
      max_speed_seen = std::fmax(max_speed_seen, std::abs(plant.v));
    }
    return limit_s;
  }
};

TEST(Gripper, StartsWhereItIsAndHoldsStill) {
  Rig rig(0.03);
  rig.run(0.5);
  EXPECT_NEAR(rig.plant.x, 0.03, 1e-6);
  EXPECT_EQ(rig.control.grasp(), GraspState::kReached);
  EXPECT_DOUBLE_EQ(rig.control.target(), 0.03);
}

TEST(Gripper, ReachesATargetAtItsSpeed) {
  Rig rig(0.08);
  rig.control.command({0.02, 0.05, 0.0});
  // 60 mm at 50 mm/s: 1.2 s, plus the loop's lag.
  const double t = rig.timeTo(0.02, 0.5e-3, 3.0);
  EXPECT_GT(t, 1.15);
  EXPECT_LT(t, 1.35);
  EXPECT_LT(rig.max_speed_seen, 0.05 * 1.1);  // the loop lags the reference's start by a few %
  rig.run(0.3);
  EXPECT_NEAR(rig.plant.x, 0.02, 0.1e-3);
  EXPECT_EQ(rig.control.grasp(), GraspState::kReached);
}

TEST(Gripper, NeverFasterThanMaxSpeed) {
  Rig rig(0.0);
  rig.control.command({0.08, 10.0, 0.0});  // asks 10 m/s
  rig.run(2.0);
  EXPECT_LT(rig.max_speed_seen, rig.p.max_speed * 1.1);
  EXPECT_NEAR(rig.plant.x, 0.08, 0.2e-3);
}

TEST(Gripper, SqueezesAnObjectWithTheForceLimitAndCallsItHeld) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.control.command({0.0, 0.0, 40.0});
  rig.run(1.5);
  EXPECT_EQ(rig.control.grasp(), GraspState::kHeld);
  EXPECT_NEAR(rig.control.force(), 40.0, 0.5);
  EXPECT_NEAR(rig.plant.contact_force, 40.0, 0.5);
  EXPECT_NEAR(rig.plant.x, 0.05, 0.5e-3);
  // Held means held: re-sending the same command at 30 Hz changes nothing.
  for (int i = 0; i < 30; ++i) {
    rig.control.command({0.0, 0.0, 40.0});
    rig.run(1.0 / 30);
  }
  EXPECT_EQ(rig.control.grasp(), GraspState::kHeld);
  EXPECT_NEAR(rig.control.force(), 40.0, 0.5);
}

TEST(Gripper, DefaultForceIsTheContinuousOne) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.control.command({0.0, 0.0, 0.0});
  rig.run(1.5);
  EXPECT_EQ(rig.control.grasp(), GraspState::kHeld);
  EXPECT_NEAR(rig.control.force(), rig.p.force_continuous, 0.5);
}

TEST(Gripper, OpeningReleasesTheObject) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.control.command({0.0, 0.0, 40.0});
  rig.run(1.5);
  ASSERT_EQ(rig.control.grasp(), GraspState::kHeld);
  rig.control.command({0.08, 0.0, 40.0});
  rig.run(0.05);
  EXPECT_EQ(rig.control.grasp(), GraspState::kMoving);
  EXPECT_EQ(rig.plant.contact_force, 0.0);  // let go at once: no wound-up error behind it
  rig.run(1.0);
  EXPECT_NEAR(rig.plant.x, 0.08, 0.5e-3);
  EXPECT_EQ(rig.control.grasp(), GraspState::kReached);
}

TEST(Gripper, AnObjectSlippingOutIsLost) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.control.command({0.0, 0.0, 40.0});
  rig.run(1.5);
  ASSERT_EQ(rig.control.grasp(), GraspState::kHeld);
  rig.plant.object = false;  // gone
  rig.run(0.2);
  EXPECT_EQ(rig.control.grasp(), GraspState::kLost);
  rig.run(1.0);
  EXPECT_EQ(rig.control.grasp(), GraspState::kLost);  // until the gripper is opened again
  rig.control.command({0.06, 0.0, 0.0});
  rig.run(0.1);
  EXPECT_EQ(rig.control.grasp(), GraspState::kMoving);
}

// A yawed cube squeezed square to the fingers, or a soft object giving: the opening narrows
// by more than lost_drop, but slowly (2 mm/s, the fingers stopped): still held, and the
// object then slipping out from the narrower opening is lost all the same.
TEST(Gripper, AnObjectSettlingIntoTheFingersStaysHeld) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.plant.object_width = 0.061;
  rig.control.command({0.0, 0.0, 70.0});
  rig.run(1.5);
  ASSERT_EQ(rig.control.grasp(), GraspState::kHeld);
  for (int i = 0; i < 5500; ++i) {  // 11 mm in 5.5 s
    rig.plant.object_width -= 0.002 * kDt;
    rig.run(kDt);
    ASSERT_EQ(rig.control.grasp(), GraspState::kHeld) << "tick " << i;
  }
  EXPECT_NEAR(rig.plant.x, 0.05, 0.5e-3);
  EXPECT_NEAR(rig.control.force(), 70.0, 0.5);
  rig.plant.object = false;
  rig.run(0.2);
  EXPECT_EQ(rig.control.grasp(), GraspState::kLost);
}

TEST(Gripper, ClosingOnNothingReachesClosedNotHeld) {
  Rig rig(0.08);
  rig.control.command({0.0, 0.0, 40.0});
  rig.run(1.5);
  EXPECT_NEAR(rig.plant.x, 0.0, 0.5e-3);
  EXPECT_NE(rig.control.grasp(), GraspState::kHeld);
}

TEST(Gripper, ThePeakForceLastsPeakTimeThenTheContinuousForce) {
  Rig rig(0.08);
  rig.plant.object = true;
  rig.control.command({0.0, 0.0, 1000.0});  // more than the peak: clamped to it
  rig.run(0.8);
  EXPECT_NEAR(rig.control.force(), rig.p.force_peak, 1.0);
  rig.run(1.0);  // more than 1 s above the continuous force (from contact, at about 0.4 s)
  EXPECT_NEAR(rig.control.force(), rig.p.force_continuous, 1.0);
  EXPECT_EQ(rig.control.grasp(), GraspState::kHeld);
}

TEST(Gripper, CommandsAreClampedToTheRange) {
  Rig rig(0.04);
  rig.control.command({-1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(rig.control.target(), 0.0);
  rig.control.command({1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(rig.control.target(), 0.08);
  rig.control.command({std::nan(""), 0.0, 0.0});  // ignored
  EXPECT_DOUBLE_EQ(rig.control.target(), 0.08);
}

TEST(Gripper, NormalizedValues) {
  GripperParameters p;
  p.opening_min = 0.01;
  p.opening_max = 0.09;
  EXPECT_DOUBLE_EQ(openingFromValue(p, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(openingFromValue(p, 1.0), 0.09);
  EXPECT_DOUBLE_EQ(openingFromValue(p, 0.5), 0.05);
  EXPECT_DOUBLE_EQ(openingFromValue(p, 2.0), 0.09);
  EXPECT_DOUBLE_EQ(valueFromOpening(p, 0.05), 0.5);
}

TEST(Gripper, ParameterProblemsNameTheKey) {
  GripperParameters p;
  EXPECT_STREQ(gripperParametersProblem(p), "");
  p.force_peak = 10.0;
  EXPECT_EQ(std::string(gripperParametersProblem(p)), "force_peak must be >= force_continuous (N)");
  p = {};
  p.opening_max = 0.0;
  EXPECT_NE(std::string(gripperParametersProblem(p)).find("opening"), std::string::npos);
  p = {};
  p.kp = std::nan("");
  EXPECT_NE(std::string(gripperParametersProblem(p)).find("finite"), std::string::npos);
}

}  // namespace
}  // namespace crisp::control
