#pragma once
// Workspace for the algorithms: every buffer sized at creation for kMaxDof, so
// calling an algorithm never allocates. One Data per thread.
#include <array>

#include "crisp/model/model.hpp"

namespace crisp {

// Spatial vectors are ordered (linear, angular) as in Pinocchio. Each algorithm
// documents which frame its scratch uses: the recursive Newton-Euler passes work in
// each joint's own frame, the others in the base frame about the base origin.
struct Data {
  explicit Data(const Model& model);

  // Forward kinematics: pose of each joint frame in the base frame.
  std::array<Transform, kMaxDof> joint_pose;
  // Pose of each joint frame in its parent joint's frame at the current q.
  std::array<Transform, kMaxDof> joint_placement;
  // Per-joint scratch of the dynamics passes.
  std::array<Vector6, kMaxDof> motion_subspace;  // S_i (world), unit twist of joint i
  std::array<Vector6, kMaxDof> velocity;         // v_i
  std::array<Vector6, kMaxDof> acceleration;     // a_i
  std::array<Vector6, kMaxDof> force;            // f_i, then composite
  std::array<Vector6, kMaxDof> subspace_rate;    // dS_i/dt = v_i x S_i
  // World-frame inertia of each body about the base origin: mass, first moment
  // (mass * com), rotational inertia about the origin.
  std::array<double, kMaxDof> mass;
  std::array<Vector3d, kMaxDof> first_moment;
  std::array<Matrix3d, kMaxDof> rotational_inertia;
  // Composite inertias (body plus everything after it in the chain).
  std::array<double, kMaxDof> composite_mass;
  std::array<Vector3d, kMaxDof> composite_first_moment;
  std::array<Matrix3d, kMaxDof> composite_rotational_inertia;
  std::array<Matrix6, kMaxDof> composite_coriolis;  // Coriolis-matrix scratch

  // Results.
  VectorX tau;          // rnea, gravity, coriolis
  MatrixX mass_matrix;  // crba (full, symmetric)
  MatrixX coriolis_matrix;
  Matrix6X jacobian;
  Transform frame_pose;
};

}  // namespace crisp
