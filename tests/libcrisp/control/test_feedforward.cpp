// crisp.feedforward: the reference motion of a trajectory in the law. Off, the law is the paper's
// to the bit whatever motion the targets carry; on, the damping acts on the velocity error and
// operational space takes the reference acceleration, checked against libcrisp's dynamics
// (the commanded task acceleration) and independent formulas.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "control_test_support.hpp"
#include "crisp/algorithms/lie.hpp"

namespace crisp::control {
namespace {

using test::bareParameters;
using test::endEffectorPose;
using test::interiorConfiguration;
using test::loadFr3;
using test::makeState;

class FeedForward : public ::testing::Test {
 protected:
  FeedForward() : model_(loadFr3()), data_(model_), rng_(7) {}
  VectorX randomQ() { return interiorConfiguration(model_, rng_); }
  VectorX randomV(double scale) { return crisp::test::randomVector(model_.dof(), scale, rng_); }
  Vector6 randomTwist(double scale) {
    Vector6 v;
    for (int i = 0; i < 6; ++i) v[i] = std::uniform_real_distribution<double>(-scale, scale)(rng_);
    return v;
  }
  Targets movingTarget(const VectorX& q) {
    Targets targets;
    const Transform pose = endEffectorPose(model_, q);
    targets.pose = {so3Exp(Vector3d(0.05, -0.02, 0.03)) * pose.rotation,
                    pose.translation + Vector3d(0.01, -0.02, 0.015)};
    targets.has_reference_motion = true;
    targets.reference_twist = randomTwist(0.3);
    targets.reference_acceleration = randomTwist(2.0);
    return targets;
  }
  Model model_;
  Data data_;
  std::mt19937 rng_;
};

// Every shipped kind of law (impedance, operational space, both frames, nullspace, filters,
// rate limit): off, the reference motion changes nothing; on with zero motion, nothing either.
TEST_F(FeedForward, OffTheLawIsThePapersWhateverTheTargetsCarry) {
  for (const bool osc : {false, true}) {
    for (const TaskFrame frame : {TaskFrame::kBase, TaskFrame::kEndEffector}) {
      ControllerParameters p = defaultParameters(model_);
      p.use_operational_space = osc;
      p.task.frame = frame;
      p.use_gravity_compensation = true;
      p.use_coriolis_compensation = true;
      Controller plain, carrying, on_at_rest;
      plain.configure(model_, p);
      carrying.configure(model_, p);
      ControllerParameters on = p;
      on.feedforward.enabled = true;
      on_at_rest.configure(model_, on);
      const VectorX q0 = randomQ();
      for (Controller* c : {&plain, &carrying, &on_at_rest}) c->reset(makeState(q0, randomV(0)));
      for (int tick = 0; tick < 50; ++tick) {
        const VectorX q = q0 + randomV(0.01), qd = randomV(0.3);
        Targets targets = movingTarget(q0);
        Targets without = targets;
        without.has_reference_motion = false;
        Targets at_rest = targets;
        at_rest.reference_twist.setZero();
        at_rest.reference_acceleration.setZero();
        const VectorX a = plain.update(makeState(q, qd), without, 1e-3).tau;
        const VectorX b = carrying.update(makeState(q, qd), targets, 1e-3).tau;
        const VectorX c = on_at_rest.update(makeState(q, qd), at_rest, 1e-3).tau;
        EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-12) << "osc " << osc << " tick " << tick;
        EXPECT_LE((a - c).cwiseAbs().maxCoeff(), 1e-12) << "osc " << osc << " tick " << tick;
      }
    }
  }
}

// Cartesian impedance: tau = J^T (K e + D (v_ref - J qd)), in either frame.
TEST_F(FeedForward, ImpedanceDampsTheVelocityError) {
  for (const TaskFrame frame : {TaskFrame::kBase, TaskFrame::kEndEffector}) {
    ControllerParameters p = bareParameters(model_);
    p.task.stiffness << 800, 700, 600, 40, 30, 20;
    p.task.damping << 60, 50, 40, 3, 2, 1;
    p.task.frame = frame;
    p.feedforward.enabled = true;
    Controller controller;
    controller.configure(model_, p);
    for (int k = 0; k < 20; ++k) {
      const VectorX q = randomQ(), qd = randomV(0.5);
      controller.reset(makeState(q, qd));
      const Targets targets = movingTarget(q);
      const ControllerOutput& out = controller.update(makeState(q, qd), targets, 1e-3);
      const Matrix3d r = endEffectorPose(model_, q).rotation;
      Vector6 v_ref = targets.reference_twist;
      Matrix6X j =
          frameJacobian(model_, data_, q, model_.end_effector, ReferenceFrame::kLocalWorldAligned);
      if (frame == TaskFrame::kEndEffector) {
        v_ref << r.transpose() * v_ref.head<3>(), r.transpose() * v_ref.tail<3>();
        j = frameJacobian(model_, data_, q, model_.end_effector, ReferenceFrame::kLocal);
      }
      const Vector6 wrench = p.task.stiffness.cwiseProduct(out.pose_error) +
                             p.task.damping.cwiseProduct(Vector6(v_ref - j * qd));
      const Eigen::VectorXd expected = j.transpose() * wrench;
      EXPECT_LT((Eigen::VectorXd(out.tau) - expected).cwiseAbs().maxCoeff(), 1e-10);
    }
  }
}

// Operational space with a perfect model: the commanded task acceleration J qdd (through
// libcrisp's forward dynamics) is a_ref + Kp e + Kd (v_ref - v), axis by axis.
TEST_F(FeedForward, OperationalSpaceCommandsTheReferenceAcceleration) {
  ControllerParameters p = bareParameters(model_);
  p.use_operational_space = true;
  p.operational_space_regularization = 0.0;
  p.use_gravity_compensation = true;
  p.use_coriolis_compensation = true;
  p.task.stiffness << 900, 800, 700, 90, 80, 70;
  p.task.damping << 60, 56, 52, 19, 18, 17;
  p.feedforward.enabled = true;
  Controller controller;
  controller.configure(model_, p);
  for (int k = 0; k < 20; ++k) {
    const VectorX q = randomQ(), qd = randomV(0.4);
    controller.reset(makeState(q, qd));
    const Targets targets = movingTarget(q);
    const ControllerOutput& out = controller.update(makeState(q, qd), targets, 1e-3);
    const VectorX qdd = forwardDynamics(model_, data_, q, qd, out.tau);
    const Matrix6X j =
        frameJacobian(model_, data_, q, model_.end_effector, ReferenceFrame::kLocalWorldAligned);
    // J qdd is what the law commands (J M^-1 J^T Lambda w = w); the drift dJ/dt qd of the
    // end effector's acceleration is the same with and without the feed-forward.
    const Vector6 commanded = j * qdd;
    const Vector6 expected = targets.reference_acceleration +
                             p.task.stiffness.cwiseProduct(out.pose_error) +
                             p.task.damping.cwiseProduct(Vector6(targets.reference_twist - j * qd));
    EXPECT_LT((commanded - expected).norm(), 1e-6 * expected.norm()) << k;
  }
}

// crisp.feedforward.inertia: the impedance adds J^T Lambda a_ref, Lambda = (J M^-1 J^T)^-1
// computed here with Eigen's inverse.
TEST_F(FeedForward, InertiaCarriesTheImpedanceAlongTheReferenceAcceleration) {
  ControllerParameters p = bareParameters(model_);
  p.task.stiffness << 800, 700, 600, 40, 30, 20;
  p.task.damping << 60, 50, 40, 3, 2, 1;
  p.operational_space_regularization = 0.0;
  p.feedforward.enabled = true;
  ControllerParameters with_inertia = p;
  with_inertia.feedforward.inertia = true;
  Controller velocity_only, carried;
  velocity_only.configure(model_, p);
  carried.configure(model_, with_inertia);
  for (int k = 0; k < 20; ++k) {
    const VectorX q = randomQ(), qd = randomV(0.5);
    velocity_only.reset(makeState(q, qd));
    carried.reset(makeState(q, qd));
    const Targets targets = movingTarget(q);
    const VectorX a = velocity_only.update(makeState(q, qd), targets, 1e-3).tau;
    const VectorX b = carried.update(makeState(q, qd), targets, 1e-3).tau;
    const Eigen::MatrixXd m = crba(model_, data_, q);
    const Eigen::MatrixXd j =
        frameJacobian(model_, data_, q, model_.end_effector, ReferenceFrame::kLocalWorldAligned);
    const Eigen::MatrixXd lambda = (j * m.inverse() * j.transpose()).inverse();
    const Eigen::VectorXd expected = j.transpose() * (lambda * targets.reference_acceleration);
    EXPECT_LT((Eigen::VectorXd(b - a) - expected).cwiseAbs().maxCoeff(),
              1e-8 * expected.cwiseAbs().maxCoeff())
        << k;
  }
}

// A trajectory's reference is tracked as it is: filter.target_pose (here the operational-space
// presets' heavy 0.995) does not lag it.
TEST_F(FeedForward, ASmoothReferenceIsNotFilteredAgain) {
  ControllerParameters p = bareParameters(model_);
  p.task.stiffness << 500, 500, 500, 30, 30, 30;
  p.filter.target_pose = 0.995;
  Controller controller;
  controller.configure(model_, p);
  const VectorX q = randomQ(), qd = VectorX::Zero(7);
  controller.reset(makeState(q, qd));
  Targets targets = movingTarget(q);
  targets.smooth_reference = true;
  const ControllerOutput& out = controller.update(makeState(q, qd), targets, 1e-3);
  EXPECT_LT((out.reference_pose.translation - targets.pose.translation).norm(), 1e-15);
  EXPECT_NEAR(out.pose_error.head<3>().norm(),
              (targets.pose.translation - endEffectorPose(model_, q).translation).norm(), 1e-12);
  // A single target that follows moves the filter on from there, not from the start.
  Targets single = targets;
  single.smooth_reference = false;
  const ControllerOutput& next = controller.update(makeState(q, qd), single, 1e-3);
  EXPECT_LT((next.reference_pose.translation - targets.pose.translation).norm(), 1e-12);
}

// A joint trajectory's reference velocity drives the nullspace damping only with feed-forward.
TEST_F(FeedForward, JointReferenceVelocityEntersTheNullspaceOnlyWhenOn) {
  ControllerParameters p = bareParameters(model_);
  p.nullspace.stiffness = VectorX::Constant(7, 20.0);
  p.nullspace.damping = VectorX::Constant(7, 4.0);
  for (const bool on : {false, true}) {
    p.feedforward.enabled = on;
    Controller controller;
    controller.configure(model_, p);
    const VectorX q = randomQ(), qd = randomV(0.2);
    controller.reset(makeState(q, qd));
    Targets targets;
    targets.pose = endEffectorPose(model_, q);
    targets.q = q;
    targets.has_reference_motion = true;
    targets.reference_qd = VectorX::Constant(7, 0.3);
    const ControllerOutput& out = controller.update(makeState(q, qd), targets, 1e-3);
    const VectorX qd_target = on ? targets.reference_qd : VectorX(VectorX::Zero(7));
    const VectorX expected = 4.0 * (qd_target - qd);
    EXPECT_LT((out.terms.nullspace - expected).cwiseAbs().maxCoeff(), 1e-12) << on;
  }
}

}  // namespace
}  // namespace crisp::control
