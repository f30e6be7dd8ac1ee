#pragma once
// MuJoCo 2.2 as the robot: the default backend of `crisp run`. Torques enter as joint
// forces (qfrc_applied); one write() advances the physics by one control period.
//
// What read() reports, as a torque-controlled arm with joint torque sensors would:
// - q, qd: MuJoCo's joint positions and velocities (+ noise_q, noise_qd).
// - tau_measured: the torque the actuators put on the links, tau_cmd + the firmware's
//   gravity torque (when firmware_gravity_compensation) - rotor_inertia * qdd + noise_tau. The
//   joint friction is not subtracted: as in the identification convention tau_measured = M qdd + C
//   qd + g + tau_friction - tau_external (Gaz et al. 2019), it shows in tau_measured - RNEA.
// - tau_external: torque the environment exerts on the arm, sum over contacts of
//   J_c^T f_c (the simulated contact forces on the arm's bodies, at the contact points)
//   plus J^T of setExternalWrench(); a perfect observer's estimate, + noise_tau.
// - wrench (has_wrench): an F/T sensor at the end-effector frame: force and torque about
//   the end-effector origin that contacts on the end-effector's body and
//   setExternalWrench() exert on the arm, in base-frame axes (pushing the tool down onto
//   a table reads +z). No noise.
// - gripper (with PlantOptions::gripper_joints): opening (m) = the sum of the finger joints'
//   travels, speed (m/s) their rate, force (N, + closing) the force commanded to each finger
//   after the actuators' limits. No noise.
// - has_object, object_pose: the table-cube scene's cube, its centre's pose in the base frame
//   (exact, as the episodes store it).
// Contact quantities are those of the last physics step (the state before its
// integration, one substep old). The contacts of the fingers count as the end effector's
// (the F/T sensor sits at the flange, the hand beyond it).
//
// The gripper: the MJCF's fingers are slide (or hinge) joints that the crisp model holds at
// 0 as locked joints (their mass is in its last link, fingers closed), and the MJCF drives
// with motor actuators (a tendon over the fingers or one per finger). Here they move. The
// difference to the model's rigid hand is small: the fingers of the Franka Hand (0.015 kg
// each) open symmetrically, so their common centre of mass stays put and gravity is exact at
// any opening; wide open, joint 7's inertia is 2 x 0.015 kg x (0.04 m)^2 = 4.8e-5 kg m^2
// above the model's (0.7 % of M77 = 0.0067 kg m^2 at home), the other joints' by the same
// 4.8e-5 kg m^2 or less (0.1 % of their smallest, M55 = 0.043 kg m^2). Without
// gripper_joints the plant holds them where they are (as crisp's model does).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "crisp/control/parameters.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/model/model.hpp"
#include "crisp/sim/plant_contacts.hpp"

struct mjModel_;
struct mjData_;

namespace crisp::sim {

struct PlantOptions {
  double period = 0.001;  // control period (s); physics timestep = period / substeps
  int substeps = 1;       // physics steps per period
  // Like Franka: the plant adds g(q) of the nominal arm, without the payload below (the
  // firmware is not told about it), from MuJoCo's subtree masses and centres of mass.
  bool firmware_gravity_compensation = false;
  // Joint friction the controller may not know: each physics step the plant applies
  // -tau_f(qd), tau_f of crisp/control/friction_model.hpp (the model the controller
  // compensates with), so a controller adding +tau_f(qd) with the same parameters cancels
  // it. Empty vectors count as zero; sizes must be 0 or dof.
  bool friction = true;
  control::FrictionParameters true_friction;  // the plant's "true" friction (per joint)
  // A point mass rigidly added to the end-effector's body at load (its mass, centre of
  // mass and inertia change); unknown to the controller's model and to the firmware.
  double payload_mass = 0.0;                // kg
  Vector3d payload_com = Vector3d::Zero();  // in the end-effector frame (m)
  // Reflected rotor inertia per joint (kg m^2), MuJoCo's armature: the motor side of a
  // geared joint, unknown to the controller's rigid-body model. tau_measured stays the
  // link-side torque (joint torque sensors sit after the gear): tau_cmd + firmware gravity
  // - rotor_inertia * qdd. Empty: none (the bare links, as the MJCF has them).
  VectorX rotor_inertia;
  double noise_q = 0.0;    // measurement noise std, Gaussian (rad)
  double noise_qd = 0.0;   // (rad/s)
  double noise_tau = 0.0;  // (Nm): tau_measured and tau_external
  // Contact: "none", free space (contacts off); "floor", the world geoms of the MJCF (its
  // floor); "table", those and a box whose top is scene_distance below the end-effector
  // origin at `home`; "table-cube", the table and a cube resting on it under the end effector
  // (5 cm, 0.1 kg, friction 0.8, its centre shifted by up to +-3 cm along and across the
  // table and turned by up to +-30 degrees about the vertical from `seed`: SceneObjects);
  // "wall", those and a vertical box scene_distance beyond it, facing the base. The arm at
  // home must clear the world's geoms and the cube, the box by 1 cm (else the constructor
  // throws). The arm's own geoms never collide with each other.
  std::string scene = "none";
  double scene_distance = 0.1;  // m
  VectorX home;                 // initial configuration and scene reference; empty: q = 0
  unsigned seed = 1;            // measurement noise, and the cube's pose of "table-cube"
  // The gripper's finger joints in the MJCF (e.g. fr3_finger_joint1, fr3_finger_joint2);
  // empty: no gripper (the fingers, if the MJCF has any, are left to themselves).
  std::vector<std::string> gripper_joints;
  bool free_running = false;  // --fast: no real-time pacing
};

// The scene's objects (PlantOptions::scene), in crisp's base frame as the robot's base is
// placed in MuJoCo's world.
struct SceneObjects {
  // "table" and "table-cube": the table's top surface, its centre and its height (its z in
  // the base frame).
  bool has_table = false;
  Vector3d table_top_center = Vector3d::Zero();
  double table_top_height = 0.0;  // m
  // "table-cube": the cube on the table, its centre's pose at the start (z up, x and y
  // along its faces) and its figures.
  bool has_cube = false;
  Transform cube_initial;
  double cube_edge = 0.0;      // m
  double cube_mass = 0.0;      // kg
  double cube_friction = 0.0;  // sliding, on the table (the fingers' pads hold it with 1.0)
};

// Where the state a tick record holds (crisp's joints, the gripper's opening, the object's
// pose) lies in the plant's MuJoCo qpos: what poses a copy of its model as a record shows it
// (the cameras render from a record this way, so that an image shows the state stored beside it).
struct QposLayout {
  std::vector<int> arm;      // qpos address of crisp's joint i
  std::vector<int> fingers;  // the gripper's finger joints, each half the opening
  std::vector<std::array<double, 2>> finger_range;  // their ranges (lower > upper: unlimited)
  int cube = -1;                                    // the cube's free joint (7 qpos), -1: none
  Transform base_in_world;                          // crisp's base frame in MuJoCo's world
};

class MujocoPlant : public loop::Backend {
 public:
  // Loads the robot's MJCF, maps the model's joints by name and checks that masses,
  // inertias and kinematics agree with the model (the MJCF's inertias are then replaced by
  // the model's in double-precision principal axes). Throws std::runtime_error naming the
  // file and the problem, std::invalid_argument for a bad option.
  MujocoPlant(const std::string& mjcf_path, const Model& model, const PlantOptions& options);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  std::string name() const override;
  int dof() const override;
  void configure(const loop::BackendState& initial) override;
  loop::BackendStatus read(loop::BackendState& state) noexcept override;
  loop::BackendStatus write(const VectorX& tau) noexcept override;
  void stop() noexcept override;
  bool freeRunning() const override;

