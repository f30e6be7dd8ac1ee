#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp {

// Only masses and centres of mass matter: g_i = -S_i . (M_i g0, H_i x g0) with M_i and
// H_i the mass and first moment of everything joint i carries.
const VectorX& gravity(const Model& model, Data& data, ConstVectorRef q) {
  const int n = model.dof();
  data.tau.resize(n);
  detail::jointPoses(model, data, q, n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    data.first_moment[i] = joint.body.mass * data.joint_pose[i].apply(joint.body.com);
  }
  double mass = 0.0;
  Vector3d first_moment = Vector3d::Zero();
  const Vector3d& g0 = model.gravity;
  for (int i = n - 1; i >= 0; --i) {
    mass += model.joints[i].body.mass;
    first_moment += data.first_moment[i];
    const Transform& pose = data.joint_pose[i];
    const Vector3d axis = pose.rotation.col(2);
    if (model.joints[i].type == JointType::kRevolute) {
      // Moment of gravity about the joint axis through the joint origin.
      const Vector3d moment = (first_moment - mass * pose.translation).cross(g0);
      data.tau[i] = -axis.dot(moment);
    } else {
      data.tau[i] = -mass * axis.dot(g0);
    }
  }
  return data.tau;
}

}  // namespace crisp
