// The gripper on the wire: a loop with a gripper (the analytic finger plant of
// GrippingBackend) and its RobotBridge, and a client written here from the message
// definitions (the generated C types and Cyclone's C API, not crisp's RobotClient), on
// loopback. crisp_py's Gripper speaks these topics: a finger's position (half the opening) on
// gripper/joint_states and in data[0] of gripper/gripper_position_controller/commands.
// Discovery on a loaded machine can take seconds: generous bounds on waiting, assertions on
// what the gripper did.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/dds/participant.hpp"
#include "crisp/dds/robot_bridge.hpp"
#include "crisp/loop/control_loop.hpp"
#include "gripping_backend.hpp"
#include "loop_test_support.hpp"
#include "sensor_msgs.h"
#include "std_msgs.h"

namespace crisp::dds {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kWaitS = 60.0;  // discovery and motion on a loaded machine: a bound, not a goal

DdsConfig isolatedConfig(const std::string& name) {
  DdsConfig config;
  config.domain = 1 + static_cast<int>((getpid() * 17 + 31) % 200);
  config.ns = name + "_" + std::to_string(getpid());
  return config;
}

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

// What a ROS 2 node (crisp_py's Gripper) has: the topics by their DDS names, the messages as
// their IDL makes them.
class TestClient {
 public:
  explicit TestClient(const DdsConfig& config) : participant_(config) {
    const std::string root = "rt/" + config.ns + "/gripper/";
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
    const dds_entity_t commands =
        dds_create_topic(participant_.entity(), &std_msgs_msg_dds__Float64MultiArray__desc,
                         (root + "gripper_position_controller/commands").c_str(), nullptr, nullptr);
    const dds_entity_t states =
        dds_create_topic(participant_.entity(), &sensor_msgs_msg_dds__JointState__desc,
                         (root + "joint_states").c_str(), nullptr, nullptr);
    const dds_entity_t status =
        dds_create_topic(participant_.entity(), &std_msgs_msg_dds__String__desc,
                         (root + "status").c_str(), nullptr, nullptr);
    writer_ = dds_create_writer(participant_.entity(), commands, qos, nullptr);
    states_ = dds_create_reader(participant_.entity(), states, qos, nullptr);
    status_ = dds_create_reader(participant_.entity(), status, qos, nullptr);
    dds_delete_qos(qos);
    if (commands < 0 || states < 0 || status < 0 || writer_ < 0 || states_ < 0 || status_ < 0)
      throw std::runtime_error("test client: DDS refused an entity");
  }

  // A std_msgs/Float64MultiArray with these values (one dimension, as crisp_py sends it).
  void send(std::vector<double> values) {
    char label[] = "";
    std_msgs_msg_dds__MultiArrayDimension_ dimension{label,
                                                     static_cast<std::uint32_t>(values.size()),
                                                     static_cast<std::uint32_t>(values.size())};
    std_msgs_msg_dds__Float64MultiArray_ message{};
    message.layout.dim._length = message.layout.dim._maximum = 1;
    message.layout.dim._buffer = &dimension;
    message.data._length = message.data._maximum = static_cast<std::uint32_t>(values.size());
    message.data._buffer = values.data();
    ASSERT_GE(dds_write(writer_, &message), 0);
  }

  bool commandsHeard() const {
    dds_publication_matched_status_t matched{};
    dds_get_publication_matched_status(writer_, &matched);
    return matched.current_count > 0;
  }

  struct State {
    std::vector<std::string> name;
    std::vector<double> position, velocity, effort;
  };

  // The newest gripper/joint_states (and gripper/status) taken so far.
  const std::optional<State>& state() {
    takeAll(states_, [&](const void* sample) {
      const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(sample);
      State s;
      for (std::uint32_t i = 0; i < m->name._length; ++i) s.name.emplace_back(m->name._buffer[i]);
      s.position.assign(m->position._buffer, m->position._buffer + m->position._length);
      s.velocity.assign(m->velocity._buffer, m->velocity._buffer + m->velocity._length);
      s.effort.assign(m->effort._buffer, m->effort._buffer + m->effort._length);
      state_ = s;
    });
    return state_;
  }
  nlohmann::json status() {
    takeAll(status_, [&](const void* sample) {
      status_json_ =
          nlohmann::json::parse(static_cast<const std_msgs_msg_dds__String_*>(sample)->data);
    });
    return status_json_;
  }

