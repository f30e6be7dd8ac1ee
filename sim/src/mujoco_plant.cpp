#include "crisp/sim/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "crisp/loop/seqlock.hpp"
#include "mujoco_alignment.hpp"
#include "plant_scene.hpp"

namespace crisp::sim {
namespace {

constexpr double kSceneClearance = 0.01;  // m: the arm at home must clear the scene by this
constexpr double kHeldArmature = 1e6;     // kg (kg m^2): locked joints without a gripper

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory;
// the plant detects warnings through mjData's counters and reports them as errors.
void warnOnStderr(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

// A per-joint parameter vector: empty means zero; otherwise exactly dof entries.
VectorX perJoint(const VectorX& given, int dof, const char* name) {
  if (given.size() == 0) return VectorX::Zero(dof);
  if (given.size() != dof) {
    throw std::invalid_argument(std::string("plant option true_friction.") + name + ": " +
                                std::to_string(given.size()) + " values, expected " +
                                std::to_string(dof) + " (one per joint) or none");
  }
  for (int i = 0; i < dof; ++i) {
    if (!std::isfinite(given[i])) {
      throw std::invalid_argument(std::string("plant option true_friction.") + name + ": value " +
                                  std::to_string(i + 1) + " is not finite");
    }
  }
  return given;
}

void requireNonNegative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("plant option ") + name + ": " + std::to_string(value) +
                                " must be finite and >= 0");
  }
}

std::string geomName(const mjModel* m, int geom) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, geom);
  if (name != nullptr) return name;
  std::string unnamed = "geom #";
  unnamed += std::to_string(geom);
  return unnamed;
}

std::string actuatorName(const mjModel* m, int actuator) {
  const char* name = mj_id2name(m, mjOBJ_ACTUATOR, actuator);
  if (name != nullptr) return name;
  std::string unnamed = "#";
  unnamed += std::to_string(actuator);
  return unnamed;
}

// One actuator of the gripper: ctrl = -force / per_finger_gain closes every finger it
// drives with `force` (N); it can give closing forces in [lowest, highest].
struct GripperActuator {
  int id = -1;
  double per_finger_gain = 0.0;  // generalized force on each of its fingers per unit ctrl
  double lowest = -std::numeric_limits<double>::infinity();
  double highest = std::numeric_limits<double>::infinity();
};

// The actuators that drive the gripper's finger joints, each a motor (fixed gain, no bias,
// no activation dynamics) on one finger joint or on a fixed tendon over finger joints with
// the same gear x coefficient for each; every finger driven by exactly one of them.
std::vector<GripperActuator> gripperActuators(const mjModel* m, const std::vector<int>& fingers,
                                              const std::string& source) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("MJCF '" + source + "': plant option gripper_joints: " + why);
  };
  const auto is_finger = [&](int joint) {
    return std::find(fingers.begin(), fingers.end(), joint) != fingers.end();
  };
  std::vector<int> driven_by(fingers.size(), -1);
  std::vector<GripperActuator> actuators;
  for (int a = 0; a < m->nu; ++a) {
    const int target = m->actuator_trnid[2 * a];
    const double gear = m->actuator_gear[6 * a];
    std::vector<std::pair<int, double>> moments;  // finger joint, generalized force per force
    bool other = false;
    if (m->actuator_trntype[a] == mjTRN_JOINT) {
      if (is_finger(target)) moments.push_back({target, gear});
    } else if (m->actuator_trntype[a] == mjTRN_TENDON) {
      for (int w = m->tendon_adr[target]; w < m->tendon_adr[target] + m->tendon_num[target]; ++w) {
        if (m->wrap_type[w] == mjWRAP_JOINT && is_finger(m->wrap_objid[w])) {
          moments.push_back({m->wrap_objid[w], gear * m->wrap_prm[w]});
        } else {
          other = true;
        }
      }
    }
    if (moments.empty()) continue;
    const std::string name = "actuator '" + actuatorName(m, a) + "'";
    if (other)
      fail(name + " drives the fingers and something else (a fixed tendon over them only)");
    if (m->actuator_dyntype[a] != mjDYN_NONE || m->actuator_gaintype[a] != mjGAIN_FIXED ||
        m->actuator_biastype[a] != mjBIAS_NONE)
      fail(name + " must be a motor (force = gain x ctrl: no dynamics, no bias)");
    const double moment = moments.front().second;
    for (const auto& [joint, value] : moments)
      if (std::abs(value - moment) > 1e-12 * std::abs(moment))
        fail(name + " must drive every finger it moves with the same gear");
    const double gain = m->actuator_gainprm[mjNGAIN * a] * moment;
    if (!(std::abs(gain) > 0.0)) fail(name + " has no gain (gear, coefficient or gainprm 0)");
    GripperActuator g;
    g.id = a;
    g.per_finger_gain = gain;
    // The actuator's force range and ctrl range as per-finger closing forces.
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    const double force_gain = m->actuator_gainprm[mjNGAIN * a];
    if (m->actuator_ctrllimited[a]) {
      lo = force_gain * m->actuator_ctrlrange[2 * a];
      hi = force_gain * m->actuator_ctrlrange[2 * a + 1];
      if (lo > hi) std::swap(lo, hi);
    }
    if (m->actuator_forcelimited[a]) {
      lo = std::max(lo, m->actuator_forcerange[2 * a]);
      hi = std::min(hi, m->actuator_forcerange[2 * a + 1]);
    }
    // Closing force on a finger = -moment x actuator force.
    g.lowest = std::min(-moment * lo, -moment * hi);
    g.highest = std::max(-moment * lo, -moment * hi);
    for (const auto& [joint, value] : moments) {
      const size_t k = std::find(fingers.begin(), fingers.end(), joint) - fingers.begin();
      if (driven_by[k] >= 0)
        fail("finger joint '" + std::string(mj_id2name(m, mjOBJ_JOINT, joint)) +
             "' is driven by two actuators ('" + actuatorName(m, driven_by[k]) + "', '" +
             actuatorName(m, a) + "')");
      driven_by[k] = a;
    }
    actuators.push_back(g);
  }
  for (size_t k = 0; k < fingers.size(); ++k)
    if (driven_by[k] < 0)
      fail("no actuator drives finger joint '" +
           std::string(mj_id2name(m, mjOBJ_JOINT, fingers[k])) +
           "' (a <motor> on it or on a fixed tendon over the fingers)");
  return actuators;
}

}  // namespace

