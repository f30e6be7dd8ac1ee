#pragma once
// Private to sim/: ties a compiled MuJoCo model to a crisp Model. Joints are mapped
// by name, crisp's base frame is located in MuJoCo's world, masses, inertias and
// kinematics are checked to agree, and MuJoCo's inertias can then be replaced by
// crisp's diagonalised in double precision (MuJoCo's own diagonalisation of a full
// tensor stops early, ~3e-8 in M). Used by MujocoReference and MujocoPlant.
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "crisp/model/model.hpp"

namespace crisp::sim::detail {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

inline Matrix3d toMatrix(const mjtNum* row_major) { return Eigen::Map<const RowMajor3>(row_major); }
inline Vector3d toVector(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }

struct MujocoAlignment {
  std::vector<int> qpos_adr;  // per crisp joint
  std::vector<int> dof_adr;   // per crisp joint
  std::vector<int> body;      // MuJoCo body moved by each crisp joint
  std::vector<int> joint;     // MuJoCo joint id of each crisp joint
  // MuJoCo body frame in crisp's joint frame (constant: checked rigid).
  std::vector<Transform> body_in_joint;
  Transform base_in_world;  // crisp's base frame in MuJoCo's world
};

// Maps and checks; sets m->opt.gravity to crisp's gravity (base frame) in world axes.
// `source` names the file in messages. Throws std::runtime_error "MJCF 'source': ...".
// Leaves d at q = 0 (kinematics only).
MujocoAlignment alignWithModel(mjModel* m, mjData* d, const Model& model,
                               const std::string& source);

// Writes one inertia per crisp joint (joint frame, about the CoM, as in BodyInertia)
// into the body that joint moves, in principal axes computed in double precision;
// jointless bodies welded to it lose their mass (it is part of crisp's body).
// Subtree masses are updated.
void setBodyInertias(mjModel* m, const MujocoAlignment& alignment,
                     const std::vector<BodyInertia>& bodies);

// World pose of a MuJoCo body's frame (after mj_kinematics).
inline Transform bodyWorldPose(const mjData* d, int body) {
  return {toMatrix(d->xmat + 9 * body), toVector(d->xpos + 3 * body)};
}

}  // namespace crisp::sim::detail
