// Action chunks on the wire: the loop closed on the MuJoCo plant (paced at 1 kHz), its
// RobotBridge, and a policy written here from the message definitions (the generated C types
// and Cyclone's C API, not crisp's RobotClient), on loopback. The policy stamps each chunk with
// the joint_states stamp it was computed from (the tick's own time on CLOCK_REALTIME): the robot
// skips what latency made past. Waits are on messages; the bounds are for a loaded machine.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/dds/participant.hpp"
#include "crisp/dds/robot_bridge.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "firmware_loop/loop/sim_loop_support.hpp"
#include "nav_msgs.h"
#include "sensor_msgs.h"
#include "trajectory_msgs.h"

namespace crisp::dds {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kWaitS = 60.0;

DdsConfig isolatedConfig(const std::string& name) {
  DdsConfig config;
  config.domain = 1 + static_cast<int>((getpid() * 13 + 71) % 200);
  config.ns = name + "_" + std::to_string(getpid());
  return config;
}

std::int64_t nanoseconds(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}
builtin_interfaces_msg_dds__Time_ timeOf(std::int64_t ns) {
  return {static_cast<std::int32_t>(ns / 1'000'000'000),
          static_cast<std::uint32_t>(ns % 1'000'000'000)};
}

// A policy's side of the robot: joint_states in, chunks out, by their DDS names.
class PolicyClient {
 public:
  explicit PolicyClient(const DdsConfig& config) : participant_(config) {
    const std::string root = "rt/" + config.ns + "/";
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    const dds_entity_t path =
        dds_create_topic(participant_.entity(), &nav_msgs_msg_dds__Path__desc,
                         (root + "target_pose_path").c_str(), nullptr, nullptr);
    const dds_entity_t joints =
        dds_create_topic(participant_.entity(), &trajectory_msgs_msg_dds__JointTrajectory__desc,
                         (root + "target_joint_trajectory").c_str(), nullptr, nullptr);
    const dds_entity_t states =
        dds_create_topic(participant_.entity(), &sensor_msgs_msg_dds__JointState__desc,
                         (root + "joint_states").c_str(), nullptr, nullptr);
    path_ = dds_create_writer(participant_.entity(), path, qos, nullptr);
    joints_ = dds_create_writer(participant_.entity(), joints, qos, nullptr);
    states_ = dds_create_reader(participant_.entity(), states, qos, nullptr);
    dds_delete_qos(qos);
    if (path < 0 || joints < 0 || states < 0 || path_ < 0 || joints_ < 0 || states_ < 0)
      throw std::runtime_error("test client: DDS refused an entity");
  }

  bool heard() const {
    for (dds_entity_t w : {path_, joints_}) {
      dds_publication_matched_status_t matched{};
      dds_get_publication_matched_status(w, &matched);
      if (matched.current_count == 0) return false;
    }
    return true;
  }

  struct State {
    std::int64_t stamp_ns = 0;
    VectorX q;
  };
  // Every joint_states taken since the last call (keep-last 1: the newest of each burst).
  std::vector<State> take() {
    std::vector<State> states;
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info{};
      const dds_return_t n = dds_take(states_, samples, &info, 1, 1);
      if (n <= 0) break;
      if (info.valid_data) {
        const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(samples[0]);
        State s{nanoseconds(m->header.stamp), VectorX(m->position._length)};
        for (std::uint32_t i = 0; i < m->position._length; ++i) s.q[i] = m->position._buffer[i];
        states.push_back(s);
      }
      dds_return_loan(states_, samples, n);
    }
    return states;
  }

  // A nav_msgs/Path stamped `stamp_ns`, its poses stamped dt apart from it on.
  void sendPath(std::int64_t stamp_ns, const std::vector<Transform>& poses, double dt) {
    char frame[] = "base";
    std::vector<geometry_msgs_msg_dds__PoseStamped_> stamped(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Quaterniond q(poses[i].rotation);
      stamped[i].header.stamp =
          timeOf(stamp_ns + static_cast<std::int64_t>(std::llround(i * dt * 1e9)));
      stamped[i].header.frame_id = frame;
      stamped[i].pose.position = {poses[i].translation.x(), poses[i].translation.y(),
                                  poses[i].translation.z()};
      stamped[i].pose.orientation = {q.x(), q.y(), q.z(), q.w()};
    }
    nav_msgs_msg_dds__Path_ m{};
    m.header.stamp = timeOf(stamp_ns);
    m.header.frame_id = frame;
    m.poses._length = m.poses._maximum = static_cast<std::uint32_t>(stamped.size());
    m.poses._buffer = stamped.data();
    ASSERT_GE(dds_write(path_, &m), 0);
  }

  // A trajectory_msgs/JointTrajectory: names (possibly reordered), one row of positions per
  // point, times after the stamp.
  void sendJoints(std::int64_t stamp_ns, std::vector<std::string> names,
                  std::vector<std::vector<double>> positions, const std::vector<double>& times) {
    std::vector<char*> name_pointers;
    for (std::string& n : names) name_pointers.push_back(n.data());
    std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> points(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
      points[i].positions._length = points[i].positions._maximum =
          static_cast<std::uint32_t>(positions[i].size());
      points[i].positions._buffer = positions[i].data();
      const std::int64_t ns = std::llround(times[i] * 1e9);
      points[i].time_from_start = {static_cast<std::int32_t>(ns / 1'000'000'000),
                                   static_cast<std::uint32_t>(ns % 1'000'000'000)};
    }
    char frame[] = "";
    trajectory_msgs_msg_dds__JointTrajectory_ m{};
    m.header.stamp = timeOf(stamp_ns);
    m.header.frame_id = frame;
    m.joint_names._length = m.joint_names._maximum =
        static_cast<std::uint32_t>(name_pointers.size());
    m.joint_names._buffer = name_pointers.data();
    m.points._length = m.points._maximum = static_cast<std::uint32_t>(points.size());
    m.points._buffer = points.data();
    ASSERT_GE(dds_write(joints_, &m), 0);
    ASSERT_EQ(dds_wait_for_acks(joints_, DDS_SECS(60)), DDS_RETCODE_OK);
  }

 private:
  Participant participant_;
  dds_entity_t path_ = 0, joints_ = 0, states_ = 0;
};

struct Robot {
  test::SimLoop sim;
  std::unique_ptr<loop::ControlLoop> loop;
  std::unique_ptr<RobotBridge> bridge;

  Robot(const DdsConfig& dds, const std::string& preset) : sim(preset, test::fr3Home(), true) {
    control::ControllerParameters p = sim.preset.parameters;
    p.feedforward.enabled = true;  // crisp.feedforward.enabled
    sim.controller.setParameters(p);
    loop = std::make_unique<loop::ControlLoop>(sim.model, *sim.backend, *sim.law, sim.config);
    BridgeConfig config;
    config.dds = dds;
    config.report_to_stderr = false;
    config.pose_rate_hz = 0.0;
    bridge = std::make_unique<RobotBridge>(*loop, config);
    loop->start();
    bridge->start();
  }
  ~Robot() {
    bridge->stop();
    loop->requestStop();
    loop->join();
  }
};

// Until done() (called with each batch of joint_states) says so; false after kWaitS.
bool serve(PolicyClient& client,
           const std::function<bool(const std::vector<PolicyClient::State>&)>& done) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(kWaitS);
  while (Clock::now() < deadline) {
    if (done(client.take())) return true;
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // polling, not a timing
  }
  return false;
}

TEST(DdsTrajectory, ChunkedFigureEightOverAPathTracksWithFeedForward) {
  const DdsConfig dds = isolatedConfig("chunks");
  Robot robot(dds, "cartesian_impedance");
  PolicyClient client(dds);
  const Transform start = robot.sim.homePose();
  Data data(robot.sim.model);
  ASSERT_TRUE(serve(client, [&](const auto& states) { return client.heard() && !states.empty(); }));

  // 16 poses 0.1 s apart from each observation on (the first one past on arrival), a chunk per 0.1
  // s of the robot's clock.
  constexpr double kDuration = 5.0, kSettle = 1.0, kChunkPeriod = 0.1, kDt = 0.1;
  std::int64_t origin_ns = -1, next_chunk_ns = 0;
  double sum_sq = 0.0, max_error = 0.0;
  int samples = 0;
  ASSERT_TRUE(serve(client, [&](const std::vector<PolicyClient::State>& states) {
    for (const PolicyClient::State& s : states) {
      if (origin_ns < 0) origin_ns = next_chunk_ns = s.stamp_ns;
      const double t = 1e-9 * static_cast<double>(s.stamp_ns - origin_ns);
      if (t >= kSettle) {
        const Vector3d at =
            framePose(robot.sim.model, data, s.q, robot.sim.model.end_effector).translation;
        const double error = (at - loop::demoPathPose("figure-eight", start, t).translation).norm();
        sum_sq += error * error;
        max_error = std::max(max_error, error);
        ++samples;
      }
      if (t >= kDuration) return true;
    }
    if (!states.empty() && states.back().stamp_ns >= next_chunk_ns) {
      const PolicyClient::State& observed = states.back();
      const double t = 1e-9 * static_cast<double>(observed.stamp_ns - origin_ns);
      std::vector<Transform> poses;
      for (int i = 0; i < 16; ++i)
        poses.push_back(loop::demoPathPose("figure-eight", start, t + i * kDt));
      client.sendPath(observed.stamp_ns, poses, kDt);
      next_chunk_ns = observed.stamp_ns + static_cast<std::int64_t>(kChunkPeriod * 1e9);
    }
    return false;
  }));
  const double rms = std::sqrt(sum_sq / samples);
  std::printf(
      "DDS chunks (nav_msgs/Path, 16 x 0.1 s at 10 Hz, feed-forward on): rms %.3f mm, "
      "max %.3f mm over %d joint_states\n",
      rms * 1e3, max_error * 1e3, samples);
  robot.bridge->stop();  // statistics final after the stops
  robot.loop->requestStop();
  robot.loop->join();
  const BridgeStatistics& bridge = robot.bridge->statistics();
  const loop::LoopStatistics& s = robot.loop->statistics();
  EXPECT_GT(samples, 100);
  EXPECT_LT(rms, 1.0e-3);  // in the loop (no transport): 0.43 mm
  EXPECT_GE(s.targets_received[static_cast<int>(loop::TargetKind::kTrajectory)], 30u);
  EXPECT_EQ(s.trajectories_refused, 0u);
  EXPECT_GT(s.trajectory_points_skipped, 0u);  // latency: the stamps are honoured
  EXPECT_FALSE(s.faulted());
  for (const TargetTopicStatistics& t : bridge.targets)
    if (t.topic.ends_with("target_pose_path")) {
      EXPECT_EQ(t.invalidTotal(), 0u);
    }
}

TEST(DdsTrajectory, JointChunksAreTakenInAnyJointOrderAndBadOnesRefusedNamingTheField) {
  const DdsConfig dds = isolatedConfig("joints");
  Robot robot(dds, "joint_impedance");
  PolicyClient client(dds);
  std::int64_t stamp = 0;
  ASSERT_TRUE(serve(client, [&](const auto& states) {
    if (!states.empty()) stamp = states.back().stamp_ns;
    return client.heard() && stamp != 0;
  }));
  const Model& model = robot.sim.model;
  std::vector<std::string> reversed;
  for (int j = model.dof() - 1; j >= 0; --j) reversed.push_back(model.joints[j].name);
  // A good chunk, a bad one, a good one: each acknowledged by the robot's reader (which
  // queues a few) before the next, so that none replaces another unread.
  const auto row = [&](double q4_offset) {
    std::vector<double> values;
    for (int j = model.dof() - 1; j >= 0; --j)
      values.push_back(robot.sim.home[j] + (j == 3 ? q4_offset : 0.0));
    return values;
  };
  client.sendJoints(stamp, reversed, {row(0.05), row(0.05)}, {0.5, 1.0});
  client.sendJoints(stamp + 1'000'000, reversed, {row(0.1), row(0.1)},
                    {0.5, 0.5});  // not increasing
  client.sendJoints(stamp + 2'000'000, reversed, {row(0.1), row(0.1)}, {0.5, 1.0});
  const auto trajectories = [&] {
    return robot.loop->statistics()
        .targets_received[static_cast<int>(loop::TargetKind::kTrajectory)];
  };
  // The joint 4 (listed fourth from the end) moves to the last chunk's target.
  double last_q3 = 0.0;
  EXPECT_TRUE(serve(client,
                    [&](const std::vector<PolicyClient::State>& states) {
                      if (!states.empty()) last_q3 = states.back().q[3];
                      return !states.empty() &&
                             std::abs(states.back().q[3] - (robot.sim.home[3] + 0.1)) < 0.02;
                    }))
      << "joint 4 at " << last_q3 << ", its target " << robot.sim.home[3] + 0.1;
  robot.bridge->stop();
  robot.loop->requestStop();
  robot.loop->join();
  EXPECT_GE(trajectories(),
            1u);  // the mailbox keeps the newest: both good ones may come in one tick
  const BridgeStatistics& bridge = robot.bridge->statistics();
  bool found = false;
  for (const TargetTopicStatistics& t : bridge.targets) {
    if (!t.topic.ends_with("target_joint_trajectory")) continue;
    found = true;
    EXPECT_EQ(t.accepted, 2u);
    EXPECT_EQ(t.invalid[static_cast<int>(InvalidReason::kBadTrajectory)], 1u);
    ASSERT_EQ(t.refusals.size(), 1u);
    EXPECT_NE(t.refusals[0].find("points[1].t"), std::string::npos) << t.refusals[0];
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace crisp::dds