struct MujocoPlant::Impl {
  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }

  bool onArm(int body) const { return map.onArm(body); }
  Vector3d endEffectorWorld() const {
    return detail::bodyWorldPose(d, ee_body).apply(ee_in_body.translation);
  }

  // g(q) of the nominal arm (without the payload) from the position stage already in d:
  // joint i holds -axis_i . ((c_i - anchor_i) x M_i g) (revolute) or -axis_i . M_i g
  // (prismatic), with M_i and c_i the mass and centre of mass of all that joint i moves.
  void firmwareGravity() {
    const Vector3d g = detail::toVector(m->opt.gravity);
    const Vector3d payload =
        detail::bodyWorldPose(d, ee_body).apply(ee_in_body.apply(options.payload_com));
    for (int i = 0; i < dof; ++i) {
      const int b = map.body[i];
      double mass = m->body_subtreemass[b];
      Vector3d first_moment = mass * detail::toVector(d->subtree_com + 3 * b);
      if (carries_payload[i]) {
        mass -= options.payload_mass;
        first_moment -= options.payload_mass * payload;
      }
      const int joint = map.joint[i];
      const Vector3d axis = detail::toVector(d->xaxis + 3 * joint);
      if (m->jnt_type[joint] == mjJNT_HINGE) {
        const Vector3d anchor = detail::toVector(d->xanchor + 3 * joint);
        tau_firmware[i] = -axis.dot((first_moment - mass * anchor).cross(g));
      } else {
        tau_firmware[i] = -axis.dot(mass * g);
      }
    }
  }

  void friction() {
    for (int i = 0; i < dof; ++i)
      tau_friction[i] = true_friction.joint(i).torque(d->qvel[map.dof_adr[i]]);
  }

  // The external wrench as a Cartesian force and torque at the end-effector body's CoM
  // (MuJoCo's xfrc_applied convention), after the position stage.
  void applyExternalWrench() {
    mjtNum* xfrc = d->xfrc_applied + 6 * ee_body;
    const Matrix3d& r = map.base_in_world.rotation;
    const Vector3d force = r * external_wrench.head<3>();
    const Vector3d arm = endEffectorWorld() - detail::toVector(d->xipos + 3 * ee_body);
    const Vector3d torque = r * external_wrench.tail<3>() + arm.cross(force);
    for (int k = 0; k < 3; ++k) {
      xfrc[k] = force[k];
      xfrc[3 + k] = torque[k];
    }
  }

  // One physics step: position and velocity stages, then the joint forces of this state.
  void physicsStep() {
    mj_step1(m, d);
    if (options.firmware_gravity_compensation) firmwareGravity();
    if (use_friction) friction();
    for (int i = 0; i < dof; ++i) {
      d->qfrc_applied[map.dof_adr[i]] = tau_cmd[i] + tau_firmware[i] - tau_friction[i];
    }
    applyExternalWrench();
    mj_step2(m, d);
  }

  // J^T of a world force and torque acting on `body` at `point` (world), added to tau.
  void addJointTorque(int body, const mjtNum* point, const Vector3d& force,
                      const Vector3d& torque) {
    const int nv = m->nv;
    mj_jac(m, d, jacp.data(), jacr.data(), point, body);
    for (int i = 0; i < dof; ++i) {
      const int v = map.dof_adr[i];
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += jacp[k * nv + v] * force[k] + jacr[k * nv + v] * torque[k];
      tau_external[i] += sum;
    }
  }

  // tau_external and the F/T wrench from the contacts of the last forward pass (its
  // kinematics are still in d) and the external wrench.
  void contactOutputs() {
    tau_external.setZero(dof);
    Vector3d force_sum = Vector3d::Zero();
    Vector3d torque_sum = Vector3d::Zero();  // about the end-effector origin, world axes
    const Vector3d ee = endEffectorWorld();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& contact = d->contact[c];
      const int b1 = m->geom_bodyid[contact.geom1];
      const int b2 = m->geom_bodyid[contact.geom2];
      if (onArm(b1) == onArm(b2)) continue;  // between scene objects, or inside the arm
      mjtNum local[6];
      mj_contactForce(m, d, c, local);
      // Contact frame rows: normal (from geom1 to geom2), then the tangents. The force
      // acts on geom2 as given and on geom1 opposite.
      Vector3d force = Vector3d::Zero();
      Vector3d torque = Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const Vector3d axis = detail::toVector(contact.frame + 3 * k);
        force += local[k] * axis;
        torque += local[3 + k] * axis;
      }
      const bool arm_is_first = onArm(b1);
      if (arm_is_first) {
        force = -force;
        torque = -torque;
      }
      const int body = arm_is_first ? b1 : b2;
      addJointTorque(body, contact.pos, force, torque);
      if (map.owner[body] == ee_joint) {  // the end effector's body, its hand and fingers
        force_sum += force;
        torque_sum += torque + (detail::toVector(contact.pos) - ee).cross(force);
      }
    }
    const Matrix3d& r = map.base_in_world.rotation;
    if (external_wrench.squaredNorm() > 0.0) {
      const mjtNum point[3] = {ee.x(), ee.y(), ee.z()};
      addJointTorque(ee_body, point, r * external_wrench.head<3>(), r * external_wrench.tail<3>());
    }
    wrench.head<3>() = r.transpose() * force_sum + external_wrench.head<3>();
    wrench.tail<3>() = r.transpose() * torque_sum + external_wrench.tail<3>();
  }

  // Every body at rest (the arm at q, or moving at qd), the rest of the state kept.
  void setRest(const VectorX& q, const VectorX* qd) {
    for (int v = 0; v < m->nv; ++v) {
      d->qvel[v] = 0.0;
      d->qacc_warmstart[v] = 0.0;
      d->qfrc_applied[v] = 0.0;
    }
    for (int i = 0; i < m->na; ++i) d->act[i] = 0.0;
    for (int i = 0; i < dof; ++i) {
      d->qpos[map.qpos_adr[i]] = q[i];
      if (qd != nullptr) d->qvel[map.dof_adr[i]] = (*qd)[i];
    }
    // The outputs at this state under zero command (the firmware's gravity applied).
    tau_cmd.setZero(dof);
    tau_firmware.setZero(dof);
    tau_friction.setZero(dof);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    if (options.firmware_gravity_compensation) firmwareGravity();
    for (int i = 0; i < dof; ++i) d->qfrc_applied[map.dof_adr[i]] = tau_firmware[i];
    applyExternalWrench();
    mj_forward(m, d);
    contactOutputs();
  }

  double noise(double std) { return std > 0.0 ? std * normal(rng) : 0.0; }

  VectorX armConfiguration() const {
    VectorX q(dof);
    for (int i = 0; i < dof; ++i) q[i] = d->qpos[map.qpos_adr[i]];
    return q;
  }

  // The fingers at an even share of `opening`, within their ranges.
  void placeFingers(double opening) {
    const double share = opening / static_cast<double>(finger_joints.size());
    for (int j : finger_joints) {
      double value = share;
      if (m->jnt_limited[j])
        value = std::clamp(value, m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
      d->qpos[m->jnt_qposadr[j]] = value;
    }
  }

  void applyGripperForce() {
    for (const GripperActuator& a : gripper_actuators)
      d->ctrl[a.id] = -gripper_force / a.per_finger_gain;
  }

  Transform cubePose() const {
    const mjtNum* qpos = d->qpos + cube_qpos_adr;
    const Eigen::Quaterniond quat(qpos[3], qpos[4], qpos[5], qpos[6]);
    return map.base_in_world.inverse() *
           Transform{quat.normalized().toRotationMatrix(), Vector3d(qpos[0], qpos[1], qpos[2])};
  }

  std::string path;
  PlantOptions options;
  int dof = 0;
  ::mjModel* m = nullptr;
  ::mjData* d = nullptr;
  detail::MujocoAlignment map;
  int ee_body = 0;
  int ee_joint = 0;                   // the crisp joint that moves the end effector
  Transform ee_in_body;               // end-effector frame in the MuJoCo body frame
  VectorX rotor_inertia;              // per joint (kg m^2), MuJoCo's armature
  std::vector<bool> carries_payload;  // per joint: the end-effector body is downstream
  std::vector<mjtNum> jacp, jacr;     // 3 x nv each

  bool use_friction = false;
  control::FrictionParameters true_friction;    // every vector with dof entries
  VectorX tau_cmd, tau_firmware, tau_friction;  // last applied
  Vector6 external_wrench = Vector6::Zero();    // base frame, about the end-effector origin

  // Outputs of the last physics step.
  VectorX tau_external;
  Vector6 wrench = Vector6::Zero();

  // The gripper: finger joints (MuJoCo ids), their actuators, the closing force commanded
  // (N, after the limits) and the limits.
  std::vector<int> finger_joints;
  std::vector<GripperActuator> gripper_actuators;
  double gripper_force = 0.0;
  double gripper_lowest = 0.0, gripper_highest = 0.0;

  SceneObjects scene;
  int cube_qpos_adr = -1;  // the cube's free joint (7 qpos) and dofs (6 qvel)
  int cube_dof_adr = -1;
  int cube_body = -1;

  // enableContactSnapshots(): set before the loop's thread starts, read on it.
  bool snapshot_contacts = false;
  int snapshot_countdown = 0;
  loop::Seqlock<PlantContacts> contact_snapshots;

  // Every contact but the arm's with itself, with its force on the object or the arm.
  void snapshotContacts() noexcept {
    PlantContacts c;
    c.t = d->time;
    const Transform world_to_base = map.base_in_world.inverse();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& contact = d->contact[i];
      const int b1 = m->geom_bodyid[contact.geom1];
      const int b2 = m->geom_bodyid[contact.geom2];
      if (onArm(b1) && onArm(b2)) continue;
      if (c.count == PlantContacts::kMax) {
        ++c.left_out;
        continue;
      }
      mjtNum local[6];
      mj_contactForce(m, d, i, local);
      Vector3d force = Vector3d::Zero();  // on geom2 (the contact frame's normal points to it)
      for (int k = 0; k < 3; ++k) force += local[k] * detail::toVector(contact.frame + 3 * k);
      const bool on_first = b1 == cube_body || (b2 != cube_body && onArm(b1) && !onArm(b2));
      if (on_first) force = -force;
      PlantContact& out = c.contacts[c.count++];
      const Vector3d p = world_to_base.apply(detail::toVector(contact.pos));
      const Vector3d f = world_to_base.rotation * force;
      for (int k = 0; k < 3; ++k) {
        out.position[k] = p[k];
        out.force[k] = f[k];
      }
      out.body = on_first ? b1 : b2;
      out.other = on_first ? b2 : b1;
    }
    contact_snapshots.store(c);
  }

  std::mt19937 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  const char* error = "";
};

