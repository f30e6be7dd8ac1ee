// crisp bench grasp: the scripted pick-and-place (crisp run --demo pick-and-place) on the
// table-cube scene over randomized cube poses: approach, descend, close, lift, hold 2 s,
// carry, place, open. A trial succeeds when the cube's bottom is at least 5 cm above the
// table at the end of the hold with the gripper's verdict "held", and the cube then rests
// within 1 cm of the place target. Measured per trial: the grasp force at the end of the
// hold, how far the cube slipped in the hand during the hold, the simulated time and the
// wall time.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "command.hpp"
#include "crisp/session/pick_and_place_run.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/run_session.hpp"
#include "median.hpp"
#include "pick_and_place_summary.hpp"
#include "robot_options.hpp"
#include "video_options.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;

struct BenchGraspOptions {
  session::RobotSelection robot;
  int trials = 20;
  unsigned seed = 1;
  double rate = 1000.0;
  double target_rate = 100.0;
  bool json = false;
  bool no_progress = false;
  VideoOptions video;  // every trial, one after another, in one file
};

struct Trial {
  unsigned seed = 0;
  session::PickAndPlaceReport report;
  double cube_x = 0.0, cube_y = 0.0, cube_yaw = 0.0;  // where the cube started
  double sim_s = 0.0, wall_s = 0.0;
  std::string fault;
  nlohmann::json video;  // this trial's part of --video
};

Trial runTrial(const BenchGraspOptions& o, unsigned seed,
               const std::optional<session::VideoChoice>& video) {
  session::RigSpec spec;
  spec.robot = o.robot.resolve();
  spec.rate_hz = o.rate;
  spec.free_running = true;
  spec.sim.scene = "table-cube";
  spec.sim.seed = seed;
  session::Rig rig = session::buildRig(spec);
  Trial trial;
  trial.seed = seed;
  const Transform& cube = rig.plant->sceneObjects().cube_initial;
  trial.cube_x = cube.translation.x();
  trial.cube_y = cube.translation.y();
  trial.cube_yaw = std::atan2(cube.rotation(1, 0), cube.rotation(0, 0));
  session::SessionConfig config;
  config.command = "bench grasp";
  config.stop_after_fault_s = 0.0;
  config.targets.demo = session::kPickAndPlaceDemo;
  config.targets.demo_rate_hz = o.target_rate;
  config.video = video;
  const auto begin = std::chrono::steady_clock::now();
  session::RunSession run(rig, config);
  run.start();
  const session::RunReport& report = run.finish();
  trial.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  trial.sim_s = static_cast<double>(report.statistics->ticks) / o.rate;
  if (!report.faults.empty())
    trial.fault = report.faults[0].reason + ": " + report.faults[0].detail;
  if (report.pick_and_place) trial.report = *report.pick_and_place;
  trial.video = report.video;
  if (!trial.fault.empty()) trial.report.success = false;
  return trial;
}

