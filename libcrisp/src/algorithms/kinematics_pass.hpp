#pragma once
// Shared inner loops of the algorithms (private header). Inline so every
// algorithm gets them fused into its own pass.
#include <cmath>

#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"

namespace crisp::detail {

// Pose of joint i in the base frame from its parent's pose (placement * Rz(q) or Tz(q)).
inline void composeJointPose(const Joint& joint, const Transform& parent, double q,
                             Transform& out) {
  const Matrix3d fixed = parent.rotation * joint.placement.rotation;
  out.translation.noalias() = parent.translation + parent.rotation * joint.placement.translation;
  if (joint.type == JointType::kRevolute) {
    const double c = std::cos(q);
    const double s = std::sin(q);
    out.rotation.col(0) = c * fixed.col(0) + s * fixed.col(1);
    out.rotation.col(1) = c * fixed.col(1) - s * fixed.col(0);
    out.rotation.col(2) = fixed.col(2);
  } else {
    out.rotation = fixed;
    out.translation += q * fixed.col(2);
  }
}

inline const Transform& parentPose(const Data& data, int i) {
  static const Transform kBase = Transform::identity();
  return i == 0 ? kBase : data.joint_pose[i - 1];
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