MujocoPlant::MujocoPlant(const std::string& mjcf_path, const Model& model,
                         const PlantOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = mjcf_path;
  s.options = options;
  s.dof = model.dof();
  const int dof = s.dof;

  if (!(options.period > 0.0) || !std::isfinite(options.period)) {
    throw std::invalid_argument("plant option period: " + std::to_string(options.period) +
                                " s must be > 0");
  }
  if (options.substeps < 1) {
    throw std::invalid_argument("plant option substeps: " + std::to_string(options.substeps) +
                                " must be >= 1");
  }
  requireNonNegative(options.payload_mass, "payload_mass");
  requireNonNegative(options.noise_q, "noise_q");
  requireNonNegative(options.noise_qd, "noise_qd");
  requireNonNegative(options.noise_tau, "noise_tau");
  requireNonNegative(options.scene_distance, "scene_distance");
  if (!options.payload_com.allFinite()) {
    throw std::invalid_argument("plant option payload_com: must be finite");
  }
  if (options.scene != "none" && options.scene != "floor" && options.scene != "table" &&
      options.scene != "table-cube" && options.scene != "wall") {
    throw std::invalid_argument("plant option scene: '" + options.scene +
                                "' is not one of none, floor, table, table-cube, wall");
  }
  if (options.home.size() != 0 && options.home.size() != dof) {
    throw std::invalid_argument("plant option home: " + std::to_string(options.home.size()) +
                                " values, expected " + std::to_string(dof) + " or none");
  }
  if (model.end_effector < 0 || model.frames[model.end_effector].joint < 0) {
    throw std::invalid_argument("MujocoPlant: the model (" + model.source +
                                ") has no end-effector frame on a moving body");
  }
  for (const control::FrictionParameterKey& parameter : control::kFrictionParameterKeys) {
    s.true_friction.*parameter.all =
        perJoint(options.true_friction.*parameter.all, dof, parameter.key);
  }
  s.use_friction = options.friction;
  if (options.rotor_inertia.size() != 0 && options.rotor_inertia.size() != dof) {
    throw std::invalid_argument(
        "plant option rotor_inertia: " + std::to_string(options.rotor_inertia.size()) +
        " values, expected " + std::to_string(dof) + " or none");
  }
  s.rotor_inertia =
      options.rotor_inertia.size() == dof ? options.rotor_inertia : VectorX::Zero(dof);
  for (int i = 0; i < dof; ++i) requireNonNegative(s.rotor_inertia[i], "rotor_inertia");
  s.tau_cmd.setZero(dof);
  s.tau_firmware.setZero(dof);
  s.tau_friction.setZero(dof);
  s.tau_external.setZero(dof);
  s.rng.seed(options.seed);
  const VectorX home = options.home.size() == dof ? options.home : VectorX::Zero(dof);
  if (!home.allFinite()) throw std::invalid_argument("plant option home: must be finite");
  if (mju_user_warning == nullptr) mju_user_warning = warnOnStderr;

  char error[1024] = "";
  s.m = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  if (s.m == nullptr) {
    throw std::runtime_error("MuJoCo cannot load MJCF '" + mjcf_path + "': " + error);
  }
  s.d = mj_makeData(s.m);
  s.map = detail::alignWithModel(s.m, s.d, model, mjcf_path);
  const Frame& ee_frame = model.frames[model.end_effector];
  const int ee_joint = ee_frame.joint;
  s.ee_joint = ee_joint;
  s.ee_in_body = s.map.body_in_joint[ee_joint].inverse() * ee_frame.placement;
  s.ee_body = s.map.body[ee_joint];

  const bool table = options.scene == "table" || options.scene == "table-cube";
  if (table || options.scene == "wall") {
    // Place the scene from the end effector at home, then compile the robot with it.
    for (int i = 0; i < dof; ++i) s.d->qpos[s.map.qpos_adr[i]] = home[i];
    mj_kinematics(s.m, s.d);
    const Vector3d up = -detail::toVector(s.m->opt.gravity).normalized();
    const Transform ee_world = detail::bodyWorldPose(s.d, s.ee_body) * s.ee_in_body;
    const detail::SceneBox box =
        detail::sceneBox(options.scene, ee_world.translation, s.map.base_in_world.translation, up,
                         options.scene_distance);
    const bool cube = options.scene == "table-cube";
    const detail::SceneCube scene_cube =
        cube ? detail::sceneCube(box, ee_world, up, options.seed) : detail::SceneCube{};
    mj_deleteData(s.d);
    mj_deleteModel(s.m);
    s.d = nullptr;
    s.m = detail::loadWithScene(mjcf_path, box, cube ? &scene_cube : nullptr);
    s.d = mj_makeData(s.m);
    s.map = detail::alignWithModel(s.m, s.d, model, mjcf_path);
    const Transform world_to_base = s.map.base_in_world.inverse();
    if (table) {
      s.scene.has_table = true;
      s.scene.table_top_center = world_to_base.apply(box.center + box.half_size.z() * up);
      s.scene.table_top_height = s.scene.table_top_center.z();
    }
    if (cube) {
      s.scene.has_cube = true;
      s.scene.cube_initial = world_to_base * Transform{scene_cube.rotation, scene_cube.center};
      s.scene.cube_edge = scene_cube.edge;
      s.scene.cube_mass = scene_cube.mass;
      s.scene.cube_friction = scene_cube.friction;
      const int joint = mj_name2id(s.m, mjOBJ_JOINT, detail::kCubeJointName);
      s.cube_qpos_adr = s.m->jnt_qposadr[joint];
      s.cube_dof_adr = s.m->jnt_dofadr[joint];
      s.cube_body = s.m->jnt_bodyid[joint];
    }
  }
  ::mjModel* m = s.m;

  // The gripper: finger joints of the MJCF that the crisp model holds (locked joints), and
  // the actuators that drive them.
  for (const std::string& name : options.gripper_joints) {
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) {
      throw std::runtime_error("MJCF '" + mjcf_path + "': plant option gripper_joints: no joint '" +
                               name + "'");
    }
    const auto& locked = s.map.locked_joint;
    if (std::find(locked.begin(), locked.end(), joint) == locked.end()) {
      throw std::runtime_error("MJCF '" + mjcf_path + "': plant option gripper_joints: '" + name +
                               "' is not a joint the crisp model (" + model.source +
                               ") holds locked behind the arm (a finger)");
    }
    if (m->jnt_type[joint] != mjJNT_SLIDE && m->jnt_type[joint] != mjJNT_HINGE) {
      throw std::runtime_error("MJCF '" + mjcf_path + "': plant option gripper_joints: '" + name +
                               "' must be a slide or hinge joint");
    }
    if (std::find(s.finger_joints.begin(), s.finger_joints.end(), joint) != s.finger_joints.end()) {
      throw std::invalid_argument("plant option gripper_joints: '" + name + "' is given twice");
    }
    s.finger_joints.push_back(joint);
  }
  if (!s.finger_joints.empty()) {
    s.gripper_actuators = gripperActuators(m, s.finger_joints, mjcf_path);
    s.gripper_lowest = -std::numeric_limits<double>::infinity();
    s.gripper_highest = std::numeric_limits<double>::infinity();
    for (const GripperActuator& a : s.gripper_actuators) {
      s.gripper_lowest = std::max(s.gripper_lowest, a.lowest);
      s.gripper_highest = std::min(s.gripper_highest, a.highest);
    }
    if (!(s.gripper_lowest <= 0.0 && s.gripper_highest >= 0.0)) {
      throw std::runtime_error("MJCF '" + mjcf_path +
                               "': plant option gripper_joints: the actuators' ranges have no "
                               "common force (zero included) for every finger");
    }
  }

  // The arm's geoms (its fingers too) touch the world's (floor, scene) and the scene's
  // objects, but never each other; the objects keep their own contact types.
  for (int g = 0; g < m->ngeom; ++g) {
    if (s.onArm(m->geom_bodyid[g]) && (m->geom_contype[g] | m->geom_conaffinity[g]) != 0) {
      m->geom_contype[g] = 1;
      m->geom_conaffinity[g] = 0;
    }
  }

  // Inertias: the model's (checked equal to the MJCF's) in double-precision principal axes.
  // The fingers keep theirs (they move here): the body they hang on gets the model's body
  // without them (at 0, closed).
  std::vector<BodyInertia> bodies = detail::withoutLocked(model, s.map);
  detail::setBodyInertias(m, s.map, bodies, detail::LockedBodies::kKeep);

  if (options.payload_mass > 0.0) {
    // A point mass at payload_com (end-effector frame) merged into the end-effector body.
    BodyInertia& body = bodies[ee_joint];
    const double mp = options.payload_mass;
    const Vector3d p = ee_frame.placement.apply(options.payload_com);  // joint frame
    const double mass = body.mass + mp;
    const Vector3d com = (body.mass * body.com + mp * p) / mass;
    const auto parallel = [](double mass_k, const Vector3d& offset_k) {
      return Matrix3d(mass_k * (offset_k.squaredNorm() * Matrix3d::Identity() -
                                offset_k * offset_k.transpose()));
    };
    body.inertia_com =
        body.inertia_com + parallel(body.mass, body.com - com) + parallel(mp, p - com);
    body.mass = mass;
    body.com = com;
    detail::setBodyInertias(m, s.map, bodies, detail::LockedBodies::kKeep);
  }

  for (int i = 0; i < dof; ++i) m->dof_armature[s.map.dof_adr[i]] = s.rotor_inertia[i];
  // Without a gripper to drive them, the joints the model holds locked (a hand's fingers)
  // stay where they are, as an undriven finger drive (a self-locking spindle) does and as
  // crisp's model assumes: a reflected inertia of kHeldArmature on them makes whatever the
  // arm's motion and the soft coupling and limit constraints push them with move them by
  // nothing measurable (1 N for 1 s: 0.5 um).
  if (s.finger_joints.empty()) {
    for (int joint : s.map.locked_joint) {
      for (int v = 0; v < m->nv; ++v)
        if (m->dof_jntid[v] == joint) m->dof_armature[v] = kHeldArmature;
    }
  }

  s.carries_payload.assign(dof, false);
  for (int i = 0; i < dof; ++i) {
    for (int b = s.ee_body; b > 0; b = m->body_parentid[b]) {
      if (b == s.map.body[i]) s.carries_payload[i] = true;
    }
  }
  // Scene "none": free space, no contact at all (and no collision detection to pay for).
  if (options.scene == "none") m->opt.disableflags |= mjDSBL_CONTACT;
  m->opt.timestep = options.period / options.substeps;
  s.jacp.assign(static_cast<size_t>(3 * m->nv), 0.0);
  s.jacr.assign(static_cast<size_t>(3 * m->nv), 0.0);

  // The arm at home must clear the world's geoms and the scene's objects (the scene's box
  // and cube by kSceneClearance).
  std::vector<std::pair<int, double>> saved_margins;
  for (const char* name : {detail::kSceneGeomName, detail::kCubeGeomName}) {
    const int geom = mj_name2id(m, mjOBJ_GEOM, name);
    if (geom < 0) continue;
    saved_margins.push_back({geom, m->geom_margin[geom]});
    m->geom_margin[geom] = kSceneClearance;
  }
  const int scene_geom = mj_name2id(m, mjOBJ_GEOM, detail::kSceneGeomName);
  mj_resetData(m, s.d);
  for (int i = 0; i < dof; ++i) s.d->qpos[s.map.qpos_adr[i]] = home[i];
  mj_fwdPosition(m, s.d);
  for (const auto& [geom, margin] : saved_margins) m->geom_margin[geom] = margin;
  for (int c = 0; c < s.d->ncon; ++c) {
    const mjContact& contact = s.d->contact[c];
    if (s.onArm(m->geom_bodyid[contact.geom1]) == s.onArm(m->geom_bodyid[contact.geom2])) {
      continue;
    }
    std::ostringstream why;
    why << "MJCF '" << mjcf_path << "': at the home configuration the arm's geom '"
        << geomName(m, contact.geom1) << "' touches '" << geomName(m, contact.geom2) << "'";
    if (scene_geom >= 0) {
      why << " (scene " << options.scene << " " << options.scene_distance
          << " m from the end effector needs " << kSceneClearance << " m clearance; "
          << "change scene_distance or home)";
    }
    throw std::runtime_error(why.str());
  }
  s.setRest(home, nullptr);
}

