#include "crisp/algorithms/lie.hpp"
#include "kinematics_pass.hpp"
#include "rnea_pass.hpp"

namespace crisp {

const VectorX& coriolis(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd) {
  data.tau.resize(model.dof());
  detail::rneaPass(model, data, q, qd, nullptr, false, nullptr);
  return data.tau;
}

namespace {

Matrix6 spatialInertiaMatrix(double mass, const Vector3d& h, const Matrix3d& rotational) {
  Matrix6 y;
  const Matrix3d hx = skew(h);
  y << mass * Matrix3d::Identity(), -hx, hx, rotational;
  return y;
}

Matrix6 motionCrossMatrix(const Vector6& v) {
  Matrix6 x = Matrix6::Zero();
  const Matrix3d wx = skew(v.tail<3>());
  x.topLeftCorner<3, 3>() = wx;
  x.topRightCorner<3, 3>() = skew(v.head<3>());
  x.bottomRightCorner<3, 3>() = wx;
  return x;
}

// Matrix of u -> u x* f (f fixed).
Matrix6 forceCrossOperand(const Vector6& f) {
  Matrix6 x = Matrix6::Zero();
  const Matrix3d fl = skew(f.head<3>());
  x.topRightCorner<3, 3>() = -fl;
  x.bottomLeftCorner<3, 3>() = -fl;
  x.bottomRightCorner<3, 3>() = -skew(f.tail<3>());
  return x;
}

}  // namespace

// C = sum_k J_k^T (Y_k dJ_k + B_k J_k) with the body Coriolis factor
// B = 1/2 ((v x*) Y - Y (v x) + (Y v) x*-operand), which gives B v = v x* Y v and a
// skew-symmetric dY/dt - 2B, hence dM/dt - 2C skew. Composite sums over the chain
// make it O(n^2).
const MatrixX& coriolisMatrix(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd) {
  const int n = model.dof();
  Vector6 parent_velocity = Vector6::Zero();
  std::array<Matrix6, kMaxDof>& composite_inertia = data.composite_coriolis;
  std::array<Matrix6, kMaxDof> composite_b;
  detail::jointPoses(model, data, q, n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    const Transform& pose = data.joint_pose[i];
    detail::motionSubspace(joint, pose, data.motion_subspace[i]);
    data.velocity[i] = parent_velocity + data.motion_subspace[i] * qd[i];
    data.subspace_rate[i] = detail::crossMotion(data.velocity[i], data.motion_subspace[i]);
    parent_velocity = data.velocity[i];
    double mass;
    Vector3d h;
    Matrix3d rotational;
    detail::worldInertia(joint.body, pose, mass, h, rotational);
    const Matrix6 y = spatialInertiaMatrix(mass, h, rotational);
    const Matrix6 vx = motionCrossMatrix(data.velocity[i]);
    const Vector6 momentum = y * data.velocity[i];
    composite_inertia[i] = y;
    composite_b[i] = 0.5 * (-vx.transpose() * y - y * vx + forceCrossOperand(momentum));
  }
  for (int i = n - 2; i >= 0; --i) {
    composite_inertia[i] += composite_inertia[i + 1];
    composite_b[i] += composite_b[i + 1];
  }
  data.coriolis_matrix.setZero(n, n);
  for (int j = 0; j < n; ++j) {
    const Vector6& sj = data.motion_subspace[j];
    const Vector6 column = composite_inertia[j] * data.subspace_rate[j] + composite_b[j] * sj;
    for (int i = 0; i <= j; ++i) data.coriolis_matrix(i, j) = data.motion_subspace[i].dot(column);
    for (int i = j + 1; i < n; ++i) {
      const Vector6& si = data.motion_subspace[i];
      data.coriolis_matrix(i, j) = (composite_inertia[i] * si).dot(data.subspace_rate[j]) +
                                   (composite_b[i].transpose() * si).dot(sj);
    }
  }
  return data.coriolis_matrix;
}

}  // namespace crisp
