#pragma once
// The recursive Newton-Euler pass in base coordinates (private header), shared by
// rnea() and coriolis().
#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp::detail {

// qdd may be null (zero acceleration). With_gravity false drops g(q).
inline void rneaPass(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                     const double* qdd, bool with_gravity, const Vector6* external_wrenches) {
  const int n = model.dof();
  Vector6 parent_velocity = Vector6::Zero();
  Vector6 parent_acceleration = Vector6::Zero();
  // A base accelerating upward at g is equivalent to gravity acting on every body.
  if (with_gravity) parent_acceleration.head<3>() = -model.gravity;
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    Transform& pose = data.joint_pose[i];
    composeJointPose(joint, parentPose(data, i), q[i], pose);
    Vector6& s = data.motion_subspace[i];
    motionSubspace(joint, pose, s);
    Vector6& v = data.velocity[i];
    v = parent_velocity + s * qd[i];
    Vector6& a = data.acceleration[i];
    a = parent_acceleration + crossMotion(parent_velocity, s) * qd[i];
    if (qdd != nullptr) a += s * qdd[i];
    double mass;
    Vector3d h;
    Matrix3d rotational;
    worldInertia(joint.body, pose, mass, h, rotational);
    data.force[i] = applyInertia(mass, h, rotational, a) +
                    crossForce(v, applyInertia(mass, h, rotational, v));
    if (external_wrenches != nullptr) {
      const Vector3d f = pose.rotation * external_wrenches[i].head<3>();
      data.force[i].head<3>() -= f;
      data.force[i].tail<3>() -=
          pose.rotation * external_wrenches[i].tail<3>() + pose.translation.cross(f);
    }
    parent_velocity = v;
    parent_acceleration = a;
  }
  // Base coordinates: a child's force adds to its parent's without a transform.
  for (int i = n - 1; i >= 0; --i) {
    data.tau[i] = data.motion_subspace[i].dot(data.force[i]);
    if (i > 0) data.force[i - 1] += data.force[i];
  }
}

}  // namespace crisp::detail