  // Waits (bounded) until the state satisfies done; returns whether it did.
  bool waitFor(const std::function<bool(const State&, const nlohmann::json&)>& done,
               const std::function<void()>& meanwhile = {}) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(kWaitS);
    while (Clock::now() < deadline) {
      if (meanwhile) meanwhile();
      const std::optional<State>& s = state();
      const nlohmann::json j = status();
      if (s && j.is_object() && done(*s, j)) return true;
      sleepMs(20);
    }
    return false;
  }

 private:
  template <class Visit>
  static void takeAll(dds_entity_t reader, Visit&& visit) {
    for (;;) {
      void* samples[1] = {nullptr};
      dds_sample_info_t info{};
      const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
      if (n <= 0) return;
      if (info.valid_data) visit(samples[0]);
      dds_return_loan(reader, samples, n);
    }
  }

  Participant participant_;
  dds_entity_t writer_ = 0, states_ = 0, status_ = 0;
  std::optional<State> state_;
  nlohmann::json status_json_;
};

// The loop (real time, 1 kHz) with the Franka Hand's figures and its bridge.
struct GripperRobot {
  Model model = test::loadFr3();
  test::GrippingBackend backend{200000, false};
  test::FakeLaw law{7};
  loop::LoopConfig loop_config;
  BridgeConfig bridge_config;
  std::unique_ptr<loop::ControlLoop> loop;
  std::unique_ptr<RobotBridge> bridge;

