#pragma once
// The FR3's gripper (the Franka Hand), as its robot preset declares it, for the targets whose
// loop has one. Read by the session's own reader of the `gripper:` block (compiled into the
// target: see CMakeLists.txt).
#include <yaml-cpp/yaml.h>

#include <string>

#include "crisp/control/gripper.hpp"
#include "crisp/session/gripper_description.hpp"

namespace crisp::fuzz {

inline const control::GripperParameters& fr3Gripper() {
  static const control::GripperParameters gripper = [] {
    const std::string file = std::string(CRISP_DATA_DIR) + "/robots/fr3/fr3.yaml";
    return session::parseGripperDescription(YAML::LoadFile(file)["gripper"], file).parameters;
  }();
  return gripper;
}

}  // namespace crisp::fuzz
