#pragma once
// The recursive Newton-Euler pass (private header), shared by rnea() and coriolis().
// It runs in each joint's own frame, where body inertias are constant and the motion
// subspace is the z axis, so no inertia is ever rotated.
#include <cmath>

#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp::detail {

// Twist (lin, ang) at the parent origin in parent axes -> at the child origin, child axes.
inline void twistToChild(const Transform& x, const Vector3d& lin, const Vector3d& ang,
                         Vector3d& child_lin, Vector3d& child_ang) {
  child_ang.noalias() = x.rotation.transpose() * ang;
  child_lin.noalias() = x.rotation.transpose() * (lin + ang.cross(x.translation));
}

// Momentum of a body (mass, com, inertia about com; local frame) moving with (v, w),
// about the frame origin.
inline void momentum(const BodyInertia& body, const Vector3d& v, const Vector3d& w,
                     Vector3d& linear, Vector3d& angular) {
  linear = body.mass * (v + w.cross(body.com));
  angular.noalias() = body.inertia_com * w;
  angular += body.com.cross(linear);
}

// qdd may be null (zero acceleration). with_gravity false drops g(q).
inline void rneaPass(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                     const double* qdd, bool with_gravity, const Vector6* external_wrenches) {
  const int n = model.dof();
  Vector3d v_lin = Vector3d::Zero(), v_ang = Vector3d::Zero();
  // A base accelerating upward at g is equivalent to gravity acting on every body.
  Vector3d a_lin = with_gravity ? Vector3d(-model.gravity) : Vector3d::Zero();
  Vector3d a_ang = Vector3d::Zero();
  jointPlacements(model, data, q, n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = model.joints[i];
    const Transform& x = data.joint_placement[i];
    Vector3d vl, va, al, aa;
    twistToChild(x, v_lin, v_ang, vl, va);
    twistToChild(x, a_lin, a_ang, al, aa);
    const double rate = qd[i];
    const double accel = qdd != nullptr ? qdd[i] : 0.0;
    if (joint.type == JointType::kRevolute) {
      // a += v_i x (e_z qd) + e_z qdd, using v_i after adding the joint rate (same result).
      al += Vector3d(vl.y() * rate, -vl.x() * rate, 0.0);
      aa += Vector3d(va.y() * rate, -va.x() * rate, accel);
      va.z() += rate;
    } else {
      al += Vector3d(va.y() * rate, -va.x() * rate, accel);
      vl.z() += rate;
    }
    // f = I a + v x* (I v)
    Vector3d h_lin, h_ang, f_lin, f_ang;
    momentum(joint.body, vl, va, h_lin, h_ang);
    momentum(joint.body, al, aa, f_lin, f_ang);
    f_lin += va.cross(h_lin);
    f_ang += va.cross(h_ang) + vl.cross(h_lin);
    if (external_wrenches != nullptr) {
      f_lin -= external_wrenches[i].head<3>();
      f_ang -= external_wrenches[i].tail<3>();
    }
    data.force[i].head<3>() = f_lin;
    data.force[i].tail<3>() = f_ang;
    v_lin = vl;
    v_ang = va;
    a_lin = al;
    a_ang = aa;
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vector6& f = data.force[i];
    data.tau[i] = model.joints[i].type == JointType::kRevolute ? f[5] : f[2];
    if (i > 0) {
      // Force at the child origin in child axes -> parent origin, parent axes.
      const Transform& x = data.joint_placement[i];
      const Vector3d lin = x.rotation * f.head<3>();
      data.force[i - 1].head<3>() += lin;
      data.force[i - 1].tail<3>() += x.rotation * f.tail<3>() + x.translation.cross(lin);
    }
  }
}

}  // namespace crisp::detail
