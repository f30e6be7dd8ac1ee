// Target trajectories end to end: the loop, the CRISP controller with shipped presets and the
// MuJoCo plant. A policy's chunks of the figure-eight (16 points at 10 Hz, each computed at its
// stamp and delivered 50 to 150 ms later) are tracked to the path itself; the reference never
// jumps at a switch; a stale or bad chunk changes nothing; an interpolated script follows its
// samples; past the last point the watchdog holds as for a held target.
#include <gtest/gtest.h>

#include <cmath>

#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/target_stream.hpp"
#include "sim_loop_support.hpp"

namespace crisp::loop {
namespace {

struct PathTracking {
  double rms = 0.0;  // m, against the path at the tick's time
  double max = 0.0;
  double max_torque_step = 0.0;
  double reference_velocity_jump = 0.0;
  LoopStatistics statistics;
};

// Runs the preset on the chunk schedule (or another) and measures against the figure-eight;
// the first second (the approach from rest) is left out.
PathTracking trackFigureEight(const std::string& preset, bool feedforward,
                              const TargetSchedule* schedule = nullptr, double duration = 8.0) {
  test::SimLoop sim(preset);
  control::ControllerParameters p = sim.preset.parameters;
  p.feedforward.enabled = feedforward;
  sim.controller.setParameters(p);
  ChunkPolicyOptions chunks;
  chunks.duration_s = duration;
  const Transform start = sim.homePose();
  const TargetSchedule chunked = demoChunkSchedule("figure-eight", start, chunks);
  sim.config.schedule = schedule != nullptr ? schedule : &chunked;
  sim.config.max_ticks = static_cast<std::uint64_t>(duration * 1000);
  ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
  const std::vector<TickRecord> records = sim.run(loop);
  PathTracking result;
  double sum_sq = 0.0;
  int samples = 0;
  for (const TickRecord& r : records) {
    if (r.t < 1.0) continue;
    const Vector3d path = demoPathPose("figure-eight", start, r.t).translation;
    const double error =
        (Vector3d(r.ee_position[0], r.ee_position[1], r.ee_position[2]) - path).norm();
    sum_sq += error * error;
    result.max = std::max(result.max, error);
    ++samples;
  }
  result.rms = std::sqrt(sum_sq / samples);
  result.statistics = loop.statistics();
  result.max_torque_step = result.statistics.max_torque_step;
  result.reference_velocity_jump = result.statistics.reference_velocity_jump_max;
  return result;
}

TEST(LoopTrajectory, ChunksWithFeedForwardTrackThePathWithinHalfAMillimetre) {
  for (const std::string preset : {"cartesian_impedance", "operational_space"}) {
    const PathTracking on = trackFigureEight(preset, true);
    const PathTracking off = trackFigureEight(preset, false);
    std::printf(
        "%s: feed-forward on rms %.3f mm max %.3f mm, step %.3f Nm, jump %.5f m/s; "
        "off rms %.3f mm\n",
        preset.c_str(), on.rms * 1e3, on.max * 1e3, on.max_torque_step, on.reference_velocity_jump,
        off.rms * 1e3);
    EXPECT_LT(on.rms, 0.5e-3) << preset;
    EXPECT_LT(on.rms, off.rms) << preset;  // the damping no longer pulls against the motion
    EXPECT_FALSE(on.statistics.faulted()) << preset;
    // The reference is continuous: at a switch its velocity moves by at most what the
    // acceleration bound allows in one tick (2 m/s^2 x 1 ms).
    EXPECT_LE(on.reference_velocity_jump, 0.002 + 1e-9) << preset;
    EXPECT_GT(on.statistics.trajectory_points_skipped, 0u);  // latency: past points skipped
  }
}

// The same policy as JSON lines, each chunk one {"trajectory": ...} line handled at its arrival
// (on the loop thread here, so that the run is repeatable): the stream's parsing, checks and
// publishing end to end.
TEST(LoopTrajectory, ChunksAsJsonLinesTrackThePath) {
  test::SimLoop sim("cartesian_impedance");
  control::ControllerParameters p = sim.preset.parameters;
  p.feedforward.enabled = true;
  sim.controller.setParameters(p);
  ChunkPolicyOptions chunks;
  chunks.duration_s = 6.0;
  const Transform start = sim.homePose();
  const TargetSchedule policy = demoChunkSchedule("figure-eight", start, chunks);
  std::vector<std::pair<double, std::string>> lines;
  for (const ScheduledTarget& arrival : policy.samples()) {
    const TargetTrajectory& chunk = *arrival.trajectory;
    std::string line =
        "{\"trajectory\": {\"stamp\": " + std::to_string(chunk.stamp) + ", \"points\": [";
    for (int i = 0; i < chunk.size; ++i) {
      const TrajectoryPoint& point = chunk.points[static_cast<std::size_t>(i)];
      const Eigen::Quaterniond q(point.pose.rotation);
      char text[256];
      std::snprintf(text, sizeof text,
                    "%s{\"t\": %.17g, \"pose\": [%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g]}",
                    i ? ", " : "", point.t, point.pose.translation.x(), point.pose.translation.y(),
                    point.pose.translation.z(), q.x(), q.y(), q.z(), q.w());
      line += text;
    }
    lines.emplace_back(arrival.t, line + "]}}");
  }
  sim.config.max_ticks = 6000;
  ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
  TargetStream stream(-1, "stdin", loop);
  std::size_t next = 0;
  std::string first_error;
  sim.backend->on_read = [&](long tick, BackendState&) {
    const double t = static_cast<double>(tick) * 1e-3;
    for (; next < lines.size() && lines[next].first <= t; ++next) {
      const std::string error = stream.handleLine(lines[next].second, static_cast<int>(next + 1));
      if (!error.empty() && first_error.empty()) first_error = error;
    }
  };
  const std::vector<TickRecord> records = sim.run(loop);
  EXPECT_EQ(first_error, "");
  double sum_sq = 0.0;
  int n = 0;
  for (const TickRecord& r : records) {
    if (r.t < 1.0) continue;
    sum_sq += (Vector3d(r.ee_position[0], r.ee_position[1], r.ee_position[2]) -
               demoPathPose("figure-eight", start, r.t).translation)
                  .squaredNorm();
    ++n;
  }
  const double rms = std::sqrt(sum_sq / n);
  std::printf("chunks as JSON lines: %.3f mm rms from the path\n", rms * 1e3);
  EXPECT_LT(rms, 0.5e-3);
  EXPECT_GT(loop.statistics().targets_received[static_cast<int>(TargetKind::kTrajectory)], 50u);
}

TEST(LoopTrajectory, AnInterpolatedScriptFollowsItsSamplesInsteadOfHoldingThem) {
  test::SimLoop probe("cartesian_impedance");
  const TargetSchedule held = demoSchedule("figure-eight", probe.homePose(), 10.0);
  const auto run = [&](bool interpolate) {
    test::SimLoop sim("cartesian_impedance");
    control::ControllerParameters p = sim.preset.parameters;
    p.trajectory.interpolate_timed_targets = interpolate;
    p.feedforward.enabled = interpolate;
    sim.controller.setParameters(p);
    sim.config.schedule = &held;
    sim.config.max_ticks = 6000;
    ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
    const std::vector<TickRecord> records = sim.run(loop);
    double sum_sq = 0.0;
    int n = 0;
    for (const TickRecord& r : records) {
      if (r.t < 1.0) continue;
      const Vector3d path = demoPathPose("figure-eight", probe.homePose(), r.t).translation;
      sum_sq +=
          (Vector3d(r.ee_position[0], r.ee_position[1], r.ee_position[2]) - path).squaredNorm();
      ++n;
    }
    return std::sqrt(sum_sq / n);
  };
  const double held_rms = run(false), interpolated_rms = run(true);
  std::printf("10 Hz script: held %.3f mm, interpolated %.3f mm rms from the path\n",
              held_rms * 1e3, interpolated_rms * 1e3);
  EXPECT_LT(interpolated_rms, 0.5e-3);
  EXPECT_LT(interpolated_rms, 0.25 * held_rms);
}

// crisp.feedforward.held_target_velocity: single pose targets streaming at 50 Hz along y at
// 2 cm/s give the reference twist (0.02, 0, 0 ...) in y while they come, none three intervals
// after the last; without the key, none at all.
TEST(LoopTrajectory, AHeldTargetStreamGetsItsVelocityOnlyWhenThePresetAsks) {
  for (const bool estimate : {true, false}) {
    test::SimLoop sim("cartesian_impedance");
    control::ControllerParameters p = sim.preset.parameters;
    p.feedforward.held_target_velocity = estimate;
    p.feedforward.enabled = true;
    sim.controller.setParameters(p);
    sim.config.max_ticks = 1500;
    ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
    TargetPublisher writer = loop.claimTargets("test", TargetKind::kPose);
    const Transform start = sim.homePose();
    sim.backend->on_read = [&](long tick, BackendState&) {
      if (tick >= 100 && tick <= 1000 && tick % 20 == 0) {
        Transform pose = start;
        pose.translation.y() += 0.02 * static_cast<double>(tick - 100) * 1e-3;
        writer.publishPose(pose);
      }
    };
    const std::vector<TickRecord> records = sim.run(loop);
    ASSERT_EQ(records.size(), 1500u);
    for (const std::size_t k : {500u, 777u, 990u}) {
      EXPECT_NEAR(records[k].reference_twist[1], estimate ? 0.02 : 0.0, 1e-9) << k;
      EXPECT_NEAR(records[k].reference_twist[0], 0.0, 1e-12) << k;
    }
    EXPECT_EQ(records[1100].reference_twist[1], 0.0);  // 100 ms after the last: at rest
  }
}

// A trajectory's writer stops: the reference holds its last point, then the watchdog holds
// the measured pose (as for a silent pose target), and a stale chunk (older stamp) is dropped.
TEST(LoopTrajectory, PastTheLastPointTheWatchdogHoldsAndStaleChunksAreDropped) {
  test::SimLoop sim("cartesian_impedance");
  sim.config.max_ticks = 3000;
  ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
  TargetPublisher writer = loop.claimTargets("test", TargetKind::kTrajectory);
  const Transform start = sim.homePose();
  TargetTrajectory chunk;
  chunk.has_stamp = true;
  chunk.stamp = 0.1;
  chunk.size = 4;
  for (int i = 0; i < 4; ++i) {
    chunk.points[static_cast<std::size_t>(i)].t = 0.1 * (i + 1);
    chunk.points[static_cast<std::size_t>(i)].pose =
        demoPathPose("figure-eight", start, 0.5 * (i + 1));
  }
  TargetTrajectory stale = chunk;
  stale.stamp = 0.05;
  for (int i = 0; i < 4; ++i)
    stale.points[static_cast<std::size_t>(i)].pose.translation.x() += 0.05;
  TargetTrajectory bad = chunk;
  bad.stamp = 0.2;
  bad.points[2].t = bad.points[1].t;  // not increasing: refused by the loop's own check
  sim.backend->on_read = [&](long tick, BackendState&) {
    if (tick == 100) writer.publishTrajectory(chunk);
    if (tick == 200) writer.publishTrajectory(stale);
    if (tick == 250) writer.publishTrajectory(bad);
  };
  const std::vector<TickRecord> records = sim.run(loop);
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.targets_received[static_cast<int>(TargetKind::kTrajectory)], 1u);
  EXPECT_EQ(s.trajectories_stale, 1u);
  EXPECT_EQ(s.trajectories_refused, 1u);
  EXPECT_EQ(s.watchdog_events[static_cast<int>(TargetKind::kTrajectory)], 1u);
  // At 0.5 s the last point; held to 1.0 s (0.5 s timeout), then the measured pose.
  const Vector3d last = chunk.points[3].pose.translation;
  const auto target = [](const TickRecord& r) {
    return Vector3d(r.target_position[0], r.target_position[1], r.target_position[2]);
  };
  EXPECT_LT((target(records[700]) - last).norm(), 1e-12);
  EXPECT_TRUE(records[700].flags & kLoopFlagTrajectory);
  EXPECT_FALSE(records[700].flags & kLoopFlagWatchdogTrajectory);
  EXPECT_TRUE(records[1200].flags & kLoopFlagWatchdogTrajectory);
  EXPECT_FALSE(records[1200].flags & kLoopFlagTrajectory);
  const Vector3d measured(records[1001].ee_position[0], records[1001].ee_position[1],
                          records[1001].ee_position[2]);
  EXPECT_LT((target(records[1200]) - measured).norm(), 1e-3);
  EXPECT_LT((target(records[1200]) - last).norm(), 2e-3);  // the arm was there already
}

}  // namespace
}  // namespace crisp::loop
