// crisp bench controllers: the distribution of one Controller::update() over many ticks
// at random states, for the reference configurations of the original CRISP controllers
// (FR3 values of reference/crisp-controllers.md) and a `full` one with every term on.
// The configurations are built here, independent of the preset files.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "command.hpp"
#include "crisp/algorithms/algorithms.hpp"
#include "crisp/control/controller.hpp"
#include "robot_catalog.hpp"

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
                                                    const RobotDescription& robot) {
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
  p.filter = {0.1, 0.9, 0.9, 0.9};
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
    s.targets.stiffness << 800, 800, 800, 50, 50, 50;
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

}  // namespace

void addBenchControllersCommand(CLI::App& bench, int& exit_code) {
  auto* command = bench.add_subcommand(
      "controllers", "Time of one controller update (p50, p99, p99.9, max) per configuration");
  struct Options {
    RobotSelection robot;
    int ticks = 100000;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  options->robot.addOptions(*command);
  command->add_option("--ticks", options->ticks, "Timed ticks per configuration (default 100000)")
      ->check(CLI::Range(1000, 100000000));
  command->add_flag("--json", options->json, "Machine-readable output");
  command->callback([options, &exit_code] {
    const RobotDescription robot = options->robot.resolve();
    const Model model = robot.loadModel();
    std::mt19937 rng(13);
    constexpr int kSamples = 1024;
    std::vector<Sample> samples = randomSamples(model, kSamples, rng);
    const std::vector<BenchConfiguration> configurations = benchConfigurations(model, robot);

    if (!options->json) {
      fmt::print("bench controllers {}: ns per update() over {} ticks at {} random states\n",
                 robot.name, options->ticks, kSamples);
      fmt::print("  {:<28} {:>8} {:>8} {:>8} {:>8}\n", "configuration", "p50", "p99", "p99.9",
                 "max");
    }
    nlohmann::json results = nlohmann::json::object();
    std::vector<double> ns(options->ticks);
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
      for (int k = 0; k < options->ticks; ++k) {
        // Targets from another sample than the state: a fresh error every tick.
        const Sample& s = samples[k % kSamples];
        const control::Targets& targets = samples[(k * 7 + 3) % kSamples].targets;
        const auto start = std::chrono::steady_clock::now();
        const control::ControllerOutput& out = controller.update(s.state, targets, 1e-3);
        const auto stop = std::chrono::steady_clock::now();
        sink += out.tau[0];
        ns[k] = std::chrono::duration<double, std::nano>(stop - start).count();
      }
      if (!std::isfinite(sink))
        throw std::runtime_error(configuration.name + ": non-finite torque");
      const Distribution d = distribution(ns);
      results[configuration.name] = {
          {"compute_ns", {{"p50", d.p50}, {"p99", d.p99}, {"p999", d.p999}, {"max", d.max}}}};
      if (!options->json) {
        fmt::print("  {:<28} {:>8.0f} {:>8.0f} {:>8.0f} {:>8.0f}\n", configuration.name, d.p50,
                   d.p99, d.p999, d.max);
      }
    }
    if (options->json) printJson({{"robot", robot.name}, {"controllers", results}});
    exit_code = 0;
  });
}

}  // namespace crisp::cli
