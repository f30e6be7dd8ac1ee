// The exciting trajectory: within limits, at rest at t = 0, periodic, consistent.
#include <gtest/gtest.h>

#include "crisp/identify/fourier_trajectory.hpp"
#include "test_support.hpp"

namespace crisp {
namespace {

TEST(FourierTrajectory, StaysWithinLimitsStartsAtRestAndRepeats) {
  const Model model = test::loadRobot(test::kRobots[0]);  // fr3
  identify::FourierTrajectoryOptions options;
  options.seed = 4;
  const identify::FourierTrajectory trajectory(model, identify::limitCentre(model), options);
  const int n = model.dof();
  Eigen::VectorXd q(n), qd(n), qdd(n), q0(n), qd0(n), qdd0(n);
  trajectory.evaluate(0.0, q0.data(), qd0.data(), qdd0.data());
  EXPECT_LT(qd0.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(qdd0.cwiseAbs().maxCoeff(), 1e-12);
  trajectory.evaluate(trajectory.period(), q.data(), qd.data(), qdd.data());
  EXPECT_LT((q - q0).cwiseAbs().maxCoeff(), 1e-9);

  Eigen::VectorXd peak_v = Eigen::VectorXd::Zero(n), peak_a = peak_v;
  const double dt = 1e-4;
  for (double t = 0.0; t < trajectory.period(); t += 0.01) {
    trajectory.evaluate(t, q.data(), qd.data(), qdd.data());
    for (int j = 0; j < n; ++j) {
      const JointLimits& l = model.joints[j].limits;
      EXPECT_GE(q[j], l.lower + options.position_margin - 1e-9) << "joint " << j + 1;
      EXPECT_LE(q[j], l.upper - options.position_margin + 1e-9) << "joint " << j + 1;
      EXPECT_LE(std::abs(qd[j]), options.velocity_fraction * l.velocity + 1e-9);
      EXPECT_LE(std::abs(qdd[j]), options.acceleration + 1e-9);
    }
    peak_v = peak_v.cwiseMax(qd.cwiseAbs());
    peak_a = peak_a.cwiseMax(qdd.cwiseAbs());
    // qd and qdd are the derivatives of q and qd (central differences).
    Eigen::VectorXd qp(n), qm(n), vp(n), vm(n);
    trajectory.evaluate(t + dt, qp.data(), vp.data(), nullptr);
    trajectory.evaluate(t - dt, qm.data(), vm.data(), nullptr);
    EXPECT_LT(((qp - qm) / (2 * dt) - qd).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT(((vp - vm) / (2 * dt) - qdd).cwiseAbs().maxCoeff(), 1e-5);
  }
  // It uses its room: every joint reaches a limit it was given, within a few percent.
  for (int j = 0; j < n; ++j) {
    const JointLimits& l = model.joints[j].limits;
    const double room = 0.5 * (l.upper - l.lower) - options.position_margin;
    const bool at_limit = peak_v[j] > 0.97 * options.velocity_fraction * l.velocity ||
                          peak_a[j] > 0.97 * options.acceleration ||
                          trajectory.peakExcursion()[j] > 0.97 * room;
    EXPECT_TRUE(at_limit) << "joint " << j + 1;
  }
}

TEST(FourierTrajectory, SeedsGiveDifferentTrajectories) {
  const Model model = test::loadRobot(test::kRobots[0]);
  identify::FourierTrajectoryOptions a, b;
  a.seed = 1;
  b.seed = 2;
  const identify::FourierTrajectory ta(model, identify::limitCentre(model), a);
  const identify::FourierTrajectory tb(model, identify::limitCentre(model), b);
  Eigen::VectorXd qa(7), qb(7);
  ta.evaluate(3.0, qa.data(), nullptr, nullptr);
  tb.evaluate(3.0, qb.data(), nullptr, nullptr);
  EXPECT_GT((qa - qb).norm(), 1e-3);
}

}  // namespace
}  // namespace crisp