  explicit GripperRobot(const DdsConfig& dds, bool object = false) {
    loop_config.safety.safe_damping = VectorX::Constant(7, 10.0);
    loop_config.gripper = control::GripperParameters{};  // 0 to 0.08 m, 70 N (140 N peak)
    backend.fingers.object = object;
    loop = std::make_unique<loop::ControlLoop>(model, backend, law, loop_config);
    bridge_config.dds = dds;
    bridge_config.report_to_stderr = false;
    bridge_config.pose_rate_hz = 50.0;
    bridge_config.joint_rate_hz = 50.0;
    bridge_config.gripper_joints = {"fr3_finger_joint1", "fr3_finger_joint2"};
    bridge = std::make_unique<RobotBridge>(*loop, bridge_config);
    loop->start();
    bridge->start();
  }
  // The bridge's statistics as the run's summary has them, final.
  nlohmann::json stop() {
    bridge->stop();
    loop->requestStop();
    loop->join();
    return toJson(bridge->statistics());
  }
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(DdsGripper, CommandsMoveTheFingersAndInvalidOnesAreRefusedWithTheReason) {
  const DdsConfig config = isolatedConfig("gripper_commands");
  GripperRobot robot(config);
  TestClient client(config);

  // Open at the start: each finger at half the 0.08 m opening, named as the preset names them.
  ASSERT_TRUE(client.waitFor([](const TestClient::State& s, const nlohmann::json&) {
    return s.position.size() == 2;
  })) << "no gripper/joint_states";
  const TestClient::State first = *client.state();
  EXPECT_EQ(first.name, (std::vector<std::string>{"fr3_finger_joint1", "fr3_finger_joint2"}));
  ASSERT_EQ(first.velocity.size(), 2u);
  ASSERT_EQ(first.effort.size(), 2u);
  EXPECT_NEAR(first.position[0], 0.04, 1e-9);
  EXPECT_NEAR(first.position[1], 0.04, 1e-9);
  const nlohmann::json status = client.status();
  EXPECT_EQ(status["opening_range_m"], nlohmann::json::array({0.0, 0.08})) << status.dump();
  EXPECT_DOUBLE_EQ(status["force_peak_n"].get<double>(), 140.0);

  // data[0] = 0.015: a finger's position, so an opening of 0.03 m. Sent until the robot's
  // reader has matched this writer (discovery runs both ways), as crisp_py re-publishes.
  const auto at = [](double finger) {
    return [finger](const TestClient::State& s, const nlohmann::json& j) {
      return std::abs(s.position[0] - finger) < 0.1e-3 &&
             std::abs(s.position[1] - finger) < 0.1e-3 && j["grasp"] == "reached";
    };
  };
  ASSERT_TRUE(client.waitFor(at(0.015), [&] { client.send({0.015}); }))
      << "the fingers did not reach 0.015 m: " << client.state()->position[0] << " m, "
      << client.status().dump();
  EXPECT_NEAR(client.status()["target_m"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(client.status()["opening_m"].get<double>(), 0.03, 0.2e-3);

  // Invalid commands, each sent a few times (the reader keeps the newest only): beyond the
  // range (0.05 m a finger: a 0.1 m opening), not finite, too fast, too strong, no values.
  for (int i = 0; i < 3; ++i) {
    for (const std::vector<double>& bad : std::vector<std::vector<double>>{
             {0.05}, {kNaN}, {0.02, 1.0}, {0.02, 0.0, 500.0}, {}, {0.02, 0.0, 0.0, 1.0}}) {
      client.send(bad);
      sleepMs(60);
    }
  }
  sleepMs(300);
  const TestClient::State after = *client.state();
  EXPECT_NEAR(after.position[0], 0.015, 0.1e-3) << "an invalid command moved the fingers";
  EXPECT_NEAR(client.status()["target_m"].get<double>(), 0.03, 1e-12);

  const nlohmann::json statistics = robot.stop();
  const std::string topic = "rt/" + config.ns + "/gripper/gripper_position_controller/commands";
  ASSERT_TRUE(statistics["targets"].contains(topic)) << statistics["targets"].dump();
  const nlohmann::json& commands = statistics["targets"][topic];
  const nlohmann::json& reasons = commands["invalid_reasons"];
  EXPECT_GE(reasons.value("gripper_out_of_range", 0), 3) << commands.dump();
  EXPECT_GE(reasons.value("not_finite", 0), 1) << commands.dump();
  EXPECT_GE(reasons.value("wrong_size", 0), 1) << commands.dump();
  EXPECT_GT(commands["accepted"].get<int>(), 0);
  const auto refused_for = [&](const std::string& text) {
    for (const nlohmann::json& r : commands["refusals"])
      if (r.get<std::string>().find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(refused_for("gripper opening 0.1 m is outside the gripper's range [0, 0.08] m"))
      << commands["refusals"].dump();
  EXPECT_TRUE(refused_for("gripper speed 2 m/s is outside [0, 0.1] m/s"))
      << commands["refusals"].dump();
  EXPECT_TRUE(refused_for("gripper force 500 N is outside [0, 140] N"))
      << commands["refusals"].dump();
  const std::string states = "rt/" + config.ns + "/gripper/joint_states";
  EXPECT_GT(statistics["states"][states]["published"].get<int>(), 0);
}

TEST(DdsGripper, ClosingOnAnObjectIsHeldWithTheCommandedForceOnTheWire) {
  const DdsConfig config = isolatedConfig("gripper_grasp");
  GripperRobot robot(config, /*object=*/true);  // a 0.05 m object between the fingers
  TestClient client(config);
  // Close (finger 0), at most 40 N: the fingers stop at the object and squeeze.
  const bool held = client.waitFor(
      [](const TestClient::State& s, const nlohmann::json& j) {
        return j["grasp"] == "held" && std::abs(s.effort[0] - 40.0) < 1.0;
      },
      [&] {
        client.send({0.0, 0.0, 40.0});
      });
  const TestClient::State s = *client.state();
  EXPECT_TRUE(held) << "effort " << s.effort[0] << " N, " << client.status().dump();
  EXPECT_NEAR(s.position[0], 0.025, 0.5e-3);  // half the object's width
  EXPECT_NEAR(s.effort[1], s.effort[0], 1e-12);
  EXPECT_NEAR(client.status()["force_limit_n"].get<double>(), 40.0, 1e-9);
  robot.stop();
}

TEST(DdsGripper, ARobotWithoutAGripperHasNoGripperTopics) {
  const DdsConfig config = isolatedConfig("bare_arm");
  Model model = test::loadFr3();
  test::FakeBackend backend(7, 1000, false);
  test::FakeLaw law{7};
  loop::LoopConfig loop_config;
  loop_config.safety.safe_damping = VectorX::Constant(7, 10.0);
  loop::ControlLoop loop(model, backend, law, loop_config);
  BridgeConfig bridge_config;
  bridge_config.dds = config;
  bridge_config.report_to_stderr = false;
  RobotBridge bridge(loop, bridge_config);
  const nlohmann::json statistics = toJson(bridge.statistics());
  for (const auto& [topic, value] : statistics["targets"].items())
    EXPECT_EQ(topic.find("gripper"), std::string::npos) << topic;
  for (const auto& [topic, value] : statistics["states"].items())
    EXPECT_EQ(topic.find("gripper"), std::string::npos) << topic;
  EXPECT_EQ(statistics["targets"].size(), 6u);  // pose, joint, wrench, stiffness and two chunks
}

}  // namespace
}  // namespace crisp::dds
