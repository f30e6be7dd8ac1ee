#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp {

// Composite-rigid-body algorithm in base coordinates: composite inertias are plain
// sums, and M(i, j) = S_i . (Ic_j S_j) for i <= j.
const MatrixX& crba(const Model& model, Data& data, ConstVectorRef q) {
  const int n = model.dof();
  detail::jointPoses(model, data, q, n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    const Transform& pose = data.joint_pose[i];
    detail::motionSubspace(joint, pose, data.motion_subspace[i]);
    detail::worldInertia(joint.body, pose, data.composite_mass[i], data.composite_first_moment[i],
                         data.composite_rotational_inertia[i]);
  }
  for (int i = n - 2; i >= 0; --i) {
    data.composite_mass[i] += data.composite_mass[i + 1];
    data.composite_first_moment[i] += data.composite_first_moment[i + 1];
    data.composite_rotational_inertia[i] += data.composite_rotational_inertia[i + 1];
  }
  data.mass_matrix.resize(n, n);
  for (int j = 0; j < n; ++j) {
    // Momentum of the composite body j moving with the unit twist of joint j, kept in
    // two 3-vectors: a packed 6-vector temporary costs a store-forwarding stall here.
    const Vector3d v = data.motion_subspace[j].head<3>();
    const Vector3d w = data.motion_subspace[j].tail<3>();
    const Vector3d& h = data.composite_first_moment[j];
    const Vector3d linear = data.composite_mass[j] * v + w.cross(h);
    const Vector3d angular = data.composite_rotational_inertia[j] * w + h.cross(v);
    for (int i = 0; i <= j; ++i) {
      const Vector6& si = data.motion_subspace[i];
      const double mij = si.head<3>().dot(linear) + si.tail<3>().dot(angular);
      data.mass_matrix(i, j) = mij;
      data.mass_matrix(j, i) = mij;
    }
  }
  return data.mass_matrix;
}

}  // namespace crisp