  std::string lastError() const override;

  // configure(initial): initial.q (if not empty) becomes the configuration, initial.qd the
  // velocity, initial.time the clock, initial.gripper.opening (when present) the gripper's
  // opening; the commands (torque, gripper force) are zeroed.

  // The gripper (PlantOptions::gripper_joints): commandGripper(force) sets the force each
  // finger closes with from the next write() on (N, + closing, - opening; clamped to what the
  // actuators can give, the Franka Hand's +-140 N), held until changed; stop() leaves it (a
  // held object is not dropped).
  bool hasGripper() const override;
  void commandGripper(double force) noexcept override;
  // The closing force the actuators can give (N): commandGripper clamps to [-max, max] (the
  // smaller of the opening and closing limits).
  double gripperForceLimit() const;

  // Outside the loop: put the arm at q (at rest), e.g. the home pose. The fingers and the
  // scene's objects stay where they are (at rest).
  void setConfiguration(const VectorX& q);
  // Outside the loop: open the gripper to `opening` (m, split evenly over the fingers, within
  // their ranges), at rest. Throws std::logic_error without a gripper.
  void setGripperOpening(double opening);

  // The scene's objects; and the cube's pose now (its centre, base frame), empty without a
  // cube. objectPose() reads the simulation: call it from the thread that calls write() (or
  // with the loop stopped); it does not allocate.
  const SceneObjects& sceneObjects() const;
  // crisp's base frame in MuJoCo's world (the robot's MJCF may place its base anywhere).
  Transform baseInWorld() const;
  std::optional<Transform> objectPose() const noexcept;
  // Outside the loop: put the cube at `pose` (base frame, its centre), at rest. Throws
  // std::logic_error without a cube.
  void setObjectPose(const Transform& pose);
  // A wrench the world exerts on the end effector (force, torque about its origin, base
  // axes), e.g. a virtual operator's hand; held until changed. Call from the thread that
  // calls write(); does not allocate.
  void setExternalWrench(const Vector6& wrench) noexcept;

  // Contacts for a viewer: once enabled (before the loop starts), every
  // kContactSnapshotTicks-th write() stores the step's contacts (no allocation, a fixed
  // array into a seqlock); latestContacts() reads the newest from any thread and returns how
  // many were stored so far (0: none yet).
  static constexpr int kContactSnapshotTicks = 10;
  void enableContactSnapshots() noexcept;
  std::uint64_t latestContacts(PlantContacts& out) const noexcept;

  // Diagnostics (outside the loop): the plant's true gravity torque at q, payload
  // included; and the MuJoCo model and data (e.g. to render).
  VectorX gravityTorque(const VectorX& q) const;
  const PlantOptions& options() const;
  mjModel_* mjModel() const;
  QposLayout qposLayout() const;
  const std::string& mjcfPath() const;
  mjData_* mjData() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
