// A campaign case in this process: the robot's default preset in the real loop
// (free-running, as `crisp run --fast`) on the MuJoCo plant behind a FaultInjectingBackend,
// target lines handled at their ticks through the `--targets -` parser, the log written by
// the LogWriter of `crisp run` and read back.
#include <filesystem>
#include <memory>

#include "crisp/control/controller.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/log_writer.hpp"
#include "crisp/loop/target_stream.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "fault_campaign.hpp"
#include "live_parameters.hpp"
#include "log_audit.hpp"
#include "robot_plant.hpp"

namespace crisp::cli {

FaultObservation runLoopCase(const FaultCase& fault_case, const CampaignContext& context,
                             const Model& model) {
  const RobotDescription& robot = context.robot;
  const int n = model.dof();
  if (static_cast<int>(robot.home.size()) != n || robot.mjcf_path.empty() ||
      robot.preset_path.empty())
    throw std::runtime_error("robot " + robot.name +
                             " needs a home, a MuJoCo model and shipped presets");
  const VectorX home = Eigen::Map<const Eigen::VectorXd>(robot.home.data(), n);
  const presets::LoadedPreset preset =
      presets::loadRobotPreset(std::filesystem::path(robot.preset_path).parent_path().string(),
                               "cartesian_impedance", model);
  sim::PlantOptions plant_options =
      robotPlantOptions(robot, model, home, 1.0 / kCampaignRateHz, true);
  plant_options.free_running = true;
  sim::MujocoPlant plant(robot.mjcf_path, model, plant_options);
  loop::FaultInjectingBackend backend(plant, fault_case.injection);
  control::Controller controller;
  controller.configure(model, preset.parameters);
  loop::ControllerLaw law(controller);

  loop::LoopConfig config;
  config.rate_hz = kCampaignRateHz;
  config.max_ticks = fault_case.ticks;
  config.safety = robotSafetyConfig(robot, model);
  config.stop_after_fault_s = 0.2;
  config.log_capacity = 1u << 14;
  config.wait_for_log_space = true;  // free-running: nothing may be dropped
  loop::ControlLoop loop(model, backend, law, config);

  const std::string log_path =
      (std::filesystem::path(context.work_directory) / (fault_case.name + ".csv")).string();
  loop::LogWriter writer(log_path, n, *loop.logRing());
  // Parameters as `crisp run` applies them: onto a copy of the preset, then published.
  presets::LoadedPreset live = preset;
  const loop::TargetStream::ParameterSetter set_parameter = liveParameterSetter(live, model, loop);
  // Its parser only, on this thread; no reader thread.
  loop::TargetStream stream(-1, "campaign", loop, set_parameter);

  loop::BackendState initial;
  initial.q = home;
  initial.qd = VectorX::Zero(n);
  backend.start(initial);
  writer.start();
  const std::vector<StreamLine>& lines = fault_case.lines;
  if (!lines.empty()) backend.holdAt(lines.front().tick);
  loop.start();
  std::string stream_error;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!backend.waitHeld(loop, lines[i].tick)) break;
    const std::string problem = stream.handleLine(lines[i].line, static_cast<int>(i + 1));
    if (!problem.empty() && stream_error.empty()) {
      stream_error = problem;
      loop.requestFault();  // what the stream's reader does with an invalid line
    }
    if (i + 1 < lines.size()) backend.holdAt(lines[i + 1].tick);
    backend.release();
  }
  loop.join();
  backend.stop();

  FaultObservation o;
  const loop::LoopStatistics& stats = loop.statistics();
  o.ticks = stats.ticks;
  o.ring_drops = stats.ring_drops;
  o.log_rows = writer.finish();
  const LogAudit audit = auditLog(log_path);
  o.log_ticks_contiguous = audit.readable && audit.ticks_contiguous && audit.rows == o.log_rows;
  const auto inject = static_cast<std::int64_t>(fault_case.inject_tick);
  if (stats.faulted()) {
    const loop::FaultEvent& f = stats.faults[0];
    o.response = FaultResponse::kSafeState;
    o.ticks_to_response = static_cast<std::int64_t>(f.tick) - inject;
    o.reason = loop::faultReasonName(f.reason);
    o.text = loop::describeFault(f, model, config.safety.joint_limit_margin);
    if (!stream_error.empty()) o.text += " (" + stream_error + ")";
    // The log shows the safe state from the fault's tick on.
    if (audit.first_fault_tick != static_cast<std::int64_t>(f.tick))
      o.error = "the log's first safe-state row is not the fault's tick";
  } else if (audit.first_hold_tick >= 0) {
    o.response = FaultResponse::kHold;
    o.ticks_to_response = audit.first_hold_tick - inject;
    for (int k = 0; k < loop::kTargetKinds; ++k)
      if (stats.watchdog_events[k] > 0)
        o.text += std::string(o.text.empty() ? "" : ", ") +
                  loop::targetKindName(static_cast<loop::TargetKind>(k)) + " target held";
  }
  o.counters["torque_clamped_ticks"] = static_cast<double>(audit.torque_clamped_rows);
  o.counters["error_clipped_ticks"] = static_cast<double>(audit.error_clipped_rows);
  o.counters["max_torque_step_nm"] = stats.max_torque_step;
  o.counters["tracking_position_max_m"] = stats.tracking.position_max;
  std::filesystem::remove(log_path);
  return o;
}

}  // namespace crisp::cli
