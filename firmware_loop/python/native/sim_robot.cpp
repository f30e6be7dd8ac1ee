#include "sim_robot.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "crisp/control/controller.hpp"
#include "crisp/dds/robot_bridge.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/signals_blocked.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "robot_catalog.hpp"
#include "robot_plant.hpp"
#include "usage_error.hpp"

namespace crisp::python {
namespace {

namespace fs = std::filesystem;

// The catalog's bad-usage errors are the caller's mistakes: ValueError in Python.
cli::RobotDescription describeRobot(const std::string& robot, const std::string& data_dir) {
  if (!data_dir.empty()) cli::setDataDirectoryOverride(data_dir);
  try {
    return cli::loadRobotPreset(robot);
  } catch (const cli::UsageError& e) {
    throw std::invalid_argument(e.what());
  }
}

fs::path presetsDirectory(const cli::RobotDescription& robot) {
  if (robot.preset_path.empty()) return {};
  const fs::path directory = fs::path(robot.preset_path).parent_path();
  return fs::is_directory(directory / "presets") ? directory : fs::path();
}

RobotInfo makeInfo(const cli::RobotDescription& robot, const Model& model) {
  RobotInfo info;
  info.name = robot.name;
  info.base_frame = model.base_frame;
  info.end_effector_frame = robot.end_effector_frame;
  const VectorX home = cli::homeConfiguration(robot, model);
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.joints[i];
    info.joints.push_back(joint.name);
    info.home.push_back(home[i]);
    const bool bounded = !joint.limits.continuous && joint.limits.upper > joint.limits.lower;
    info.lower.push_back(bounded ? joint.limits.lower : -std::numeric_limits<double>::infinity());
    info.upper.push_back(bounded ? joint.limits.upper : std::numeric_limits<double>::infinity());
  }
  if (const fs::path directory = presetsDirectory(robot); !directory.empty())
    info.presets = presets::availablePresets(directory.string());
  return info;
}

}  // namespace

RobotInfo robotInfo(const std::string& robot, const std::string& data_dir) {
  const cli::RobotDescription description = describeRobot(robot, data_dir);
  return makeInfo(description, description.loadModel());
}

struct SimRobot::Impl {
  explicit Impl(const SimRobotOptions& o)
      : options(o), robot(describeRobot(o.robot, o.data_dir)), model(robot.loadModel()) {
    if (robot.mjcf_path.empty())
      throw std::invalid_argument("robot " + robot.name +
                                  " has no MuJoCo model: it cannot be simulated");
    info = makeInfo(robot, model);
    const fs::path directory = presetsDirectory(robot);
    if (directory.empty()) {
      if (!o.preset.empty())
        throw std::invalid_argument("robot " + robot.name + " ships no presets; preset '" +
                                    o.preset + "' is unknown");
      parameters = control::defaultParameters(model);
    } else {
      const std::string name = o.preset.empty() ? "cartesian_impedance" : o.preset;
      if (std::find(info.presets.begin(), info.presets.end(), name) == info.presets.end()) {
        std::string known;
        for (const std::string& p : info.presets) known += (known.empty() ? "" : ", ") + p;
        throw std::invalid_argument("unknown preset '" + name + "' for " + robot.name +
                                    "; available: " + known);
      }
      parameters = presets::loadRobotPreset(directory.string(), name, model).parameters;
    }
    controller.configure(model, parameters);

    home = cli::homeConfiguration(robot, model);
    sim::PlantOptions plant_options =
        cli::robotPlantOptions(robot, model, home, 1.0 / o.rate_hz, o.plant_friction);
    plant_options.payload_mass = o.payload;
    plant_options.scene = o.scene;
    plant = std::make_unique<sim::MujocoPlant>(robot.mjcf_path, model, plant_options);

    loop::LoopConfig config;
    config.rate_hz = o.rate_hz;
    config.safety = cli::robotSafetyConfig(robot, model);
    config.stop_after_fault_s = -1.0;  // stay in the safe state: the client sees the fault
    loop = std::make_unique<loop::ControlLoop>(model, *plant, law, config);

    dds::BridgeConfig bridge_config;
    bridge_config.dds.ns = o.ns;
    bridge_config.dds.domain = o.domain;
    bridge_config.pose_rate_hz = o.pose_rate_hz;
    bridge_config.joint_rate_hz = o.joint_rate_hz;
    bridge_config.report_to_stderr = o.report_to_stderr;
    bridge = std::make_unique<dds::RobotBridge>(*loop, bridge_config);
  }

  SimRobotOptions options;
  cli::RobotDescription robot;
  Model model;
  RobotInfo info;
  control::ControllerParameters parameters;
  control::Controller controller;
  loop::ControllerLaw law{controller};
  VectorX home;
  std::unique_ptr<sim::MujocoPlant> plant;
  std::unique_ptr<loop::ControlLoop> loop;
  std::unique_ptr<dds::RobotBridge> bridge;
  bool started = false;
  bool stopped = false;
};

SimRobot::SimRobot(const SimRobotOptions& options) : impl_(std::make_unique<Impl>(options)) {}

SimRobot::~SimRobot() { stop(); }

void SimRobot::start() {
  Impl& i = *impl_;
  if (i.started) return;
  loop::BackendState initial;
  initial.q = i.home;
  initial.qd = VectorX::Zero(i.model.dof());
  i.plant->start(initial);
  loop::SignalsBlocked blocked;
  i.loop->start();
  i.bridge->start();
  i.started = true;
}

void SimRobot::stop() {
  Impl& i = *impl_;
  if (!i.started || i.stopped) return;
  i.bridge->stop();
  i.loop->requestStop();
  i.loop->join();
  i.stopped = true;
}

bool SimRobot::running() const { return impl_->started && impl_->loop->running(); }

bool SimRobot::faulted() const {
  loop::TickRecord record;
  return impl_->loop->latestState(record) > 0 && (record.flags & loop::kLoopFlagFault) != 0;
}

double SimRobot::time() const {
  loop::TickRecord record;
  return impl_->loop->latestState(record) > 0 ? record.t : 0.0;
}

std::string SimRobot::summary() const {
  const Impl& i = *impl_;
  nlohmann::json result = {{"robot", i.robot.name},      {"namespace", i.options.ns},
                           {"domain", i.options.domain}, {"ticks", i.loop->ticks()},
                           {"time_s", time()},           {"faulted", faulted()}};
  if (i.stopped) {  // the loop's and the bridge's statistics are only final once stopped
    const loop::LoopStatistics& s = i.loop->statistics();
    nlohmann::json faults = nlohmann::json::array();
    for (int k = 0; k < s.fault_count; ++k)
      faults.push_back({{"reason", loop::faultReasonName(s.faults[k].reason)},
                        {"t", s.faults[k].t},
                        {"detail", loop::describeFault(s.faults[k], i.model,
                                                       loop::SafetyConfig{}.joint_limit_margin)}});
    result["faults"] = faults;
    result["overruns"] = s.overruns;
    result["dds"] = dds::toJson(i.bridge->statistics());
  }
  return result.dump();
}

const RobotInfo& SimRobot::info() const { return impl_->info; }
const SimRobotOptions& SimRobot::options() const { return impl_->options; }

}  // namespace crisp::python
