// crisp bench controllers: the distribution of one Controller::update() over many ticks
// at random states, for the reference configurations of the original CRISP controllers
// (FR3 values of reference/crisp-controllers.md) and a `full` one with every term on.
// The configurations are built here, independent of the preset files.
// Then the tracking part (bench_tracking.hpp): the shipped presets in the loop on the
// MuJoCo plant, stepping through random targets, and the policy case.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "bench_plot.hpp"
#include "bench_tracking.hpp"
#include "command.hpp"
#include "crisp/algorithms/algorithms.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/session/robot_catalog.hpp"
#include "robot_options.hpp"

namespace crisp::cli {
namespace {

using control::ControllerParameters;

struct BenchConfiguration {
  std::string name;
  ControllerParameters parameters;
  bool full = false;  // targets also carry a stiffness target and the state a measured wrench
};

void setTaskGains(ControllerParameters& p, double k_pos, double k_rot, double d_pos, double d_rot) {
  p.task.stiffness << k_pos, k_pos, k_pos, k_rot, k_rot, k_rot;
  p.task.damping << d_pos, d_pos, d_pos, d_rot, d_rot, d_rot;
}

// The original's FR3 configurations; robots whose firmware compensates gravity (Franka)
// leave use_gravity_compensation off, as their configurations do.
std::vector<BenchConfiguration> benchConfigurations(const Model& model,
                                                    const session::RobotDescription& robot) {
  const int n = model.dof();
  const bool gravity = !robot.firmware_gravity_compensation;
  std::vector<BenchConfiguration> configurations;

  ControllerParameters p = control::defaultParameters(model);
  setTaskGains(p, 0, 0, 0, 0);
  p.nullspace.stiffness.setZero();
  p.nullspace.damping.setZero();
  p.nullspace.projector = control::NullspaceProjector::kNone;
  p.use_friction = p.use_coriolis_compensation = true;
  p.use_gravity_compensation = gravity;
  configurations.push_back({"gravity_compensation", p});

  p = control::defaultParameters(model);
  setTaskGains(p, 600, 30, 60, 10);
  p.nullspace.stiffness.setConstant(5.0);
  p.use_friction = p.use_coriolis_compensation = true;
  p.use_gravity_compensation = gravity;
  configurations.push_back({"cartesian_impedance", p});

  p = control::defaultParameters(model);
  setTaskGains(p, 2500, 200, 100, 10);
  p.task.error_clip << 0.01, 0.01, 0.01, 0.08, 0.08, 0.08;
  p.task.limit_error = true;
  p.nullspace.stiffness.setConstant(5.0);
  p.use_friction = p.use_coriolis_compensation = true;
  p.use_gravity_compensation = gravity;
  configurations.push_back({"clipped_cartesian_impedance", p});

  p = control::defaultParameters(model);
  setTaskGains(p, 1000, 1000, 100, 100);
  p.use_operational_space = true;
  p.nullspace.stiffness.setConstant(5.0);
  p.use_friction = p.use_coriolis_compensation = true;
  p.use_gravity_compensation = gravity;
  configurations.push_back({"operational_space", p});

  p = control::defaultParameters(model);
  setTaskGains(p, 0, 0, 0, 0);
  p.nullspace.projector = control::NullspaceProjector::kNone;
  const double stiffness[7] = {75, 75, 40, 40, 40, 25, 25};
  const double damping[7] = {15, 15, 8, 8, 8, 5, 5};
  for (int i = 0; i < n; ++i) {
    p.nullspace.stiffness[i] = stiffness[std::min(i, 6)];
    p.nullspace.damping[i] = damping[std::min(i, 6)];
  }
  p.use_friction = p.use_coriolis_compensation = true;
  p.use_gravity_compensation = gravity;
  configurations.push_back({"joint_impedance", p});

  // Every term and safety stage on: the worst case per tick.
  p = control::defaultParameters(model);
  setTaskGains(p, 1000, 1000, 100, 100);
  p.use_operational_space = true;
  p.nullspace.projector = control::NullspaceProjector::kDynamic;
  p.nullspace.stiffness.setConstant(5.0);
  p.use_friction = p.use_coriolis_compensation = p.use_gravity_compensation = true;
  p.joint_limit_repulsion.enabled = true;
  p.use_target_wrench = true;
  p.task.limit_error = true;
  p.max_delta_tau = 0.5;
  p.limit_torques = true;
  p.filter.target_pose = 0.9;  // every filter on (the original's meaning: previous weight)
  p.filter.q = p.filter.dq = p.filter.q_ref = 0.1;
  p.filter.output_torque = 0.9;
  p.filter.gains = 0.9;
  p.admittance.enabled = true;
  configurations.push_back({"full", p, true});
  return configurations;
}

struct Sample {
  control::RobotState state;
  control::Targets targets;
};

// States within the joint limits (continuous joints within +-pi), velocities within
// +-1 rad/s, targets a few cm and tenths of a radian from the current pose.
std::vector<Sample> randomSamples(const Model& model, int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Data data(model);
  const int n = model.dof();
  std::vector<Sample> samples(count);
  for (Sample& s : samples) {
    s.state.q.resize(n);
    s.state.qd.resize(n);
    s.targets.q.resize(n);
    for (int i = 0; i < n; ++i) {
      const JointLimits& l = model.joints[i].limits;
      const double lo = l.continuous ? -M_PI : l.lower, hi = l.continuous ? M_PI : l.upper;
      s.state.q[i] = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
      s.state.qd[i] = unit(rng);
      s.targets.q[i] = lo + (hi - lo) * 0.5 * (unit(rng) + 1.0);
    }
    s.state.has_wrench = true;
    for (int a = 0; a < 6; ++a) s.state.wrench[a] = 5.0 * unit(rng);
    const Transform pose = framePose(model, data, s.state.q, model.end_effector);
    const Vector3d turn(0.3 * unit(rng), 0.3 * unit(rng), 0.3 * unit(rng));
    s.targets.pose.rotation = Eigen::AngleAxisd(turn.norm(), turn.normalized()) * pose.rotation;
    s.targets.pose.translation =
        pose.translation + Vector3d(0.05 * unit(rng), 0.05 * unit(rng), 0.05 * unit(rng));
    for (int a = 0; a < 6; ++a) s.targets.wrench[a] = unit(rng);
    s.targets.stiffness = (Vector6() << 800, 800, 800, 50, 50, 50).finished().asDiagonal();
  }
  return samples;
}

struct Distribution {
  double p50, p99, p999, max;
};

Distribution distribution(std::vector<double>& ns) {
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double quantile) {
    const std::size_t index =
        std::min(ns.size() - 1, static_cast<std::size_t>(quantile * ns.size()));
    return ns[index];
  };
  return {at(0.5), at(0.99), at(0.999), ns.back()};
}

// The presets of the tracking part: the paper's Figure 2 controllers.
const std::vector<std::string> kTrackingPresets = {"operational_space", "cartesian_impedance",
                                                   "clipped_cartesian_impedance"};
// The policy case's controller: the default of `crisp run`.
const char* const kPolicyPreset = "cartesian_impedance";
const double kPolicyRates[] = {10.0, 30.0};
// The chunked policy case's controllers, with crisp.feedforward on.
const char* const kChunkPresets[] = {"cartesian_impedance", "operational_space"};

struct BenchControllersOptions {
  session::RobotSelection robot;
  int ticks = 100000;
  bool json = false;
  bool timing_only = false;
  bool tracking_only = false;
  TrackingBenchOptions tracking;
  std::string plot;
};

nlohmann::json benchTiming(const Model& model, const session::RobotDescription& robot, int ticks,
                           bool print) {
  std::mt19937 rng(13);
  constexpr int kSamples = 1024;
  std::vector<Sample> samples = randomSamples(model, kSamples, rng);
  const std::vector<BenchConfiguration> configurations = benchConfigurations(model, robot);

  if (print) {
    fmt::print("bench controllers {}: ns per update() over {} ticks at {} random states\n",
               robot.name, ticks, kSamples);
    fmt::print("  {:<28} {:>8} {:>8} {:>8} {:>8}\n", "configuration", "p50", "p99", "p99.9", "max");
  }
  nlohmann::json results = nlohmann::json::object();
  std::vector<double> ns(ticks);
  for (const BenchConfiguration& configuration : configurations) {
    control::Controller controller;
    controller.configure(model, configuration.parameters);
    controller.reset(samples[0].state);
    for (Sample& s : samples) {
      s.targets.has_stiffness = configuration.full;
      s.state.has_wrench = configuration.full;
    }
    double sink = 0.0;
    for (int k = 0; k < 2000; ++k) {  // warm caches and branch predictors
      const Sample& s = samples[k % kSamples];
      sink += controller.update(s.state, s.targets, 1e-3).tau[0];
    }
    for (int k = 0; k < ticks; ++k) {
      // Targets from another sample than the state: a fresh error every tick.
      const Sample& s = samples[k % kSamples];
      const control::Targets& targets = samples[(k * 7 + 3) % kSamples].targets;
      const auto start = std::chrono::steady_clock::now();
      const control::ControllerOutput& out = controller.update(s.state, targets, 1e-3);
      const auto stop = std::chrono::steady_clock::now();
      sink += out.tau[0];
      ns[k] = std::chrono::duration<double, std::nano>(stop - start).count();
    }
    if (!std::isfinite(sink)) throw std::runtime_error(configuration.name + ": non-finite torque");
    const Distribution d = distribution(ns);
    results[configuration.name] = {
        {"compute_ns", {{"p50", d.p50}, {"p99", d.p99}, {"p999", d.p999}, {"max", d.max}}}};
    if (print) {
      fmt::print("  {:<28} {:>8.0f} {:>8.0f} {:>8.0f} {:>8.0f}\n", configuration.name, d.p50, d.p99,
                 d.p999, d.max);
    }
  }
  return results;
}

nlohmann::json faultJson(const std::string& fault) {
  return fault.empty() ? nlohmann::json(nullptr) : nlohmann::json(fault);
}

// Adds "tracking", "policy" and "tracking_setup" to result; prints the tables unless json.
void benchTracking(const Model& model, const session::RobotDescription& robot,
                   const BenchControllersOptions& options, nlohmann::json& result) {
  const TrackingBenchOptions& o = options.tracking;
  if (robot.preset_path.empty() || static_cast<int>(robot.home.size()) != model.dof())
    throw UsageError(
        "the tracking part needs a robot with shipped presets and a home "
        "(--robot NAME); give --timing-only for " +
        robot.name);
  if (robot.mjcf_path.empty())
    throw UsageError("the tracking part needs a MuJoCo model of " + robot.name +
                     ": give --mjcf FILE, or --timing-only");
  Data data(model);
  const Transform home_pose =
      framePose(model, data, Eigen::Map<const Eigen::VectorXd>(robot.home.data(), model.dof()),
                model.end_effector);
  const std::vector<Transform> targets = randomTargets(home_pose, o);
  const auto wall_start = std::chrono::steady_clock::now();

  std::vector<PresetTracking> presets;
  for (const std::string& preset : kTrackingPresets)
    presets.push_back(benchPresetTracking(robot, preset, targets, o));
  std::vector<PolicyTracking> policies;
  for (double rate : kPolicyRates)
    policies.push_back(benchPolicyTracking(robot, kPolicyPreset, rate, o));
  std::vector<ChunkTracking> chunked;
  for (const char* preset : kChunkPresets) chunked.push_back(benchChunkTracking(robot, preset, o));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  nlohmann::json tracking = nlohmann::json::object();
  for (const PresetTracking& p : presets) {
    tracking[p.preset] = {{"steady_state_position_error_m", p.meanSteadyPosition()},
                          {"steady_state_position_error_max_m", p.maxSteadyPosition()},
                          {"steady_state_rotation_error_rad", p.meanSteadyRotation()},
                          {"steady_state_rotation_error_max_rad", p.maxSteadyRotation()},
                          {"settling_time_s", p.meanSettlingTime()},
                          {"settling_time_max_s", p.maxSettlingTime()},
                          {"unsettled_steps", p.unsettledSteps()},
                          {"overshoot_m", p.maxOvershoot()},
                          {"max_torque_rate_nm_per_tick", p.max_torque_rate},
                          {"max_delta_tau_nm_per_tick", p.max_delta_tau},
                          {"steps", static_cast<int>(p.steps.size())},
                          {"fault", faultJson(p.fault)}};
  }
  nlohmann::json policy = nlohmann::json::object();
  for (const PolicyTracking& p : policies) {
    policy[fmt::format("{:g}hz", p.rate_hz)] = {{"position_rms_m", p.position_rms_m},
                                                {"position_max_m", p.position_max_m},
                                                {"rotation_rms_rad", p.rotation_rms_rad},
                                                {"max_torque_rate_nm_per_tick", p.max_torque_rate},
                                                {"max_delta_tau_nm_per_tick", p.max_delta_tau},
                                                {"preset", p.preset},
                                                {"fault", faultJson(p.fault)}};
  }
  nlohmann::json chunks = nlohmann::json::object();
  for (const ChunkTracking& c : chunked)
    chunks[c.preset] = {{"position_rms_m", c.position_rms_m},
                        {"position_max_m", c.position_max_m},
                        {"max_torque_step_nm", c.max_torque_step},
                        {"reference_velocity_jump_m_s", c.reference_velocity_jump_m_s},
                        {"points_skipped", c.points_skipped},
                        {"fault", faultJson(c.fault)}};
  policy["chunks"] = chunks;
  double largest_step = 0.0;
  for (const PresetTracking& p : presets)
    for (const StepResult& s : p.steps) largest_step = std::max(largest_step, s.step_m);
  result["tracking"] = tracking;
  result["policy"] = policy;
  result["tracking_setup"] = {{"targets", o.targets},
                              {"hold_s", o.hold_s},
                              {"seed", o.seed},
                              {"policy_duration_s", o.policy_duration_s},
                              {"wall_time_s", wall_s}};

  std::vector<double> target_times;
  for (int i = 0; i < o.targets; ++i) target_times.push_back(o.initial_hold_s + i * o.hold_s);
  if (!options.plot.empty())
    writeTrackingPlotSvg(options.plot, presets, target_times,
                         fmt::format("crisp bench controllers {}: {} random targets held {:g} s "
                                     "(seed {}), MuJoCo",
                                     robot.name, o.targets, o.hold_s, o.seed));
  if (options.json) return;

  fmt::print(
      "\nbench controllers {} tracking: {} random targets (up to {:g} m, {:g} rad from home), "
      "each held {:g} s, seed {}\n",
      robot.name, o.targets, o.max_distance_m, o.max_angle_rad, o.hold_s, o.seed);
  fmt::print("  {:<28} {:>9} {:>9} {:>10} {:>9} {:>9} {:>9} {:>9}\n", "preset", "ss_pos_mm",
             "max_mm", "ss_rot_rad", "settle_s", "max_s", "over_mm", "dtau_max");
  for (const PresetTracking& p : presets) {
    fmt::print("  {:<28} {:>9.3f} {:>9.3f} {:>10.4f} {:>9.3f} {:>9.3f} {:>9.2f} {:>9.3f}{}{}\n",
               p.preset, p.meanSteadyPosition() * 1e3, p.maxSteadyPosition() * 1e3,
               p.meanSteadyRotation(), p.meanSettlingTime(), p.maxSettlingTime(),
               p.maxOvershoot() * 1e3, p.max_torque_rate,
               p.unsettledSteps() > 0 ? fmt::format("  ({} unsettled)", p.unsettledSteps()) : "",
               p.fault.empty() ? "" : "  FAULT " + p.fault);
  }
  fmt::print(
      "  (steps up to {:.1f} mm; ss: mean over the last {:g} s of each hold, max over the "
      "targets; dtau_max in Nm per tick)\n",
      largest_step * 1e3, o.steady_window_s);
  fmt::print("\nbench controllers {} policy: figure-eight, sampled and held, {} for {:g} s\n",
             robot.name, kPolicyPreset, o.policy_duration_s);
  fmt::print("  {:<10} {:>12} {:>12} {:>14} {:>9}\n", "targets", "pos_rms_mm", "pos_max_mm",
             "rot_rms_rad", "dtau_max");
  for (const PolicyTracking& p : policies)
    fmt::print("  {:<10} {:>12.3f} {:>12.3f} {:>14.4f} {:>9.3f}{}\n",
               fmt::format("{:g} Hz", p.rate_hz), p.position_rms_m * 1e3, p.position_max_m * 1e3,
               p.rotation_rms_rad, p.max_torque_rate, p.fault.empty() ? "" : "  FAULT " + p.fault);
  fmt::print(
      "\nbench controllers {} chunked policy: figure-eight in chunks of 16 points at 10 Hz, "
      "50-150 ms late, crisp.feedforward on, error against the path after 1 s\n",
      robot.name);
  fmt::print("  {:<22} {:>12} {:>12} {:>9} {:>14}\n", "preset", "pos_rms_mm", "pos_max_mm",
             "dtau_max", "v_ref_jump_m_s");
  for (const ChunkTracking& c : chunked)
    fmt::print("  {:<22} {:>12.3f} {:>12.3f} {:>9.3f} {:>14.5f}{}\n", c.preset,
               c.position_rms_m * 1e3, c.position_max_m * 1e3, c.max_torque_step,
               c.reference_velocity_jump_m_s, c.fault.empty() ? "" : "  FAULT " + c.fault);
  fmt::print("  ({:.1f} s wall for the tracking part)\n", wall_s);
  if (!options.plot.empty()) fmt::print("  plot: {}\n", options.plot);
}

}  // namespace

