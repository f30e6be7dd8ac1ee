// crisp bench cameras: what the simulator's cameras cost and what they do to the loop. Each of
// the robot's cameras at 224x224 and 640x480 rendered (mjr_render and the read-back, as the
// recorder and the video do) as fast as one thread goes, alone and beside a running real-time
// loop (figure-eight on the table-cube scene), with the loop's wake-up latency, compute time and
// overruns in each case and without cameras; then the goal: two 224x224 cameras at 30 fps
// recorded in real time with no sample lost; and the --fast throughput of episodes with those
// cameras, as simulated seconds per wall second.
#include <fmt/core.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "command.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/run_session.hpp"
#include "crisp/sim/camera_renderer.hpp"
#include "crisp/sim/offscreen_gl.hpp"
#include "median.hpp"
#include "robot_options.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// The renderers' thread yields to the loop's, as the recorder's and the video's do.
constexpr int kRenderNice = 10;
constexpr double kKeptPaceS = 0.5;

struct BenchCamerasOptions {
  session::RobotSelection robot;
  double duration = 3.0;        // s of real-time loop per case
  int frames = 60;              // frames per camera rendered alone
  double goal_duration = 10.0;  // s of the recorded episode of the goal
  double fast_duration = 5.0;   // simulated s of the --fast episode
  bool realtime = false;
  bool json = false;
};

struct Size {
  int width, height;
};
constexpr Size kSizes[] = {{224, 224}, {640, 480}};

json percentiles(const loop::LatencyHistogram& histogram) {
  const loop::LatencyHistogram::Summary s = histogram.summary();
  return {{"p50", s.p50_us}, {"p99", s.p99_us}, {"p999", s.p999_us}, {"max", s.max_us}};
}

json loopFigures(const loop::LoopStatistics& s) {
  return {{"ticks", s.ticks},
          {"wakeup_latency_us", percentiles(s.wakeup_latency)},
          {"compute_us", percentiles(s.compute_time)},
          {"overruns", s.overruns},
          {"missed_ticks", s.missed_ticks}};
}

session::Rig tableRig(const BenchCamerasOptions& o, bool fast) {
  session::RigSpec spec;
  spec.robot = o.robot.resolve();
  spec.free_running = fast;
  spec.sim.scene = "table-cube";  // what the cameras are aimed at
  return session::buildRig(spec);
}

session::SessionConfig figureEight(const BenchCamerasOptions& o, double duration) {
  session::SessionConfig config;
  config.command = "bench cameras";
  config.duration_s = duration;
  config.targets.demo = "figure-eight";
  config.realtime.mode = o.realtime ? loop::RealtimeMode::kTry : loop::RealtimeMode::kOff;
  return config;
}

// Frame times of one renderer: ms per frame (median) and frames per second (frames over the
// time they took together).
struct FrameTimes {
  std::vector<double> ms;
  double total_s = 0.0;
  json toJson() const {
    return {{"frames", ms.size()},
            {"ms_per_frame", median(ms)},
            {"fps", total_s > 0.0 ? static_cast<double>(ms.size()) / total_s : 0.0}};
  }
};

// Renders `record` (pose, render, read back) once, timed.
double renderOnce(sim::CameraRenderer& renderer, const loop::TickRecord& record,
                  std::vector<std::uint8_t>& rgb) {
  const auto begin = Clock::now();
  renderer.pose(record);
  if (!renderer.render(0, rgb.data()))
    throw std::runtime_error("crisp bench cameras: the GL context could not be made current");
  return std::chrono::duration<double, std::milli>(Clock::now() - begin).count();
}

