#pragma once
// Robot descriptions shipped in datasets/robots/NAME/NAME.yaml, and users' own
// robots given as --urdf FILE --ee FRAME: one RobotDescription either way.
#include <optional>
#include <string>
#include <vector>

#include "crisp/model/model.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/session/gripper_description.hpp"

namespace crisp::session {

struct RobotDescription {
  std::string name;
  std::string description;
  std::string preset_path;  // empty for --urdf robots
  // The robot folder whose presets/ holds this robot's controller presets: the preset's own
  // folder, or its presets_from: (a variant sharing another robot's presets, e.g.
  // fr3_flange uses fr3's). Empty for --urdf robots.
  std::string presets_folder;
  std::string urdf_path;
  std::string mjcf_path;  // empty when there is no simulator model
  std::string base_frame;
  std::string end_effector_frame;
  std::string flange_frame;
  std::vector<std::string> joints;
  std::vector<double> home;
  bool firmware_gravity_compensation = false;
  std::string safe_state = "joint_damping";
  std::vector<double> safe_damping;
  // stall_limit: how late a tick may start after its deadline before it is a loop_stall
  // fault (s); 0: not given, the backend's default (rig.hpp).
  double stall_limit = 0.0;
  // The hard torque-rate limit per joint (torque_rate_limit: Nm/s, one value for every joint
  // or one per joint), below the controller's max_delta_tau; empty: derived from the URDF
  // effort (robotSafetyConfig).
  std::vector<double> torque_rate_limit;
  // The robot's friction (friction: {fp1, fp2, fp3} of the sigmoid model), empty if
  // unknown; the simulator uses it as the plant's true friction.
  std::vector<double> friction_fp1, friction_fp2, friction_fp3;
  // Reflected rotor inertia per joint (kg m^2) for the simulator only (rotor_inertia:);
  // the controller's model is the URDF's rigid links. Empty if not given.
  std::vector<double> rotor_inertia;
  // The robot's gripper (gripper: in its preset), if it has one.
  std::optional<GripperDescription> gripper;
  // The cameras of its MJCF a run may render (cameras: in its preset), in the preset's order.
  std::vector<CameraDescription> cameras;

  Model loadModel() const;
};

// Folder holding robots/: --data-dir, then $CRISP_DATA_DIR, then the source tree
// the binary was built from, then ../share/crisp next to the binary.
std::string dataDirectory();
void setDataDirectoryOverride(const std::string& directory);

std::vector<std::string> availableRobots();
// Throws std::runtime_error naming the preset file, key and what was expected.
RobotDescription loadRobotDescription(const std::string& name);

// The options that choose a robot, shared by every subcommand (addRobotOptions).
struct RobotSelection {
  std::string robot;
  std::string urdf;
  std::string end_effector;
  std::string base;
  std::string mjcf;

  RobotDescription resolve() const;
};

}  // namespace crisp::session
