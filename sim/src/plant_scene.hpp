#pragma once
// Private to sim/: the contact scene of the MuJoCo plant (a table or a wall near the end
// effector). MuJoCo 2.2 has no model-editing API, so the scene is compiled from a small
// wrapper MJCF, held in memory, that <include>s the robot's file and adds one static box.
#include <mujoco/mujoco.h>

#include <string>

#include "crisp/model/types.hpp"

namespace crisp::sim::detail {

inline constexpr const char* kSceneGeomName = "crisp_scene";

struct SceneBox {
  Vector3d center = Vector3d::Zero();        // world
  Matrix3d rotation = Matrix3d::Identity();  // box axes in world
  Vector3d half_size = Vector3d::Zero();     // along the box axes (m)
};

// scene "table": a horizontal slab whose top is `distance` below the end-effector point;
// "wall": a vertical slab `distance` beyond it, facing the base. Placed from the
// end-effector and base positions at home and the up direction (opposite gravity).
// Throws std::invalid_argument for another scene name.
SceneBox sceneBox(const std::string& scene, const Vector3d& end_effector, const Vector3d& base,
                  const Vector3d& up, double distance);

// The robot's MJCF compiled with the box added to its world body (contype 0,
// conaffinity 1: it touches the arm's geoms, not other static geoms). Throws
// std::runtime_error naming the robot file.
mjModel* loadWithScene(const std::string& mjcf_path, const SceneBox& box);

}  // namespace crisp::sim::detail