MujocoPlant::~MujocoPlant() = default;

std::string MujocoPlant::name() const { return "sim"; }
int MujocoPlant::dof() const { return impl_->dof; }
bool MujocoPlant::freeRunning() const { return impl_->options.free_running; }
std::string MujocoPlant::lastError() const { return impl_->error; }
const PlantOptions& MujocoPlant::options() const { return impl_->options; }
mjModel_* MujocoPlant::mjModel() const { return impl_->m; }
mjData_* MujocoPlant::mjData() const { return impl_->d; }
const std::string& MujocoPlant::mjcfPath() const { return impl_->path; }

QposLayout MujocoPlant::qposLayout() const {
  const Impl& s = *impl_;
  QposLayout layout;
  for (int i = 0; i < s.dof; ++i) layout.arm.push_back(s.map.qpos_adr[i]);
  for (int j : s.finger_joints) {
    layout.fingers.push_back(s.m->jnt_qposadr[j]);
    layout.finger_range.push_back(
        s.m->jnt_limited[j]
            ? std::array<double, 2>{s.m->jnt_range[2 * j], s.m->jnt_range[2 * j + 1]}
            : std::array<double, 2>{1.0, -1.0});
  }
  layout.cube = s.cube_qpos_adr;
  layout.base_in_world = s.map.base_in_world;
  return layout;
}

