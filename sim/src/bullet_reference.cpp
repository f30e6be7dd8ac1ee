#include "crisp/sim/bullet_reference.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace crisp::sim {
namespace {

btVector3 toBullet(const Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

// Bullet's quaternion is (x, y, z, w); Eigen's constructor takes (w, x, y, z).
btQuaternion toBullet(const Matrix3d& rotation) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(rotation).normalized();
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// btMultiBody wants a diagonal inertia in each link's frame, so every link frame is
// the body's principal frame at its centre of mass.
struct PrincipalFrame {
  Matrix3d axes;     // columns: principal axes in the joint frame (a rotation)
  Vector3d moments;  // diagonal inertia in those axes
};

PrincipalFrame principalFrame(const Matrix3d& inertia_com) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> solver(inertia_com);
  PrincipalFrame frame{solver.eigenvectors(), solver.eigenvalues()};
  // Eigenvectors may form a reflection; flipping one axis keeps the diagonal.
  if (frame.axes.determinant() < 0.0) frame.axes.col(2) = -frame.axes.col(2);
  return frame;
}

}  // namespace

struct BulletReference::Impl {
  std::unique_ptr<btMultiBody> body;
  std::vector<double> masses;
  btVector3 gravity;
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;

  int dof() const { return body->getNumDofs(); }

  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    for (int i = 0; i < dof(); ++i) {
      body->setJointPos(i, q[i]);
      body->setJointVel(i, qd[i]);
    }
  }

  // Joint accelerations from the articulated-body algorithm at the current state.
  // dt = 0: nothing is integrated. Also refreshes the buffers that
  // calcAccelerationDeltasMultiDof reuses.
  Eigen::VectorXd articulatedBodyAccelerations(const Eigen::VectorXd& tau) {
    body->clearForcesAndTorques();
    // A lone btMultiBody has no gravity of its own (the dynamics world normally
    // applies it this way): weight at each centre of mass, world = base frame.
    for (int i = 0; i < dof(); ++i) {
      body->addLinkForce(i, masses[i] * gravity);
      body->addJointTorque(i, tau[i]);
    }
    body->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, scratch_r, scratch_v, scratch_m,
                                                               false, false, false);
    // The ABA writes 6 base entries then the joint accelerations at scratch_r[dof].
    Eigen::VectorXd qdd(dof());
    for (int i = 0; i < dof(); ++i) qdd[i] = scratch_r[dof() + 6 + i];
    return qdd;
  }
};

BulletReference::BulletReference(const Model& model) : impl_(std::make_unique<Impl>()) {
  const int n = model.dof();
  // Fixed massless base whose frame is crisp's base frame (the world here).
  impl_->body = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), true, false);
  impl_->gravity = toBullet(model.gravity);

  // Pose of the previous link frame (principal frame at the com) in the previous
  // joint frame; the base's is the identity.
  Transform parent_link = Transform::identity();
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    const PrincipalFrame principal = principalFrame(joint.body.inertia_com);
    const Transform link{principal.axes, joint.body.com};  // in joint i's frame
    // Joint i's frame at q = 0, in the parent link frame.
    const Transform joint_in_parent = parent_link.inverse() * joint.placement;
    const Matrix3d link_in_parent = joint_in_parent.rotation * link.rotation;

    // The pivot is joint i's origin, which lies on its axis.
    const btQuaternion rot_parent_to_this = toBullet(Matrix3d(link_in_parent.transpose()));
    const btVector3 axis = toBullet(Vector3d(link.rotation.transpose() * Vector3d::UnitZ()));
    const btVector3 parent_com_to_pivot = toBullet(joint_in_parent.translation);
    const btVector3 pivot_to_com = toBullet(Vector3d(link.rotation.transpose() * link.translation));
    const btVector3 inertia = toBullet(principal.moments);
    if (joint.type == JointType::kPrismatic) {
      impl_->body->setupPrismatic(i, joint.body.mass, inertia, i - 1, rot_parent_to_this, axis,
                                  parent_com_to_pivot, pivot_to_com, true);
    } else {
      impl_->body->setupRevolute(i, joint.body.mass, inertia, i - 1, rot_parent_to_this, axis,
                                 parent_com_to_pivot, pivot_to_com, true);
    }
    impl_->masses.push_back(joint.body.mass);
    parent_link = link;
  }
  impl_->body->finalizeMultiDof();
  // Defaults (damping 0.04, max coordinate velocity 100) would add forces that no
  // rigid-body model has.
  impl_->body->setLinearDamping(0.0);
  impl_->body->setAngularDamping(0.0);
  impl_->body->setMaxCoordinateVelocity(1e30);
  impl_->body->setUseGyroTerm(true);
  impl_->body->setCanSleep(false);
}

BulletReference::~BulletReference() = default;

Eigen::MatrixXd BulletReference::massMatrix(const Eigen::VectorXd& q) {
  const int n = impl_->dof();
  impl_->setState(q, Eigen::VectorXd::Zero(n));
  impl_->articulatedBodyAccelerations(Eigen::VectorXd::Zero(n));
  // Columns of M^-1: acceleration response to a unit torque at each joint.
  Eigen::MatrixXd inverse_mass(n, n);
  std::vector<btScalar> force(6 + n), response(6 + n);
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  for (int j = 0; j < n; ++j) {
    std::fill(force.begin(), force.end(), 0.0);
    force[6 + j] = 1.0;
    impl_->body->calcAccelerationDeltasMultiDof(force.data(), response.data(), scratch_r,
                                                scratch_v);
    for (int i = 0; i < n; ++i) inverse_mass(i, j) = response[6 + i];
  }
  return inverse_mass.inverse();
}

Eigen::VectorXd BulletReference::forwardDynamics(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qd,
                                                 const Eigen::VectorXd& tau) {
  impl_->setState(q, qd);
  return impl_->articulatedBodyAccelerations(tau);
}

Eigen::VectorXd BulletReference::inverseDynamics(const Eigen::VectorXd& q,
                                                 const Eigen::VectorXd& qd,
                                                 const Eigen::VectorXd& qdd) {
  const Eigen::MatrixXd mass = massMatrix(q);
  // With tau = 0, qdd0 = -M^-1 (C qd + g), so the bias is -M qdd0.
  const Eigen::VectorXd bias = -mass * forwardDynamics(q, qd, Eigen::VectorXd::Zero(q.size()));
  return mass * qdd + bias;
}

Eigen::VectorXd BulletReference::gravity(const Eigen::VectorXd& q) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  return inverseDynamics(q, zero, zero);
}

Eigen::VectorXd BulletReference::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  return inverseDynamics(q, qd, Eigen::VectorXd::Zero(q.size())) - gravity(q);
}

}  // namespace crisp::sim
