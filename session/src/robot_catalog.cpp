#include "crisp/session/robot_catalog.hpp"

#include <yaml-cpp/yaml.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "crisp/model/urdf_loader.hpp"
#include "crisp/presets/yaml_text_check.hpp"
#include "crisp/session/spec_error.hpp"
#include "preset_keys.hpp"

namespace fs = std::filesystem;

namespace crisp::session {
namespace {

using detail::optional;
using detail::presetError;
using detail::required;

std::string& dataDirectoryOverride() {
  static std::string directory;
  return directory;
}

fs::path executableDirectory() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : self.parent_path();
}

std::string resolvePath(const fs::path& preset, const std::string& relative) {
  if (relative.empty()) return {};
  const fs::path path(relative);
  return path.is_absolute() ? relative : (preset.parent_path() / path).lexically_normal().string();
}

}  // namespace

void setDataDirectoryOverride(const std::string& directory) { dataDirectoryOverride() = directory; }

std::string dataDirectory() {
  if (!dataDirectoryOverride().empty()) return dataDirectoryOverride();
  if (const char* env = std::getenv("CRISP_DATA_DIR"); env != nullptr && *env != '\0') return env;
  // Installed (PREFIX/bin/crisp beside PREFIX/share/crisp) before the source tree, so an
  // installed binary never reads a checkout that happens to still exist.
  const std::string installed =
      (executableDirectory() / ".." / "share" / "crisp").lexically_normal().string();
  if (fs::is_directory(fs::path(installed) / "robots")) return installed;
#ifdef CRISP_SOURCE_DATA_DIR
  if (fs::is_directory(fs::path(CRISP_SOURCE_DATA_DIR) / "robots")) return CRISP_SOURCE_DATA_DIR;
#endif
  return installed;
}

std::vector<std::string> availableRobots() {
  std::vector<std::string> names;
  const fs::path robots = fs::path(dataDirectory()) / "robots";
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(robots, error)) {
    const fs::path preset = entry.path() / (entry.path().filename().string() + ".yaml");
    if (entry.is_directory() && fs::exists(preset)) names.push_back(entry.path().filename());
  }
  std::sort(names.begin(), names.end());
  return names;
}