void MujocoPlant::configure(const loop::BackendState& initial) {
  Impl& s = *impl_;
  const int dof = s.dof;
  if (initial.q.size() != 0 && initial.q.size() != dof) {
    throw std::invalid_argument("MujocoPlant::configure: initial q has " +
                                std::to_string(initial.q.size()) + " values, the arm has " +
                                std::to_string(dof) + " joints");
  }
  if (initial.qd.size() != 0 && initial.qd.size() != dof) {
    throw std::invalid_argument("MujocoPlant::configure: initial qd has " +
                                std::to_string(initial.qd.size()) + " values, the arm has " +
                                std::to_string(dof) + " joints");
  }
  if (!initial.q.allFinite() || !initial.qd.allFinite() || !std::isfinite(initial.time)) {
    throw std::invalid_argument("MujocoPlant::configure: the initial state is not finite");
  }
  if (initial.gripper.present && !std::isfinite(initial.gripper.opening)) {
    throw std::invalid_argument(
        "MujocoPlant::configure: the initial gripper opening is not finite");
  }
  VectorX q = s.armConfiguration();
  if (initial.q.size() == dof) q = initial.q;
  if (initial.gripper.present && !s.finger_joints.empty()) s.placeFingers(initial.gripper.opening);
  s.gripper_force = 0.0;
  s.applyGripperForce();
  s.setRest(q, initial.qd.size() == dof ? &initial.qd : nullptr);
  s.d->time = initial.time;
  s.error = "";
}