// A camera alone: `frames` frames of the arm at home, a joint turning a little each frame.
FrameTimes renderAlone(const BenchCamerasOptions& o, const session::Rig& rig,
                       const std::string& camera, Size size) {
  sim::CameraRenderer renderer(*rig.plant, {{camera, size.width, size.height}});
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * size.width * size.height);
  loop::TickRecord record;
  record.dof = rig.model->dof();
  for (int i = 0; i < record.dof; ++i) record.q[i] = rig.home[i];
  renderOnce(renderer, record, rgb);  // the first frame compiles shaders and uploads meshes
  FrameTimes times;
  for (int k = 0; k < o.frames; ++k) {
    record.q[0] = rig.home[0] + 0.2 * std::sin(0.1 * k);
    times.ms.push_back(renderOnce(renderer, record, rgb));
    times.total_s += times.ms.back() * 1e-3;
  }
  renderer.release();
  return times;
}

// A camera rendered flat out on a thread of its own (nice 10) from the loop's newest state,
// beside a real-time loop drawing a figure eight.
json renderWithLoop(const BenchCamerasOptions& o, const std::string& camera, Size size) {
  session::Rig rig = tableRig(o, false);
  sim::CameraRenderer renderer(*rig.plant, {{camera, size.width, size.height}});
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * size.width * size.height);
  {
    // Shaders compiled and meshes uploaded before the loop starts (as alone: not timed).
    loop::TickRecord home;
    home.dof = rig.model->dof();
    for (int i = 0; i < home.dof; ++i) home.q[i] = rig.home[i];
    renderOnce(renderer, home, rgb);
    renderer.release();
  }
  session::RunSession run(rig, figureEight(o, o.duration));
  std::atomic<bool> done{false};
  FrameTimes times;
  run.start();
  std::thread render([&] {
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kRenderNice);
    loop::TickRecord record;
    while (!done.load() && run.loop().latestState(record) == 0) std::this_thread::yield();
    while (!done.load()) {
      run.loop().latestState(record);
      times.ms.push_back(renderOnce(renderer, record, rgb));
      times.total_s += times.ms.back() * 1e-3;
    }
    renderer.release();
  });
  while (run.supervise()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  done = true;
  render.join();
  json figures = times.toJson();
  figures["loop"] = loopFigures(*run.finish().statistics);
  return figures;
}