RobotDescription loadRobotDescription(const std::string& name) {
  const fs::path preset = fs::path(dataDirectory()) / "robots" / name / (name + ".yaml");
  if (!fs::exists(preset)) {
    std::string known;
    for (const std::string& robot : availableRobots()) known += (known.empty() ? "" : ", ") + robot;
    throw SpecError("unknown robot '" + name + "' (no " + preset.string() +
                    "); known robots: " + (known.empty() ? "none" : known) +
                    "; for your own robot use --urdf FILE --ee FRAME");
  }
  const std::string file = preset.string();
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw std::runtime_error(file + ": cannot read the robot preset");
  std::ostringstream text;
  text << stream.rdbuf();
  if (const presets::YamlTextProblem problem = presets::findYamlTextProblem(text.str());
      problem.line > 0)
    throw std::runtime_error(file + ":" + std::to_string(problem.line) + ": " + problem.message);
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  RobotDescription robot;
  robot.preset_path = file;
  robot.name = optional<std::string>(root, file, "name", "a string", name);
  robot.description = optional<std::string>(root, file, "description", "a string", "");
  robot.urdf_path = resolvePath(preset, required<std::string>(root, file, "urdf", "a file path"));
  robot.mjcf_path =
      resolvePath(preset, optional<std::string>(root, file, "mjcf", "a file path", ""));
  robot.presets_folder = preset.parent_path().string();
  if (root["presets_from"]) {
    robot.presets_folder = resolvePath(
        preset, required<std::string>(root, file, "presets_from", "a robot folder (path)"));
    if (!fs::is_directory(fs::path(robot.presets_folder) / "presets"))
      presetError(file, root["presets_from"],
                  "key 'presets_from': " + robot.presets_folder +
                      " has no presets/ folder (give the folder of the robot whose presets "
                      "this one uses, relative to this file)");
  }
  robot.base_frame = optional<std::string>(root, file, "base_frame", "a link name", "");
  robot.end_effector_frame = required<std::string>(root, file, "end_effector_frame", "a link name");
  robot.flange_frame =
      optional<std::string>(root, file, "flange_frame", "a link name", robot.end_effector_frame);
  robot.joints = required<std::vector<std::string>>(root, file, "joints", "a list of joint names");
  robot.home = optional<std::vector<double>>(root, file, "home", "a list of numbers (rad)", {});
  robot.firmware_gravity_compensation =
      optional<bool>(root, file, "firmware_gravity_compensation", "true or false", false);
  robot.safe_state = optional<std::string>(root, file, "safe_state", "joint_damping or zero_torque",
                                           "joint_damping");
  if (robot.safe_state != "joint_damping" && robot.safe_state != "zero_torque") {
    presetError(
        file, root["safe_state"],
        "key 'safe_state' must be joint_damping or zero_torque (got '" + robot.safe_state + "')");
  }
  robot.safe_damping =
      optional<std::vector<double>>(root, file, "safe_damping", "a list of numbers (Nm s/rad)", {});
  robot.stall_limit = optional<double>(root, file, "stall_limit", "a time in seconds (> 0)", 0.0);
  if (root["stall_limit"] && !(robot.stall_limit > 0.0 && std::isfinite(robot.stall_limit)))
    presetError(file, root["stall_limit"],
                "key 'stall_limit' must be a time in seconds > 0 (got " +
                    std::to_string(robot.stall_limit) + ")");
  if (const YAML::Node rate = root["torque_rate_limit"]) {
    const char* expected = "a number or a list of one number per joint (Nm/s, > 0)";
    robot.torque_rate_limit =
        rate.IsSequence()
            ? required<std::vector<double>>(root, file, "torque_rate_limit", expected)
            : std::vector<double>{required<double>(root, file, "torque_rate_limit", expected)};
    if (robot.torque_rate_limit.size() != 1 &&
        robot.torque_rate_limit.size() != robot.joints.size())
      presetError(file, rate,
                  "key 'torque_rate_limit' has " + std::to_string(robot.torque_rate_limit.size()) +
                      " values; expected one, or one per joint (" +
                      std::to_string(robot.joints.size()) + ")");
    for (double v : robot.torque_rate_limit)
      if (!(v > 0.0) || !std::isfinite(v))
        presetError(file, rate, std::string("key 'torque_rate_limit' must be ") + expected);
  }
  if (const YAML::Node friction = root["friction"]) {
    robot.friction_fp1 =
        required<std::vector<double>>(friction, file, "fp1", "a list of numbers (Nm)");
    robot.friction_fp2 =
        required<std::vector<double>>(friction, file, "fp2", "a list of numbers (s/rad)");
    robot.friction_fp3 =
        required<std::vector<double>>(friction, file, "fp3", "a list of numbers (rad/s)");
  }
  const std::size_t n = robot.joints.size();
  for (const auto* values : {&robot.friction_fp1, &robot.friction_fp2, &robot.friction_fp3}) {
    if (!values->empty() && values->size() != n) {
      presetError(file, root["friction"],
                  "friction vectors need one value per joint (" + std::to_string(n) + ")");
    }
  }
  robot.rotor_inertia =
      optional<std::vector<double>>(root, file, "rotor_inertia", "a list of numbers (kg m^2)", {});
  if (!robot.rotor_inertia.empty() && robot.rotor_inertia.size() != n) {
    presetError(file, root["rotor_inertia"],
                "key 'rotor_inertia' has " + std::to_string(robot.rotor_inertia.size()) +
                    " values; expected one per joint (" + std::to_string(n) + ")");
  }
  for (double b : robot.rotor_inertia) {
    if (!(b >= 0.0) || !std::isfinite(b))
      presetError(file, root["rotor_inertia"],
                  "key 'rotor_inertia' must hold finite values >= 0 (kg m^2)");
  }
  if (!robot.home.empty() && robot.home.size() != n) {
    presetError(file, root["home"],
                "key 'home' has " + std::to_string(robot.home.size()) +
                    " values; expected one per joint (" + std::to_string(n) + ")");
  }
  if (const YAML::Node gripper = root["gripper"])
    robot.gripper = parseGripperDescription(gripper, file);
  if (const YAML::Node cameras = root["cameras"]) {
    if (robot.mjcf_path.empty())
      presetError(file, cameras, "key 'cameras' needs 'mjcf': the cameras are the MJCF's");
    robot.cameras = parseCameraDescriptions(cameras, file);
  }
  if (!robot.safe_damping.empty() && robot.safe_damping.size() != n) {
    presetError(file, root["safe_damping"],
                "key 'safe_damping' has " + std::to_string(robot.safe_damping.size()) +
                    " values; expected " + std::to_string(n));
  }
  return robot;
}

Model RobotDescription::loadModel() const {
  Model model = loadUrdfModel(urdf_path, base_frame, end_effector_frame);
  model.name = name;
  if (!joints.empty()) {
    std::vector<std::string> chain;
    for (const Joint& joint : model.joints) chain.push_back(joint.name);
    if (chain != joints) {
      std::string got;
      for (const std::string& j : chain) got += (got.empty() ? "" : ", ") + j;
      throw ModelError(preset_path + ": joints do not match the URDF chain from '" +
                       model.base_frame + "' to '" + end_effector_frame + "': the URDF has " + got);
    }
  }
  if (!flange_frame.empty()) model.requireFrame(flange_frame);
  return model;
}

RobotDescription RobotSelection::resolve() const {
  if (!robot.empty()) {
    RobotDescription description = loadRobotDescription(robot);
    if (!mjcf.empty()) description.mjcf_path = mjcf;
    return description;
  }
  if (urdf.empty())
    throw SpecError("give --robot NAME (see `crisp robots`) or --urdf FILE --ee FRAME");
  if (end_effector.empty())
    throw SpecError("--ee FRAME is required with --urdf (the end-effector link)");
  RobotDescription description;
  description.name = fs::path(urdf).stem().string();
  description.urdf_path = urdf;
  description.mjcf_path = mjcf;
  description.base_frame = base;
  description.end_effector_frame = end_effector;
  description.flange_frame = end_effector;
  return description;
}

}  // namespace crisp::session