bool MujocoPlant::hasGripper() const { return !impl_->finger_joints.empty(); }

void MujocoPlant::commandGripper(double force) noexcept {
  Impl& s = *impl_;
  if (s.finger_joints.empty()) return;
  s.gripper_force =
      std::isfinite(force) ? std::clamp(force, s.gripper_lowest, s.gripper_highest) : 0.0;
}

double MujocoPlant::gripperForceLimit() const {
  const Impl& s = *impl_;
  return s.finger_joints.empty() ? 0.0 : std::min(-s.gripper_lowest, s.gripper_highest);
}

void MujocoPlant::setGripperOpening(double opening) {
  Impl& s = *impl_;
  if (s.finger_joints.empty()) throw std::logic_error("MujocoPlant::setGripperOpening: no gripper");
  if (!std::isfinite(opening)) {
    throw std::invalid_argument("MujocoPlant::setGripperOpening: the opening is not finite");
  }
  s.placeFingers(opening);
  s.setRest(s.armConfiguration(), nullptr);
}

const SceneObjects& MujocoPlant::sceneObjects() const { return impl_->scene; }

Transform MujocoPlant::baseInWorld() const { return impl_->map.base_in_world; }

std::optional<Transform> MujocoPlant::objectPose() const noexcept {
  const Impl& s = *impl_;
  if (s.cube_qpos_adr < 0) return std::nullopt;
  return s.cubePose();
}