json baselineLoop(const BenchCamerasOptions& o) {
  session::Rig rig = tableRig(o, false);
  session::RunSession run(rig, figureEight(o, o.duration));
  run.start();
  while (run.supervise()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return loopFigures(*run.finish().statistics);
}

// One episode of `seconds` recorded at 30 fps (cameras: NAME:WxH specs), the run stopping when
// it is saved; its recording summary, loop figures and wall time.
json recordEpisode(const BenchCamerasOptions& o, bool fast, double seconds,
                   const std::vector<std::string>& cameras, const fs::path& dir) {
  session::Rig rig = tableRig(o, fast);
  // The loop ends 0.1 s after the episode's last sample: a recorder that keeps pace has saved it
  // by then (and quit the run), one that is behind still renders the samples in the ring.
  session::SessionConfig config = figureEight(o, seconds + 0.1);
  config.recording.directory = dir.string();
  config.recording.fps = 30.0;
  config.recording.episode_length = seconds;
  config.recording.episodes = 1;
  config.recording.cameras = cameras;
  session::RunSession run(rig, config);
  const auto begin = Clock::now();
  run.start();
  while (run.supervise()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const auto loop_ended = Clock::now();
  const session::RunReport& report = run.finish();
  const auto end = Clock::now();
  const double wall = std::chrono::duration<double>(end - begin).count();
  const json& r = report.recording;
  const double simulated = static_cast<double>(report.statistics->ticks) / rig.rate_hz;
  json episode = {{"cameras", cameras},
                  {"fps", 30.0},
                  {"episode_s", seconds},
                  {"samples_expected", r["samples_expected"]},
                  {"samples_written", r["samples_written"]},
                  {"samples_lost", r["samples_lost"]},
                  {"frames_failed", r["frames_failed"]},
                  {"episodes_saved", r["episodes_saved"]},
                  {"episodes_lost", r["episodes_lost"].size()},
                  {"simulated_s", simulated},
                  {"wall_s", wall},
                  {"simulated_s_per_wall_s", wall > 0.0 ? simulated / wall : 0.0},
                  // How far the recorder (rendering each sample) was behind when the loop ended:
                  // the samples waiting in the ring (4096 of them) then.
                  {"recorder_behind_s", std::chrono::duration<double>(end - loop_ended).count()}};
  if (!fast) episode["loop"] = loopFigures(*report.statistics);
  return episode;
}

std::string loopLine(const json& l) {
  return fmt::format(
      "wake-up p50 {:.0f} p99 {:.0f} max {:.0f} us, compute p50 {:.0f} p99 {:.0f} "
      "us, overruns {}",
      l["wakeup_latency_us"]["p50"].get<double>(), l["wakeup_latency_us"]["p99"].get<double>(),
      l["wakeup_latency_us"]["max"].get<double>(), l["compute_us"]["p50"].get<double>(),
      l["compute_us"]["p99"].get<double>(), l["overruns"].get<std::uint64_t>());
}

int benchCameras(BenchCamerasOptions o) {
  if (o.robot.robot.empty() && o.robot.urdf.empty()) o.robot.robot = "fr3";
  if (!(o.duration >= 0.1 && o.duration <= 600.0))
    throw UsageError("--duration must be within 0.1..600 s");
  if (o.frames < 1 || o.frames > 10000) throw UsageError("--frames must be within 1..10000");
  if (!(o.goal_duration >= 0.1 && o.goal_duration <= 600.0))
    throw UsageError("--goal-duration must be within 0.1..600 s");
  if (!(o.fast_duration >= 0.1 && o.fast_duration <= 600.0))
    throw UsageError("--fast-duration must be within 0.1..600 s");
  const session::RobotDescription robot = o.robot.resolve();
  if (robot.cameras.size() < 2)
    throw UsageError("--robot " + robot.name + ": the goal needs two cameras, the robot has " +
                     std::to_string(robot.cameras.size()) + " (crisp info lists them)");
  const auto progress = [&](const std::string& what) {
    if (!o.json && isatty(STDERR_FILENO))
      fmt::print(stderr, "\rcrisp bench cameras: {}\x1b[K", what);
  };

  json result = {{"robot", robot.name},
                 {"renderer", sim::offscreenGlKind()},
                 {"realtime", o.realtime},
                 {"duration_s", o.duration}};
  progress("the loop without cameras");
  result["baseline"] = baselineLoop(o);
  json cameras = json::array();
  {
    const session::Rig rig = tableRig(o, false);
    for (const Size size : kSizes)
      for (const session::CameraDescription& camera : robot.cameras) {
        progress(fmt::format("{} at {}x{}", camera.name, size.width, size.height));
        json row = {{"camera", camera.name}, {"width", size.width}, {"height", size.height}};
        row["alone"] = renderAlone(o, rig, camera.name, size).toJson();
        row["with_loop"] = renderWithLoop(o, camera.name, size);
        cameras.push_back(row);
      }
  }
  result["cameras"] = cameras;

  const fs::path dir =
      fs::temp_directory_path() / ("crisp_bench_cameras_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::vector<std::string> two = {robot.cameras[0].name + ":224x224",
                                        robot.cameras[1].name + ":224x224"};
  progress("the goal: two 224x224 cameras at 30 fps in real time");
  json goal = recordEpisode(o, false, o.goal_duration, two, dir);
  goal["met"] = goal["samples_lost"] == 0 && goal["frames_failed"] == 0 &&
                goal["episodes_lost"] == 0 && goal["episodes_saved"] == 1;
  // Zero lost can also mean the ring held what the renderer had not reached yet: it kept pace
  // when it was done within half a second of the loop (the file's last write included).
  goal["kept_pace"] = goal["recorder_behind_s"].get<double>() <= kKeptPaceS;
  result["goal"] = goal;
  progress("--fast episodes");
  json fast = recordEpisode(o, true, o.fast_duration, two, dir);
  fast["without_cameras_simulated_s_per_wall_s"] =
      recordEpisode(o, true, o.fast_duration, {}, dir)["simulated_s_per_wall_s"];
  result["fast"] = fast;
  fs::remove_all(dir);
  progress("");
  if (!o.json && isatty(STDERR_FILENO)) fmt::print(stderr, "\r");

  if (o.json) {
    printJson(result);
  } else {
    fmt::print("crisp bench cameras: {} on the table-cube scene, rendered with {}{}\n", robot.name,
               sim::offscreenGlKind(), o.realtime ? ", loop with --realtime" : "");
    fmt::print("  loop without cameras ({} s, figure-eight): {}\n", o.duration,
               loopLine(result["baseline"]));
    fmt::print(
        "  camera   size      alone: ms/frame   fps    with the loop: ms/frame   fps   loop\n");
    for (const json& row : cameras) {
      const json& a = row["alone"];
      const json& w = row["with_loop"];
      fmt::print("  {:<7}  {:>3}x{:<3}  {:>16.2f}  {:>5.1f}  {:>23.2f}  {:>5.1f}   {}\n",
                 row["camera"].get<std::string>(), row["width"].get<int>(),
                 row["height"].get<int>(), a["ms_per_frame"].get<double>(), a["fps"].get<double>(),
                 w["ms_per_frame"].get<double>(), w["fps"].get<double>(), loopLine(w["loop"]));
    }
    fmt::print(
        "  goal: {} at 30 fps, {} s in real time: {} of {} samples written, {} lost, {} frames "
        "failed: {}\n        the recorder finished {:.2f} s after the loop ({}); {}\n",
        fmt::format("{} and {}", two[0], two[1]), o.goal_duration,
        goal["samples_written"].get<std::uint64_t>(), goal["samples_expected"].get<std::uint64_t>(),
        goal["samples_lost"].get<std::uint64_t>(), goal["frames_failed"].get<std::uint64_t>(),
        goal["met"].get<bool>() ? "met" : "NOT met", goal["recorder_behind_s"].get<double>(),
        goal["kept_pace"].get<bool>() ? "kept pace" : "behind: the ring held the samples",
        loopLine(goal["loop"]));
    fmt::print(
        "  --fast episode of {} s with both cameras: {:.2f} simulated s per wall s ({:.2f} "
        "without cameras)\n",
        o.fast_duration, fast["simulated_s_per_wall_s"].get<double>(),
        fast["without_cameras_simulated_s_per_wall_s"].get<double>());
  }
  return goal["met"].get<bool>() ? 0 : kExitFailure;
}

}  // namespace

void addBenchCamerasCommand(CLI::App& bench, int& exit_code) {
  auto options = std::make_shared<BenchCamerasOptions>();
  auto* command = bench.add_subcommand(
      "cameras",
      "Render time of the simulator's cameras, alone and beside the loop, and the loop's timing");
  addRobotOptions(*command, options->robot);  // default: --robot fr3
  command->add_option("--duration", options->duration,
                      "Seconds of real-time loop per case (default 3)");
  command->add_option("--frames", options->frames,
                      "Frames per camera and size rendered alone (default 60)");
  command->add_option("--goal-duration", options->goal_duration,
                      "Seconds of the goal's episode, two 224x224 cameras at 30 fps (default 10)");
  command->add_option("--fast-duration", options->fast_duration,
                      "Simulated seconds of the --fast episode (default 5)");
  command->add_flag("--realtime", options->realtime,
                    "Run the loops with SCHED_FIFO and mlockall (as crisp run --realtime)");
  command->add_flag("--json", options->json, "Print the results as one JSON object");
  command->callback([options, &exit_code] { exit_code = benchCameras(*options); });
}

}  // namespace crisp::cli
