// Built-in target patterns of `crisp run --demo NAME`.
#include <algorithm>
#include <cmath>
#include <random>

#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/target_schedule.hpp"

namespace crisp::loop {
namespace {

// The closed paths: an offset from the start at a phase, and the period of one loop.
struct DemoPath {
  double period;
  Vector3d (*offset)(double phase);
};

bool findPath(const std::string& name, DemoPath& path) {
  if (name == "figure-eight") {
    // Lemniscate of Gerono: 0.1 m wide (y), 0.05 m high (z), through the start.
    path = {8.0, [](double phase) {
              return Vector3d(0.0, 0.05 * std::sin(phase), 0.025 * std::sin(2.0 * phase));
            }};
    return true;
  }
  if (name == "circle") {
    // 0.05 m radius in the y-z plane, passing through the start at phase 0.
    path = {6.0, [](double phase) {
              return Vector3d(0.0, 0.05 * std::sin(phase), 0.05 * (std::cos(phase) - 1.0));
            }};
    return true;
  }
  return false;
}

Transform poseOnPath(const DemoPath& path, const Transform& start, double t) {
  Transform pose = start;
  pose.translation += path.offset(2.0 * M_PI * t / path.period);
  return pose;
}

// A closed path around the start, sampled at rate_hz and held; one loop per period.
TargetSchedule sampledLoop(const Transform& start, double rate_hz, const DemoPath& path) {
  std::vector<ScheduledTarget> samples;
  const int count = std::max(1, static_cast<int>(std::floor(path.period * rate_hz + 1e-9)));
  for (int k = 0; k < count; ++k) {
    const double t = k / rate_hz;
    samples.push_back(ScheduledTarget::poseAt(t, poseOnPath(path, start, t)));
  }
  return TargetSchedule(std::move(samples), path.period);
}

std::string knownDemos() {
  std::string known;
  for (const std::string& demo : demoNames()) known += (known.empty() ? "" : ", ") + demo;
  return known;
}

}  // namespace

Transform demoPathPose(const std::string& name, const Transform& start, double t) {
  DemoPath path{};
  if (!findPath(name, path))
    throw TargetError("'" + name + "' is not a path demo; paths: figure-eight, circle");
  return poseOnPath(path, start, t);
}

TargetSchedule demoChunkSchedule(const std::string& name, const Transform& start,
                                 const ChunkPolicyOptions& options) {
  DemoPath path{};
  if (!findPath(name, path))
    throw TargetError("'" + name + "' is not a path demo; paths: figure-eight, circle");
  if (!(options.rate_hz > 0.0) || options.points < 1 || options.points > kMaxTrajectoryPoints ||
      !(options.point_dt > 0.0) || !(options.latency_min_s >= 0.0) ||
      !(options.latency_max_s >= options.latency_min_s) || !(options.duration_s > 0.0))
    throw TargetError("chunk policy: rate > 0, 1 to " + std::to_string(kMaxTrajectoryPoints) +
                      " points, point_dt > 0, 0 <= latency min <= max, duration > 0");
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> latency(options.latency_min_s, options.latency_max_s);
  std::vector<ScheduledTarget> samples;
  for (int k = 0;; ++k) {
    const double stamp = k / options.rate_hz;
    const double arrival = stamp + latency(rng);
    if (arrival > options.duration_s) break;
    auto chunk = std::make_shared<TargetTrajectory>();
    chunk->space = TrajectorySpace::kPose;
    chunk->has_stamp = true;
    chunk->stamp = stamp;
    chunk->size = options.points;
    for (int i = 0; i < options.points; ++i) {
      TrajectoryPoint& point = chunk->points[static_cast<std::size_t>(i)];
      point.t = i * options.point_dt;
      point.pose = poseOnPath(path, start, stamp + point.t);
    }
    ScheduledTarget sample;
    sample.t = arrival;
    sample.trajectory = std::move(chunk);
    samples.push_back(std::move(sample));
  }
  // Latencies reorder arrivals as a network does: the loop drops a chunk older than the one in
  // force.
  std::stable_sort(samples.begin(), samples.end(),
                   [](const ScheduledTarget& a, const ScheduledTarget& b) { return a.t < b.t; });
  return TargetSchedule(std::move(samples));
}

std::vector<std::string> demoNames() { return {"figure-eight", "circle", "step"}; }

TargetSchedule demoSchedule(const std::string& name, const Transform& start, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw TargetError("demo target rate must be > 0 Hz");
  if (DemoPath path{}; findPath(name, path)) return sampledLoop(start, rate_hz, path);
  if (name == "step") {
    // 1 s at rest, then 3 s at the offset pose and 3 s back, repeating every 6 s.
    ScheduledTarget rest = ScheduledTarget::poseAt(0.0, start);
    ScheduledTarget offset = rest;
    offset.t = 1.0;
    offset.pose.translation += Vector3d(0.05, -0.05, 0.05);
    offset.pose.rotation = so3Exp(Vector3d(0.0, 0.0, 0.2)) * start.rotation;
    ScheduledTarget back = rest;
    back.t = 4.0;
    return TargetSchedule({rest, offset, back}, 6.0);
  }
  throw TargetError("unknown demo '" + name + "'; known demos: " + knownDemos());
}

}  // namespace crisp::loop