void addBenchControllersCommand(CLI::App& bench, int& exit_code) {
  auto* command = bench.add_subcommand(
      "controllers",
      "Time of one controller update (p50, p99, p99.9, max) per configuration; tracking of "
      "random targets and of a policy's figure-eight per preset in the MuJoCo loop");
  auto options = std::make_shared<BenchControllersOptions>();
  addRobotOptions(*command, options->robot);
  command->add_option("--ticks", options->ticks, "Timed ticks per configuration (default 100000)")
      ->check(CLI::Range(1000, 100000000));
  command->add_flag("--json", options->json, "Machine-readable output");
  auto* timing_only =
      command->add_flag("--timing-only", options->timing_only, "Only the update() timing part");
  auto* tracking_only = command->add_flag("--tracking-only", options->tracking_only,
                                          "Only the tracking and policy parts");
  timing_only->excludes(tracking_only);
  TrackingBenchOptions& t = options->tracking;
  command->add_option("--targets", t.targets, "Tracking: random targets (default 8)")
      ->check(CLI::Range(1, 1000));
  command->add_option("--hold", t.hold_s, "Tracking: seconds each target is held (default 3)")
      ->check(CLI::Range(1.0, 60.0));
  command->add_option("--seed", t.seed, "Tracking: seed of the random targets (default 1)");
  command
      ->add_option("--policy-duration", t.policy_duration_s,
                   "Policy case: seconds of figure-eight per rate (default 16)")
      ->check(CLI::Range(1.0, 600.0));
  command->add_option("--plot", options->plot,
                      "Tracking: write the error-against-time figure as an SVG file");
  command->callback([options, &exit_code] {
    const session::RobotDescription robot = options->robot.resolve();
    const Model model = robot.loadModel();
    nlohmann::json result = {{"robot", robot.name}};
    if (!options->tracking_only)
      result["controllers"] = benchTiming(model, robot, options->ticks, !options->json);
    if (!options->timing_only) benchTracking(model, robot, *options, result);
    if (options->json) printJson(result);
    exit_code = 0;
  });
}

}  // namespace crisp::cli
