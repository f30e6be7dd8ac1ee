#pragma once
// Rigid-body algorithms over (Model, Data). Free functions named after what they
// compute; results land in Data and are returned by reference. None allocates.
//
// Inputs are joint vectors of length model.dof(). Spatial vectors are ordered
// (linear, angular).
#include <Eigen/Core>

#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"

namespace crisp {

using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;

enum class ReferenceFrame {
  kWorld,              // spatial twist of the frame, base axes, about the base origin
  kLocal,              // twist of the frame origin, in the frame's own axes
  kLocalWorldAligned,  // twist of the frame origin, in base axes
};

// Fills data.joint_pose for every joint.
void forwardKinematics(const Model& model, Data& data, ConstVectorRef q);
// Pose of a frame in the base frame; uses data.joint_pose (call forwardKinematics first).
Transform framePose(const Model& model, const Data& data, int frame);
// Runs forward kinematics and returns the pose of one frame.
const Transform& framePose(const Model& model, Data& data, ConstVectorRef q, int frame);

// 6 x n Jacobian of a frame, written to data.jacobian.
const Matrix6X& frameJacobian(const Model& model, Data& data, ConstVectorRef q, int frame,
                              ReferenceFrame reference);

// Inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q) - sum_i J_i^T f_ext,i.
// external_wrenches (optional, n entries): wrench (force, torque) acting on body i,
// in joint i's frame about its origin.
const VectorX& rnea(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                    ConstVectorRef qdd, const Vector6* external_wrenches = nullptr);
// g(q): the torque that holds the arm still against gravity.
const VectorX& gravity(const Model& model, Data& data, ConstVectorRef q);
// C(q, qd) qd: Coriolis and centrifugal torques.
const VectorX& coriolis(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd);
// C(q, qd) with C qd = coriolis() and dM/dt - 2 C skew-symmetric.
const MatrixX& coriolisMatrix(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd);
// Joint-space mass matrix M(q), full and symmetric, written to data.mass_matrix.
const MatrixX& crba(const Model& model, Data& data, ConstVectorRef q);
// qdd = M^-1 (tau - C qd - g), written to data.tau.
const VectorX& forwardDynamics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                               ConstVectorRef tau);

}  // namespace crisp