int benchGrasp(BenchGraspOptions o) {
  if (o.robot.robot.empty() && o.robot.urdf.empty()) o.robot.robot = "fr3";
  if (o.trials < 1 || o.trials > 1000) throw UsageError("--trials must be within 1..1000");
  if (!(o.rate >= 100.0 && o.rate <= 10000.0))
    throw UsageError("--rate must be within 100..10000 Hz");
  if (!(o.target_rate > 0.0 && o.target_rate <= o.rate))
    throw UsageError("--target-rate must be within (0, --rate] Hz");
  const bool progress = !o.json && !o.no_progress && isatty(STDERR_FILENO);
  // One file for every trial (each continues after the last frame of the one before).
  std::optional<session::VideoChoice> video = videoChoice(o.video);
  session::CameraDescription video_camera;
  if (video) {
    video_camera = session::videoCamera(*video, o.robot.resolve().cameras, o.robot.resolve().name);
    video->file = std::make_shared<session::VideoFile>(video->path, video_camera.width,
                                                       video_camera.height, video_camera.fps);
  }
  std::vector<Trial> trials;
  for (int i = 0; i < o.trials; ++i) {
    if (progress) fmt::print(stderr, "\rcrisp bench grasp: trial {}/{}", i + 1, o.trials);
    trials.push_back(runTrial(o, o.seed + static_cast<unsigned>(i), video));
  }
  if (progress) fmt::print(stderr, "\n");
  json video_summary = nullptr;
  bool video_failed = false;
  if (video) {
    std::uint64_t dropped = 0, render_failures = 0;
    for (const Trial& t : trials) {
      dropped += t.video.value("dropped", std::uint64_t{0});
      render_failures += t.video.value("render_failures", std::uint64_t{0});
    }
    video->file->finish();
    const std::string& error = video->file->error();
    video_failed = !error.empty() || render_failures > 0;
    video_summary = {{"path", video->path},
                     {"camera", video_camera.name},
                     {"width", video_camera.width},
                     {"height", video_camera.height},
                     {"fps", video_camera.fps},
                     {"frames", video->file->frames()},
                     {"dropped", dropped},
                     {"render_failures", render_failures},
                     {"error", error.empty() ? json(nullptr) : json(error)}};
  }

  int successes = 0;
  double slip_max = 0.0;
  std::vector<double> forces, trial_s, wall_s;
  json rows = json::array();
  for (const Trial& t : trials) {
    const session::PickAndPlaceReport& r = t.report;
    successes += r.success ? 1 : 0;
    if (r.held) {
      slip_max = std::max(slip_max, r.slip_mm);
      forces.push_back(r.grasp_force_n);
    }
    trial_s.push_back(t.sim_s);
    wall_s.push_back(t.wall_s);
    // The run summary's pick_and_place keys, and the trial's own.
    json row = pickAndPlaceJson(r);
    row["seed"] = t.seed;
    row["cube"] = {{"x_m", t.cube_x}, {"y_m", t.cube_y}, {"yaw_rad", t.cube_yaw}};
    row["trial_s"] = t.sim_s;
    row["wall_s"] = t.wall_s;
    row["fault"] = t.fault.empty() ? json(nullptr) : json(t.fault);
    rows.push_back(std::move(row));
  }
  json result = {{"robot", o.robot.resolve().name},
                 {"trials", o.trials},
                 {"successes", successes},
                 {"success_rate", static_cast<double>(successes) / o.trials},
                 {"slip_mm_max", slip_max},
                 {"grasp_force_n", median(forces)},
                 {"trial_s", median(trial_s)},
                 {"wall_s", median(wall_s)},
                 {"seed", o.seed},
                 {"lifted_above_m", session::kLiftedAbove},
                 {"placed_within_m", session::kPlacedWithin},
                 {"per_trial", rows}};
  if (video) result["video"] = video_summary;
  if (o.json) {
    printJson(result);
  } else {
    fmt::print("crisp bench grasp: {} pick-and-place on table-cube, {} trials (seeds {}..{})\n",
               result["robot"].get<std::string>(), o.trials, o.seed,
               o.seed + static_cast<unsigned>(o.trials) - 1);
    fmt::print(
        "  seed  cube x,y (m)    yaw (deg)  verdict  lift (m)  slip (mm)  force (N)  "
        "placed (mm)\n");
    for (const Trial& t : trials) {
      const session::PickAndPlaceReport& r = t.report;
      fmt::print(
          "  {:>4}  {:+.3f},{:+.3f}  {:>9.1f}  {:<7}  {:>8.3f}  {:>9.2f}  {:>9.1f}  {:>11.1f}{}\n",
          t.seed, t.cube_x, t.cube_y, t.cube_yaw * 180.0 / M_PI, r.success ? "ok" : "FAILED",
          r.lift_m, r.slip_mm, r.grasp_force_n, r.place_error_m * 1e3,
          t.fault.empty() ? "" : "  " + t.fault);
    }
    fmt::print(
        "  success {}/{} ({:.0f} %), slip max {:.2f} mm, grasp force median {:.1f} N, "
        "trial {:.2f} s simulated (median), {:.2f} s wall\n",
        successes, o.trials, 100.0 * successes / o.trials, slip_max, median(forces),
        median(trial_s), median(wall_s));
    if (video) printVideoSummary(video_summary);
  }
  return video_failed ? kExitFailure : 0;
}

}  // namespace

void addBenchGraspCommand(CLI::App& bench, int& exit_code) {
  auto options = std::make_shared<BenchGraspOptions>();
  auto* command = bench.add_subcommand(
      "grasp", "Pick-and-place on the simulated table-cube scene over randomized cube poses");
  addRobotOptions(*command, options->robot);  // default: --robot fr3
  command->add_option("--trials", options->trials, "Number of cube poses (default 20)");
  command->add_option("--seed", options->seed,
                      "Seed of the first trial's cube pose; trial i uses seed + i (default 1)");
  command->add_option("--rate", options->rate, "Loop rate (Hz, default 1000)");
  command->add_option("--target-rate", options->target_rate,
                      "Rate at which the script's targets are sampled (Hz, default 100)");
  command->add_flag("--json", options->json, "Print the result as one JSON object");
  command->add_flag("--no-progress", options->no_progress, "No progress line on a terminal");
  addVideoOptions(*command, options->video);
  command->callback([options, &exit_code] { exit_code = benchGrasp(*options); });
}

}  // namespace crisp::cli