void MujocoPlant::setObjectPose(const Transform& pose) {
  Impl& s = *impl_;
  if (s.cube_qpos_adr < 0)
    throw std::logic_error("MujocoPlant::setObjectPose: no cube (scene " + s.options.scene + ")");
  if (!pose.translation.allFinite() || !pose.rotation.allFinite()) {
    throw std::invalid_argument("MujocoPlant::setObjectPose: the pose is not finite");
  }
  const Transform world = s.map.base_in_world * pose;
  const Eigen::Quaterniond quat = Eigen::Quaterniond(world.rotation).normalized();
  mjtNum* qpos = s.d->qpos + s.cube_qpos_adr;
  for (int k = 0; k < 3; ++k) qpos[k] = world.translation[k];
  qpos[3] = quat.w();
  qpos[4] = quat.x();
  qpos[5] = quat.y();
  qpos[6] = quat.z();
  s.setRest(s.armConfiguration(), nullptr);
}

void MujocoPlant::setConfiguration(const VectorX& q) {
  Impl& s = *impl_;
  if (q.size() != s.dof || !q.allFinite()) {
    throw std::invalid_argument("MujocoPlant::setConfiguration: expected " + std::to_string(s.dof) +
                                " finite joint positions, got " + std::to_string(q.size()));
  }
  s.setRest(q, nullptr);
}

