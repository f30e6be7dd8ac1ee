#include "crisp/sim/plant_geometry.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>

namespace crisp::sim {
namespace {

const char* geomTypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // height fields and the rest: not drawn
  }
}

Vector3d vector3(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }
Eigen::Quaterniond quaternion(const mjtNum* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

}  // namespace

PlantGeometry plantGeometry(const MujocoPlant& plant, const Model& model) {
  const mjModel* m = plant.mjModel();
  PlantGeometry g;
  g.base_in_world = plant.baseInWorld();
  const std::vector<std::string>& fingers = plant.options().gripper_joints;
  g.bodies.resize(static_cast<std::size_t>(m->nbody));
  for (int b = 0; b < m->nbody; ++b) {
    VisualBody& body = g.bodies[b];
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    body.name = name != nullptr ? name : "";
    body.parent = b == 0 ? -1 : m->body_parentid[b];
    body.position = vector3(m->body_pos + 3 * b);
    body.rotation = quaternion(m->body_quat + 4 * b);
    for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      const int type = m->jnt_type[j];
      if (type == mjJNT_FREE) {
        body.object = true;
        continue;
      }
      if (type != mjJNT_HINGE && type != mjJNT_SLIDE) continue;  // ball joints: not drawn moving
      VisualJoint joint;
      joint.slide = type == mjJNT_SLIDE;
      joint.axis = vector3(m->jnt_axis + 3 * j);
      joint.position = vector3(m->jnt_pos + 3 * j);
      const char* joint_name = mj_id2name(m, mjOBJ_JOINT, j);
      const std::string jn = joint_name != nullptr ? joint_name : "";
      for (int i = 0; i < model.dof(); ++i)
        if (model.joints[i].name == jn) joint.arm_joint = i;
      joint.finger = std::find(fingers.begin(), fingers.end(), jn) != fingers.end();
      body.joints.push_back(joint);
    }
  }
  for (int k = 0; k < m->ngeom; ++k) {
    const char* type = geomTypeName(m->geom_type[k]);
    if (type == nullptr || m->geom_group[k] >= 3 || m->geom_rgba[4 * k + 3] <= 0.0f) continue;
    VisualGeom geom;
    const char* name = mj_id2name(m, mjOBJ_GEOM, k);
    geom.name = name != nullptr ? name : "";
    geom.body = m->geom_bodyid[k];
    geom.type = type;
    geom.size = vector3(m->geom_size + 3 * k);
    geom.position = vector3(m->geom_pos + 3 * k);
    geom.rotation = quaternion(m->geom_quat + 4 * k);
    for (int c = 0; c < 4; ++c) geom.rgba[c] = m->geom_rgba[4 * k + c];
    if (m->geom_type[k] == mjGEOM_MESH && m->geom_dataid[k] >= 0) {
      const int mesh = m->geom_dataid[k];
      const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
      geom.vertices.assign(v, v + 3 * m->mesh_vertnum[mesh]);
      const int* f = m->mesh_face + 3 * m->mesh_faceadr[mesh];
      geom.faces.assign(f, f + 3 * m->mesh_facenum[mesh]);
    }
    g.geoms.push_back(std::move(geom));
  }
  return g;
}

}  // namespace crisp::sim
