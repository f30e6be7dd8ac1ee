#pragma once
// Shared inner loops of the algorithms (private header). Inline so every
// algorithm gets them fused into its own pass.
#include <cmath>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"
#include "joint_sincos.hpp"

namespace crisp::detail {

// Placement of joint i in its parent's frame at q: placement * Rz(q) or * Tz(q).
[[gnu::always_inline]] inline void jointPlacement(const Joint& joint, double q, Transform& out) {
  const Matrix3d& r = joint.placement.rotation;
  out.translation = joint.placement.translation;
  if (joint.type == JointType::kRevolute) {
    double s, c;
    jointSinCos(q, s, c);
    out.rotation.col(0) = c * r.col(0) + s * r.col(1);
    out.rotation.col(1) = c * r.col(1) - s * r.col(0);
    out.rotation.col(2) = r.col(2);
  } else {
    out.rotation = r;
    out.translation += q * r.col(2);
  }
}

// All placements first, in a loop without a carried dependency, so the trigonometry
// of every joint overlaps instead of stalling the chain of pose products.
[[gnu::always_inline]] inline void jointPlacements(const Model& model, Data& data, ConstVectorRef q,
                                                   int count) {
  for (int i = 0; i < count; ++i) jointPlacement(model.joints[i], q[i], data.joint_placement[i]);
}

// Pose of joint i in the base frame from its parent's pose and its placement.
[[gnu::always_inline]] inline void composeJointPose(const Transform& parent,
                                                    const Transform& placement, Transform& out) {
  out.rotation.noalias() = parent.rotation * placement.rotation;
  out.translation.noalias() = parent.translation + parent.rotation * placement.translation;
}

// Placements and base-frame poses of joints 0..count-1.
[[gnu::always_inline]] inline void jointPoses(const Model& model, Data& data, ConstVectorRef q,
                                              int count) {
  jointPlacements(model, data, q, count);
  if (count > 0) data.joint_pose[0] = data.joint_placement[0];
  for (int i = 1; i < count; ++i) {
    composeJointPose(data.joint_pose[i - 1], data.joint_placement[i], data.joint_pose[i]);
  }
}

// Unit twist of joint i in the base frame about the base origin: (p x z, z) or (z, 0).
inline void motionSubspace(const Joint& joint, const Transform& pose, Vector6& s) {
  const Vector3d axis = pose.rotation.col(2);
  if (joint.type == JointType::kRevolute) {
    s.head<3>() = pose.translation.cross(axis);
    s.tail<3>() = axis;
  } else {
    s.head<3>() = axis;
    s.tail<3>().setZero();
  }
}

// Body inertia in base coordinates about the base origin.
inline void worldInertia(const BodyInertia& body, const Transform& pose, double& mass,
                         Vector3d& first_moment, Matrix3d& rotational) {
  const Vector3d com = pose.apply(body.com);
  mass = body.mass;
  first_moment = body.mass * com;
  rotational.noalias() = pose.rotation * body.inertia_com * pose.rotation.transpose();
  const double c2 = com.squaredNorm();
  rotational.noalias() -= first_moment * com.transpose();
  rotational.diagonal().array() += body.mass * c2;
}

// Spatial inertia (m, h, I_O) times a twist (v, w): momentum (m v + w x h, I_O w + h x v).
inline Vector6 applyInertia(double mass, const Vector3d& h, const Matrix3d& rotational,
                            const Vector6& twist) {
  Vector6 out;
  const Vector3d v = twist.head<3>();
  const Vector3d w = twist.tail<3>();
  out.head<3>() = mass * v + w.cross(h);
  out.tail<3>() = rotational * w + h.cross(v);
  return out;
}

// Motion cross product v x m.
inline Vector6 crossMotion(const Vector6& v, const Vector6& m) {
  Vector6 out;
  out.head<3>() = v.tail<3>().cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
  out.tail<3>() = v.tail<3>().cross(m.tail<3>());
  return out;
}

// Force cross product v x* f.
inline Vector6 crossForce(const Vector6& v, const Vector6& f) {
  Vector6 out;
  out.head<3>() = v.tail<3>().cross(f.head<3>());
  out.tail<3>() = v.tail<3>().cross(f.tail<3>()) + v.head<3>().cross(f.head<3>());
  return out;
}

}  // namespace crisp::detail