void MujocoPlant::setExternalWrench(const Vector6& wrench) noexcept {
  impl_->external_wrench = wrench.allFinite() ? wrench : Vector6::Zero();
}

loop::BackendStatus MujocoPlant::read(loop::BackendState& state) noexcept {
  Impl& s = *impl_;
  const int dof = s.dof;
  const PlantOptions& o = s.options;
  state.time = s.d->time;
  state.q.resize(dof);
  state.qd.resize(dof);
  state.tau_measured.resize(dof);
  state.tau_external.resize(dof);
  for (int i = 0; i < dof; ++i) {
    state.q[i] = s.d->qpos[s.map.qpos_adr[i]] + s.noise(o.noise_q);
    state.qd[i] = s.d->qvel[s.map.dof_adr[i]] + s.noise(o.noise_qd);
    // qacc: the acceleration of the last step, the one the last command produced.
    state.tau_measured[i] = s.tau_cmd[i] + s.tau_firmware[i] -
                            s.rotor_inertia[i] * s.d->qacc[s.map.dof_adr[i]] + s.noise(o.noise_tau);
    state.tau_external[i] = s.tau_external[i] + s.noise(o.noise_tau);
  }
  state.wrench = s.wrench;
  state.has_wrench = true;
  state.gripper.present = !s.finger_joints.empty();
  if (state.gripper.present) {
    double opening = 0.0, speed = 0.0;
    for (int j : s.finger_joints) {
      opening += s.d->qpos[s.m->jnt_qposadr[j]];
      speed += s.d->qvel[s.m->jnt_dofadr[j]];
    }
    state.gripper.opening = opening;
    state.gripper.speed = speed;
    state.gripper.force = s.gripper_force;
  }
  state.has_object = s.cube_qpos_adr >= 0;
  if (state.has_object) state.object_pose = s.cubePose();
  return loop::BackendStatus::kOk;
}

loop::BackendStatus MujocoPlant::write(const VectorX& tau) noexcept {
  Impl& s = *impl_;
  if (tau.size() != s.dof) {
    s.error = "the torque command does not have one value per joint";
    return loop::BackendStatus::kError;
  }
  if (!tau.allFinite()) {
    s.error = "the torque command is not finite";
    return loop::BackendStatus::kError;
  }
  s.tau_cmd = tau;
  s.applyGripperForce();
  for (int k = 0; k < s.options.substeps; ++k) s.physicsStep();
  s.contactOutputs();
  if (s.snapshot_contacts && --s.snapshot_countdown <= 0) {
    s.snapshot_countdown = kContactSnapshotTicks;
    s.snapshotContacts();
  }
  // MuJoCo resets the state (to qpos0) when it meets a non-finite position, velocity or
  // acceleration: that is a diverged simulation, not a state to report. (It counts the
  // event after the reset, so the counters are cleared here to see the next one.)
  mjWarningStat* w = s.d->warning;
  if (w[mjWARN_BADQPOS].number + w[mjWARN_BADQVEL].number + w[mjWARN_BADQACC].number > 0) {
    w[mjWARN_BADQPOS].number = w[mjWARN_BADQVEL].number = w[mjWARN_BADQACC].number = 0;
    s.error = "the simulation diverged (non-finite joint state or acceleration) and was reset";
    return loop::BackendStatus::kError;
  }
  return loop::BackendStatus::kOk;
}

void MujocoPlant::enableContactSnapshots() noexcept { impl_->snapshot_contacts = true; }

std::uint64_t MujocoPlant::latestContacts(PlantContacts& out) const noexcept {
  return impl_->contact_snapshots.load(out);
}

void MujocoPlant::stop() noexcept { impl_->tau_cmd.setZero(impl_->dof); }

VectorX MujocoPlant::gravityTorque(const VectorX& q) const {
  const Impl& s = *impl_;
  if (q.size() != s.dof || !q.allFinite()) {
    throw std::invalid_argument("MujocoPlant::gravityTorque: expected " + std::to_string(s.dof) +
                                " finite joint positions, got " + std::to_string(q.size()));
  }
  ::mjData* d = mj_makeData(s.m);  // the fingers closed, the scene's objects at their start
  for (int i = 0; i < s.dof; ++i) d->qpos[s.map.qpos_adr[i]] = q[i];
  mj_kinematics(s.m, d);
  mj_comPos(s.m, d);
  mj_comVel(s.m, d);
  mj_rne(s.m, d, 0, d->qfrc_bias);
  VectorX g(s.dof);
  for (int i = 0; i < s.dof; ++i) g[i] = d->qfrc_bias[s.map.dof_adr[i]];
  mj_deleteData(d);
  return g;
}

}  // namespace crisp::sim
