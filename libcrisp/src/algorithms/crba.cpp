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
    const Vector6 momentum =
        detail::applyInertia(data.composite_mass[j], data.composite_first_moment[j],
                             data.composite_rotational_inertia[j], data.motion_subspace[j]);
    for (int i = 0; i <= j; ++i) {
      const double mij = data.motion_subspace[i].dot(momentum);
      data.mass_matrix(i, j) = mij;
      data.mass_matrix(j, i) = mij;
    }
  }
  return data.mass_matrix;
}

}  // namespace crisp
