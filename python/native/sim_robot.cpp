#include "sim_robot.hpp"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "crisp/session/gripper_summary.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/robot_plant.hpp"
#include "crisp/session/run_session.hpp"
#include "crisp/session/spec_error.hpp"
#include "sim_camera_feed.hpp"

namespace crisp::python {
namespace {

// The composition layer's bad-usage errors are the caller's mistakes: ValueError in Python.
session::RobotDescription describeRobot(const std::string& robot, const std::string& data_dir) {
  if (!data_dir.empty()) session::setDataDirectoryOverride(data_dir);
  try {
    return session::loadRobotDescription(robot);
  } catch (const session::SpecError& e) {
    throw std::invalid_argument(e.what());
  }
}

RobotInfo makeInfo(const session::RobotDescription& robot, const Model& model) {
  RobotInfo info;
  info.name = robot.name;
  info.base_frame = model.base_frame;
  info.end_effector_frame = robot.end_effector_frame;
  const VectorX home = session::homeConfiguration(robot, model);
  for (int i = 0; i < model.dof(); ++i) {
    const Joint& joint = model.joints[i];
    info.joints.push_back(joint.name);
    info.home.push_back(home[i]);
    const bool bounded = !joint.limits.continuous && joint.limits.upper > joint.limits.lower;
    info.lower.push_back(bounded ? joint.limits.lower : -std::numeric_limits<double>::infinity());
    info.upper.push_back(bounded ? joint.limits.upper : std::numeric_limits<double>::infinity());
  }
  if (const std::string directory = session::presetsDirectory(robot); !directory.empty())
    info.presets = presets::availablePresets(directory);
  if (robot.gripper) {
    const control::GripperParameters& p = robot.gripper->parameters;
    info.gripper = GripperInfo{robot.gripper->joints, p.opening_min,        p.opening_max,
                               p.max_speed,           p.default_speed,      p.force_continuous,
                               p.force_peak,          robot.gripper->source};
  }
  return info;
}

session::RigSpec rigSpec(const SimRobotOptions& o) {
  session::RigSpec spec;
  spec.robot = describeRobot(o.robot, o.data_dir);
  if (spec.robot.mjcf_path.empty())
    throw std::invalid_argument("robot " + spec.robot.name +
                                " has no MuJoCo model: it cannot be simulated");
  spec.parameters.preset = o.preset;
  spec.parameters.option = "preset";
  spec.rate_hz = o.rate_hz;
  spec.sim.payload_kg = o.payload;
  spec.sim.scene = o.scene;
  spec.sim.plant_friction = o.plant_friction;
  return spec;
}

session::SessionConfig sessionConfig(const SimRobotOptions& o) {
  session::SessionConfig config;
  config.stop_after_fault_s = -1.0;  // stay in the safe state: the client sees the fault
  config.stop_damping_s = 0.0;
  session::DdsChoice dds;
  dds.ns = o.ns;
  dds.domain = o.domain;
  dds.pose_rate_hz = o.pose_rate_hz;
  dds.joint_rate_hz = o.joint_rate_hz;
  dds.report_to_stderr = o.report_to_stderr;
  config.targets.dds = dds;
  return config;
}

}  // namespace

RobotInfo robotInfo(const std::string& robot, const std::string& data_dir) {
  const session::RobotDescription description = describeRobot(robot, data_dir);
  return makeInfo(description, description.loadModel());
}

struct SimRobot::Impl {
  explicit Impl(const SimRobotOptions& o)
      : options(o), rig(build(o)), info(makeInfo(rig.robot, *rig.model)) {
    try {
      run = std::make_unique<session::RunSession>(rig, sessionConfig(o));
    } catch (const session::SpecError& e) {
      throw std::invalid_argument(e.what());
    }
    if (!o.cameras.empty() && rig.plant != nullptr) {
      std::vector<session::CameraDescription> chosen;
      try {
        chosen = session::chooseCameras(rig.robot.cameras, o.cameras, rig.robot.name);
      } catch (const session::SpecError& e) {
        // Named as the Python argument, not the command line's option.
        const std::string text = e.what();
        throw std::invalid_argument(text.rfind("--camera ", 0) == 0 ? "cameras: " + text.substr(9)
                                                                    : text);
      }
      cameras = std::make_unique<SimCameraFeed>(*rig.plant, run->loop(), chosen);
    }
  }

  static session::Rig build(const SimRobotOptions& o) {
    try {
      return session::buildRig(rigSpec(o));
    } catch (const session::SpecError& e) {
      throw std::invalid_argument(e.what());
    }
  }

  SimRobotOptions options;
  session::Rig rig;
  RobotInfo info;
  std::unique_ptr<session::RunSession> run;
  std::unique_ptr<SimCameraFeed> cameras;  // after the run: gone before its loop
  bool started = false;
  bool stopped = false;
};

SimRobot::SimRobot(const SimRobotOptions& options) : impl_(std::make_unique<Impl>(options)) {}

SimRobot::~SimRobot() { stop(); }

void SimRobot::start() {
  Impl& i = *impl_;
  if (i.started) return;
  i.run->start();
  i.started = true;
}

void SimRobot::stop() {
  Impl& i = *impl_;
  if (!i.started || i.stopped) return;
  i.run->requestStop("stop");
  i.run->finish();
  i.stopped = true;
}

bool SimRobot::running() const { return impl_->started && impl_->run->loop().running(); }

bool SimRobot::faulted() const {
  loop::TickRecord record;
  return impl_->run->loop().latestState(record) > 0 && (record.flags & loop::kLoopFlagFault) != 0;
}

double SimRobot::time() const {
  loop::TickRecord record;
  return impl_->run->loop().latestState(record) > 0 ? record.t : 0.0;
}

std::string SimRobot::summary() const {
  const Impl& i = *impl_;
  nlohmann::json result = {{"robot", i.rig.robot.name},  {"namespace", i.options.ns},
                           {"domain", i.options.domain}, {"ticks", i.run->loop().ticks()},
                           {"time_s", time()},           {"faulted", faulted()}};
  loop::TickRecord record;
  if (i.run->loop().latestState(record) > 0)
    if (nlohmann::json gripper = session::gripperSummary(record); !gripper.is_null())
      result["gripper"] = gripper;
  if (i.stopped) {  // the loop's and the bridge's statistics are only final once stopped
    const session::RunReport& report = i.run->finish();
    nlohmann::json faults = nlohmann::json::array();
    for (const session::FaultReport& f : report.faults)
      faults.push_back({{"reason", f.reason}, {"t", f.t}, {"detail", f.detail}});
    result["faults"] = faults;
    result["overruns"] = report.statistics->overruns;
    result["dds"] = report.dds;
  }
  return result.dump();
}

const RobotInfo& SimRobot::info() const { return impl_->info; }
const SimRobotOptions& SimRobot::options() const { return impl_->options; }
SimCameraFeed* SimRobot::cameraFeed() const { return impl_->cameras.get(); }

}  // namespace crisp::python
