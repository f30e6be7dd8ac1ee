#pragma once
// What the plant's robot and scene look like, for a viewer that draws them (crisp run
// --view): MuJoCo's bodies as a tree (each placed in its parent at the joints' zero, with
// the joints that move it) and their geoms (primitives, and meshes as vertices and faces),
// as MuJoCo compiled them from the robot's MJCF and the scene. A viewer poses the tree from
// the loop's joint positions, the gripper's opening and the object's pose.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "crisp/model/types.hpp"
#include "crisp/sim/mujoco_plant.hpp"

namespace crisp::sim {

struct VisualJoint {
  bool slide = false;                 // else a hinge
  Vector3d axis = Vector3d::UnitZ();  // in the body frame
  Vector3d position = Vector3d::Zero();
  int arm_joint = -1;   // crisp's joint index whose q moves it; -1: none
  bool finger = false;  // a gripper's finger: half the gripper's opening
};

struct VisualBody {
  std::string name;
  int parent = -1;                       // index into PlantGeometry::bodies; -1: the world
  Vector3d position = Vector3d::Zero();  // in the parent at the joints' zero
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::vector<VisualJoint> joints;
  bool object = false;  // the scene's free object: placed by the object's pose (base frame)
};

struct VisualGeom {
  std::string name;
  int body = 0;
  std::string type;                      // plane, sphere, capsule, ellipsoid, cylinder, box, mesh
  Vector3d size = Vector3d::Zero();      // MuJoCo's geom_size: half extents, radius, half length
  Vector3d position = Vector3d::Zero();  // in the body
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  std::array<float, 4> rgba = {0.7f, 0.7f, 0.7f, 1.0f};
  std::vector<float> vertices;  // mesh: x y z per vertex, in the geom's frame
  std::vector<int> faces;       // mesh: three vertex indices per triangle
};

struct PlantGeometry {
  Transform base_in_world;
  std::vector<VisualBody> bodies;  // bodies[0]: the world
  std::vector<VisualGeom> geoms;
};

// The plant's model as compiled (scene included). Geoms of MuJoCo's groups 3 and above
// (hidden by MuJoCo's own viewer) and fully transparent ones are left out.
PlantGeometry plantGeometry(const MujocoPlant& plant, const Model& model);

}  // namespace crisp::sim
