// crisp info: what crisp made of a robot description.
#include <fmt/core.h>
#include <fmt/format.h>

#include "command.hpp"
#include "crisp/session/robot_catalog.hpp"
#include "robot_options.hpp"

namespace crisp::cli {

void addInfoCommand(CLI::App& app, int& exit_code) {
  auto* command = app.add_subcommand("info", "Show a robot's joints, limits, masses and frames");
  struct Options {
    session::RobotSelection robot;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  addRobotOptions(*command, options->robot);
  command->add_flag("--json", options->json, "Machine-readable output");
  command->callback([options, &exit_code] {
    const session::RobotDescription robot = options->robot.resolve();
    const Model model = robot.loadModel();
    nlohmann::json joints = nlohmann::json::array();
    for (const Joint& joint : model.joints) {
      nlohmann::json entry = {{"name", joint.name},
                              {"type", joint.type == JointType::kRevolute
                                           ? (joint.limits.continuous ? "continuous" : "revolute")
                                           : "prismatic"},
                              {"link", joint.child_link},
                              {"velocity_limit", joint.limits.velocity},
                              {"effort_limit", joint.limits.effort},
                              {"mass", joint.body.mass}};
      if (!joint.limits.continuous) {
        entry["lower"] = joint.limits.lower;
        entry["upper"] = joint.limits.upper;
      }
      joints.push_back(entry);
    }
    nlohmann::json frames = nlohmann::json::array();
    for (const Frame& frame : model.frames) frames.push_back(frame.name);
    nlohmann::json cameras = nlohmann::json::array();
    for (const session::CameraDescription& c : robot.cameras)
      cameras.push_back(
          {{"name", c.name}, {"width", c.width}, {"height", c.height}, {"fps", c.fps}});
    if (options->json) {
      printJson({{"robot", robot.name},
                 {"description", robot.description},
                 {"urdf", robot.urdf_path},
                 {"mjcf", robot.mjcf_path},
                 {"dof", model.dof()},
                 {"base_frame", model.base_frame},
                 {"end_effector_frame", model.end_effector_frame},
                 {"flange_frame", robot.flange_frame},
                 {"total_mass", model.totalMass()},
                 {"firmware_gravity_compensation", robot.firmware_gravity_compensation},
                 {"home", robot.home},
                 {"joints", joints},
                 {"locked_joints", model.locked_joints},
                 {"frames", frames},
                 {"cameras", cameras}});
      exit_code = 0;
      return;
    }
    fmt::print("{}: {}\n", robot.name,
               robot.description.empty() ? "(no description)" : robot.description);
    fmt::print("  urdf: {}\n  mjcf: {}\n", robot.urdf_path,
               robot.mjcf_path.empty() ? "(none)" : robot.mjcf_path);
    fmt::print("  {} joints, base '{}', end effector '{}', moving mass {:.3f} kg\n", model.dof(),
               model.base_frame, model.end_effector_frame, model.totalMass());
    if (robot.firmware_gravity_compensation)
      fmt::print("  gravity is compensated by the robot's firmware\n");
    fmt::print("\n  {:<14} {:<10} {:>9} {:>9} {:>9} {:>8} {:>8}\n", "joint", "type", "lower",
               "upper", "vel", "effort", "mass");
    for (const auto& joint : joints) {
      const bool limited = joint.contains("lower");
      fmt::print("  {:<14} {:<10} {:>9} {:>9} {:>9.4g} {:>8.4g} {:>8.4f}\n",
                 joint["name"].get<std::string>(), joint["type"].get<std::string>(),
                 limited ? fmt::format("{:.4f}", joint["lower"].get<double>()) : "-",
                 limited ? fmt::format("{:.4f}", joint["upper"].get<double>()) : "-",
                 joint["velocity_limit"].get<double>(), joint["effort_limit"].get<double>(),
                 joint["mass"].get<double>());
    }
    if (!model.locked_joints.empty()) {
      fmt::print("\n  held at zero (off the chain): {}\n", fmt::join(model.locked_joints, ", "));
    }
    std::vector<std::string> names;
    for (const Frame& frame : model.frames) names.push_back(frame.name);
    fmt::print("\n  frames: {}\n", fmt::join(names, ", "));
    if (!robot.cameras.empty()) {
      std::vector<std::string> listed;
      for (const session::CameraDescription& c : robot.cameras)
        listed.push_back(fmt::format("{} {}x{} at {:g} fps", c.name, c.width, c.height, c.fps));
      fmt::print("\n  cameras (--camera NAME[:WIDTHxHEIGHT]): {}\n", fmt::join(listed, ", "));
    }
    exit_code = 0;
  });
}

}  // namespace crisp::cli
