// Two processes on loopback: `crisp run --robot fr3 --dds` (the MuJoCo plant) started here,
// and this test as its client. Discovery on a loaded machine can take seconds, so the
// timeouts are generous and the assertions are about what happened, not how fast.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/robot_client.hpp"
#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/topic_survey.hpp"
#include "crisp/sanitizer_build.hpp"
#include "shell_command.hpp"

namespace crisp::dds {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr double kDiscoveryTimeout = 60.0;

// A domain per test process and case, so that parallel tests never see each other.
DdsConfig isolatedConfig(int offset, const std::string& ns) {
  DdsConfig config;
  config.domain = 1 + static_cast<int>((getpid() * 7 + offset) % 200);
  config.ns = ns;
  return config;
}

std::vector<std::string> runArguments(const DdsConfig& config, double duration) {
  std::vector<std::string> args = {CRISP_BINARY,
                                   "run",
                                   "--robot",
                                   "fr3",
                                   "--dds",
                                   "--domain",
                                   std::to_string(config.domain),
                                   "--duration",
                                   std::to_string(duration),
                                   "--json",
                                   "--no-status"};
  if (!config.ns.empty()) {
    args.push_back("--namespace");
    args.push_back(config.ns);
  }
  return args;
}

json finish(cli::ChildProcess& run) {
  const int code = run.wait();
  EXPECT_EQ(code, 0) << run.out();
  return json::parse(run.out());
}

double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

std::string temporaryFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid())))
      .string();
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// The local addresses (hex, as /proc/net/udp prints them) of a process's UDP sockets.
std::vector<std::string> udpLocalAddresses(pid_t pid) {
  std::vector<std::string> inodes;
  for (const auto& fd :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code error;
    const std::string target = std::filesystem::read_symlink(fd.path(), error).string();
    if (!error && target.rfind("socket:[", 0) == 0)
      inodes.push_back(target.substr(8, target.size() - 9));
  }
  std::vector<std::string> addresses;
  for (const char* table : {"udp", "udp6"}) {
    std::ifstream file("/proc/" + std::to_string(pid) + "/net/" + table);
    std::string line;
    std::getline(file, line);  // header
    while (std::getline(file, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
          timeout >> inode;
      if (std::find(inodes.begin(), inodes.end(), inode) != inodes.end())
        addresses.push_back(local.substr(0, local.find(':')));
    }
  }
  return addresses;
}

TEST(DdsRun, TopicsAtTheRootWithRos2TypesAndTheTargetIsReached) {
  const DdsConfig config = isolatedConfig(0, "");
  cli::ChildProcess run(runArguments(config, 12.0));
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout)) << "the robot never appeared";

  // What a ROS 2 node would see: rt/<name> at the root, ROS 2's type names.
  const std::map<std::string, std::string> expected = {
      {"rt/target_pose", "geometry_msgs::msg::dds_::PoseStamped_"},
      {"rt/target_joint", "sensor_msgs::msg::dds_::JointState_"},
      {"rt/target_wrench", "geometry_msgs::msg::dds_::WrenchStamped_"},
      {"rt/target_stiffness", "std_msgs::msg::dds_::Float64MultiArray_"},
      {"rt/current_pose", "geometry_msgs::msg::dds_::PoseStamped_"},
      {"rt/current_twist", "geometry_msgs::msg::dds_::TwistStamped_"},
      {"rt/external_wrench", "geometry_msgs::msg::dds_::WrenchStamped_"},
      {"rt/joint_states", "sensor_msgs::msg::dds_::JointState_"}};
  // A survey is a fresh participant: surveyed again until its discovery has found them all.
  std::vector<TopicInfo> topics;
  const auto all_seen = [&] {
    for (const auto& entry : expected) {
      bool seen = false;
      for (const TopicInfo& t : topics) seen = seen || t.dds_topic == entry.first;
      if (!seen) return false;
    }
    return true;
  };
  const auto survey_deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
  do {
    topics = surveyTopics(config, 0.5);
  } while (!all_seen() && run.running() && Clock::now() < survey_deadline);
  for (const auto& [topic, type] : expected) {
    bool found = false;
    for (const TopicInfo& t : topics)
      if (t.dds_topic == topic) {
        found = true;
        EXPECT_EQ(t.dds_type, type) << topic;
      }
    EXPECT_TRUE(found) << topic << " not seen";
  }
  const std::optional<JointStateValue> joints = client.jointStates();
  ASSERT_TRUE(joints);
  EXPECT_EQ(joints->name.size(), 7u);
  EXPECT_EQ(joints->position.size(), 7u);

  const PoseValue start = *client.currentPose();
  PoseValue target = start;
  target.position[0] += 0.05;
  target.position[2] -= 0.03;
  double reached = std::numeric_limits<double>::infinity();
  const auto deadline = Clock::now() + std::chrono::seconds(8);
  while (Clock::now() < deadline && run.running()) {
    target.stamp = {};
    client.setTargetPose(target);  // 20 Hz, faster than the watchdog's 0.5 s
    sleepMs(50);
    reached = distance(client.currentPose()->position, target.position);
    if (reached < 0.005) break;
  }
  EXPECT_LT(reached, 0.005) << "current_pose did not reach the target";
  const json summary = finish(run);
  const json& pose = summary["dds"]["targets"]["rt/target_pose"];
  EXPECT_GT(pose["accepted"].get<int>(), 0);
  EXPECT_EQ(pose["invalid"].get<int>(), 0);
  EXPECT_EQ(pose["max_publishers"].get<int>(), 1);
  EXPECT_GT(summary["dds"]["states"]["rt/joint_states"]["published"].get<int>(), 0);
  EXPECT_TRUE(summary["faults"].empty());
}

TEST(DdsRun, InvalidMessagesAreCountedAndNeverReachTheLoop) {
  const DdsConfig config = isolatedConfig(1, "bad_inputs");
  const std::string err = temporaryFile("crisp_dds_bad_inputs");
  cli::ChildProcess run(runArguments(config, 60.0), err);
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout));
  const PoseValue start = *client.currentPose();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PoseValue not_finite = start;
  not_finite.position[1] = nan;
  PoseValue bad_quaternion = start;
  bad_quaternion.quaternion = {0, 0, 0, 0};
  JointStateValue unknown_joint;
  unknown_joint.name = {"not_a_joint", "fr3_joint2", "fr3_joint3", "fr3_joint4",
                        "fr3_joint5",  "fr3_joint6", "fr3_joint7"};
  unknown_joint.position.assign(7, 0.0);
  const ArrayValue wrong_size{{100.0, 100.0, 100.0}};
  // The client's writers match the robot's readers before the robot's readers have matched
  // them (discovery runs both ways): until then a message is lost. Each kind is repeated until
  // the robot reports its first one (an event, bounded), then all are sent three times more.
  const auto reported = [&](const std::string& topic, const std::string& reason) {
    return readFile(err).find("dds: rt/bad_inputs/" + topic + ": invalid message (" + reason +
                              ")") != std::string::npos;
  };
  const auto until_reported = [&](const std::string& topic, const std::string& reason,
                                  const std::function<void()>& send) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
    while (!reported(topic, reason) && run.running() && Clock::now() < deadline) {
      send();
      sleepMs(50);
    }
    EXPECT_TRUE(reported(topic, reason)) << topic << " " << reason << ":\n" << readFile(err);
  };
  until_reported("target_pose", "not_finite", [&] { client.setTargetPose(not_finite); });
  until_reported("target_joint", "unknown_joint", [&] { client.setTargetJoint(unknown_joint); });
  until_reported("target_stiffness", "wrong_size", [&] { client.sendStiffnessArray(wrong_size); });
  for (int i = 0; i < 3; ++i) {
    client.setTargetPose(not_finite);
    sleepMs(50);
    client.setTargetPose(bad_quaternion);
    sleepMs(50);
    client.setTargetJoint(unknown_joint);
    sleepMs(50);
    client.sendStiffnessArray(wrong_size);
    sleepMs(50);
  }
  sleepMs(300);
  const PoseValue after = *client.currentPose();
  EXPECT_LT(distance(after.position, start.position), 0.01) << "the arm moved";
  run.signal(SIGTERM);
  const json summary = finish(run);
  std::filesystem::remove(err);
  const json& targets = summary["dds"]["targets"];
  EXPECT_GE(targets["rt/bad_inputs/target_pose"]["invalid_reasons"]["not_finite"].get<int>(), 1);
  EXPECT_GE(targets["rt/bad_inputs/target_pose"]["invalid_reasons"]["bad_quaternion"].get<int>(),
            1);
  EXPECT_GE(targets["rt/bad_inputs/target_joint"]["invalid_reasons"]["unknown_joint"].get<int>(),
            1);
  EXPECT_GE(targets["rt/bad_inputs/target_stiffness"]["invalid_reasons"]["wrong_size"].get<int>(),
            1);
  for (const char* topic : {"rt/bad_inputs/target_pose", "rt/bad_inputs/target_joint",
                            "rt/bad_inputs/target_stiffness"})
    EXPECT_EQ(targets[topic]["accepted"].get<int>(), 0) << topic;
  EXPECT_TRUE(summary["faults"].empty());
}

TEST(DdsRun, TwoPublishersOfATargetAreIgnoredAndReported) {
  const DdsConfig config = isolatedConfig(2, "contested");
  const std::string stderr_path =
      (std::filesystem::temp_directory_path() / ("crisp_dds_rule_" + std::to_string(getpid())))
          .string();
  // Through a shell only to catch the run's stderr in a file.
  std::string command;
  for (const std::string& a : runArguments(config, 8.0)) command += "'" + a + "' ";
  cli::ChildProcess run({"/bin/sh", "-c", command + "2>" + stderr_path});
  RobotClient first(config);
  RobotClient second(config);
  ASSERT_TRUE(first.waitForRobot(kDiscoveryTimeout));
  ASSERT_TRUE(second.waitForRobot(kDiscoveryTimeout));
  const PoseValue start = *first.currentPose();
  const auto robot_stderr = [&] {
    std::ifstream file(stderr_path);
    std::stringstream text;
    text << file.rdbuf();
    return text.str();
  };
  const std::string rule = "rt/contested/target_pose has 2 publishers";
  // Until the robot's reader has discovered both writers (it says so on stderr when a target
  // comes from two): NaN poses from both, which it never accepts from one writer either.
  PoseValue probe = start;
  probe.position[0] = std::numeric_limits<double>::quiet_NaN();
  const auto discovery_deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
  while (robot_stderr().find(rule) == std::string::npos && run.running() &&
         Clock::now() < discovery_deadline) {
    probe.stamp = {};
    first.setTargetPose(probe);
    second.setTargetPose(probe);
    sleepMs(20);
  }
  ASSERT_NE(robot_stderr().find(rule), std::string::npos)
      << "the robot never counted both writers:\n"
      << robot_stderr();
  PoseValue target = start;
  target.position[0] += 0.1;
  for (int i = 0; i < 30; ++i) {
    target.stamp = {};
    first.setTargetPose(target);
    second.setTargetPose(target);
    sleepMs(50);
  }
  const PoseValue after = *first.currentPose();
  EXPECT_LT(distance(after.position, start.position), 0.01) << "a contested target moved the arm";
  const json summary = finish(run);
  const json& pose = summary["dds"]["targets"]["rt/contested/target_pose"];
  EXPECT_EQ(pose["max_publishers"].get<int>(), 2);
  EXPECT_GT(pose["ignored_multiple_publishers"].get<int>(), 0);
  EXPECT_EQ(pose["accepted"].get<int>(), 0);
  std::filesystem::remove(stderr_path);
}

// A script and the bridge in one run: the script holds the pose mailbox, so the bridge
// subscribes to the other target topics only (and publishes the state as ever). Nothing
// subscribes to target_pose: a client sees no reader there rather than being ignored.
TEST(DdsRun, WithADemoTheBridgeLeavesThePoseToTheScript) {
  const DdsConfig config = isolatedConfig(3, "scripted");
  std::vector<std::string> args = runArguments(config, 2.0);
  for (const char* a : {"--demo", "figure-eight"}) args.push_back(a);
  cli::ChildProcess run(args);
  const json summary = finish(run);
  EXPECT_EQ(summary["targets"].get<std::string>(), "demo figure-eight at 10 Hz");
  const json& targets = summary["dds"]["targets"];
  EXPECT_FALSE(targets.contains("rt/scripted/target_pose")) << targets.dump();
  for (const char* topic :
       {"rt/scripted/target_joint", "rt/scripted/target_wrench", "rt/scripted/target_stiffness"})
    EXPECT_TRUE(targets.contains(topic)) << topic;
  EXPECT_GT(summary["dds"]["states"]["rt/scripted/joint_states"]["published"].get<int>(), 0);
  EXPECT_GT(summary["tracking"]["position_max_m"].get<double>(), 0.001);  // the demo moved it
}

// The bridge listens on the running preset's target topic names (topics.*), and answers
// parameter requests (load_parameters, switch_preset) on parameter_result: a refusal with its
// reason (the robot runs on, counted in the summary), an applied file named as running.
TEST(DdsRun, TargetTopicsFollowThePresetAndParameterRequestsAreAnswered) {
  const DdsConfig config = isolatedConfig(9, "renamed");
  const std::string preset = temporaryFile("renamed_preset.yaml");
  std::ofstream(preset) << "topics.target_pose: my_pose\n";
  const std::string good = temporaryFile("good_parameters.yaml");
  std::ofstream(good) << "task.k_pos_x: 800.0\n";
  const std::string bad = temporaryFile("bad_parameters.yaml");
  std::ofstream(bad) << "task.k_pos_x: 800.0\ntask.k_pos_q: 1.0\n";
  std::vector<std::string> args = runArguments(config, 12.0);
  for (const std::string& a : {std::string("--config"), preset}) args.push_back(a);
  cli::ChildProcess run(args);

  RobotClient client(config);
  Participant participant(config);
  Writer<PoseStampedMsg> my_pose(participant, participant.topic("my_pose"));
  const auto deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
  while ((my_pose.matchedReaders() == 0 || !client.currentPose()) && Clock::now() < deadline)
    sleepMs(20);
  ASSERT_GT(my_pose.matchedReaders(), 0) << "no reader of rt/renamed/my_pose";
  EXPECT_EQ(client.targetPoseReaders(), 0) << "the bridge still reads target_pose";
  PoseValue target = *client.currentPose();
  target.position[2] += 0.03;
  for (int i = 0; i < 40; ++i) {  // 2 s of targets, as a policy streams them
    target.stamp = stampNow();
    write(my_pose, target);
    sleepMs(50);
  }
  EXPECT_LT(distance(client.currentPose()->position, target.position), 0.005);

  const std::optional<ParameterResult> unknown = client.switchPreset("nope", kDiscoveryTimeout);
  ASSERT_TRUE(unknown);
  EXPECT_FALSE(unknown->accepted);
  EXPECT_NE(unknown->reason.find("cartesian_impedance"), std::string::npos) << unknown->reason;
  const std::optional<ParameterResult> refused = client.loadParameters(bad, "", "", 10.0);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->accepted);
  EXPECT_NE(refused->reason.find(bad + ":2"), std::string::npos) << refused->reason;
  EXPECT_NE(refused->reason.find("task.k_pos_q"), std::string::npos) << refused->reason;
  EXPECT_EQ(refused->running, preset);
  const std::optional<ParameterResult> applied = client.loadParameters(good, "", "", 10.0);
  ASSERT_TRUE(applied);
  EXPECT_TRUE(applied->accepted) << applied->reason;
  EXPECT_EQ(applied->running, good);

  const json summary = finish(run);
  const json& targets = summary["dds"]["targets"];
  EXPECT_FALSE(targets.contains("rt/renamed/target_pose")) << targets.dump();
  ASSERT_TRUE(targets.contains("rt/renamed/my_pose")) << targets.dump();
  EXPECT_GE(targets["rt/renamed/my_pose"]["accepted"].get<int>(), 30);
  const json& requests = summary["dds"]["parameter_requests"];
  EXPECT_EQ(requests["received"].get<int>(), 3) << requests.dump();
  EXPECT_EQ(requests["applied"].get<int>(), 1);
  EXPECT_EQ(requests["refused"].get<int>(), 2);
  EXPECT_EQ(summary["parameter_changes_refused"].get<int>(), 2);
  EXPECT_EQ(summary["parameter_changes"].get<int>(), 1);
  EXPECT_EQ(summary["running_parameters"].get<std::string>(), good);
  EXPECT_TRUE(summary["faults"].empty());
  std::filesystem::remove(preset);
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
}

// "Loopback only" means the sockets too: every UDP socket of the run is bound to 127.0.0.1,
// none to 0.0.0.0 (which would take datagrams from any network). --dds-interface takes an
// address as well as a name.
TEST(DdsRun, TheSocketsAreBoundToLoopbackAndAnInterfaceMayBeAnAddress) {
  const DdsConfig config = isolatedConfig(4, "bound");
  cli::ChildProcess run(runArguments(config, 30.0));
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout)) << "the robot never appeared";
  const std::vector<std::string> addresses = udpLocalAddresses(run.pid());
  EXPECT_FALSE(addresses.empty());
  for (const std::string& address : addresses)
    EXPECT_EQ(address, "0100007F") << "a socket bound to " << address << " (hex), not 127.0.0.1";
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0);

  std::vector<std::string> args = runArguments(config, 30.0);
  for (const char* a : {"--dds-interface", "127.0.0.1"}) args.push_back(a);
  cli::ChildProcess by_address(args);
  // A client of its own: the first one holds the first run's last state, and would report the
  // second robot before it is there (then SIGTERM comes before its handlers: exit by signal).
  RobotClient second_client(config);
  ASSERT_TRUE(second_client.waitForRobot(kDiscoveryTimeout)) << "--dds-interface 127.0.0.1 refused";
  by_address.signal(SIGTERM);
  EXPECT_EQ(by_address.wait(), 0) << by_address.out();
}

// Two robots on one namespace would interleave their joint states: the second refuses to
// start, naming the first (host and pid), and the first runs on undisturbed.
TEST(DdsRun, ASecondRobotOnTheSameNamespaceAndDomainIsRefusedNamingTheFirst) {
  const DdsConfig config = isolatedConfig(5, "twice");
  cli::ChildProcess first(runArguments(config, 60.0));
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout)) << "the first robot never appeared";
  const std::string err = temporaryFile("crisp_dds_second");
  cli::ChildProcess second(runArguments(config, 60.0), err);
  EXPECT_EQ(second.wait(), 1) << second.out();
  const std::string text = readFile(err);
  std::filesystem::remove(err);
  EXPECT_NE(text.find("another robot already publishes rt/twice/joint_states on domain " +
                      std::to_string(config.domain) + ": crisp run on host "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("pid " + std::to_string(first.pid())), std::string::npos) << text;
  EXPECT_EQ(client.jointStatesWriters(), 1);
  first.signal(SIGTERM);
  const json summary = finish(first);
  EXPECT_TRUE(summary["faults"].empty());
}

// A client that sees two publishers of joint_states (another program than crisp run) refuses
// to read the state rather than mix two robots' (the Python module raises RuntimeError).
TEST(DdsRun, TheClientRefusesTwoPublishersOfJointStates) {
  const DdsConfig config = isolatedConfig(6, "rival");
  cli::ChildProcess run(runArguments(config, 60.0));
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout)) << "the robot never appeared";
  EXPECT_TRUE(client.jointStates());
  const Participant participant(config);
  const Writer<JointStateMsg> rival(participant, participant.topic("joint_states"));
  const auto deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
  while (client.jointStatesWriters() < 2 && Clock::now() < deadline) sleepMs(10);
  ASSERT_EQ(client.jointStatesWriters(), 2);
  try {
    client.jointStates();
    ADD_FAILURE() << "read the state of two robots";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("2 robots publish rt/rival/joint_states"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(client.waitForRobot(0.1), std::runtime_error);
  run.signal(SIGTERM);
  EXPECT_EQ(run.wait(), 0);
}

// A best-effort target publisher cannot match the robot's reliable readers (the original
// controllers' QoS): it is never heard from, and that is reported - a warning line, the
// summary, and `crisp topics`.
TEST(DdsRun, ATargetPublisherWhoseQosCannotMatchIsReported) {
  const DdsConfig config = isolatedConfig(7, "besteffort");
  const std::string err = temporaryFile("crisp_dds_qos");
  cli::ChildProcess run(runArguments(config, 60.0), err);
  RobotClient client(config);
  ASSERT_TRUE(client.waitForRobot(kDiscoveryTimeout)) << "the robot never appeared";
  const Participant participant(config);
  EndpointQos best_effort;
  best_effort.reliable = false;
  Writer<PoseStampedMsg> publisher(participant, participant.topic("target_pose"), best_effort);
  // Reported as it happens: wait for the warning (an event), bounded.
  const auto deadline = Clock::now() + std::chrono::duration<double>(kDiscoveryTimeout);
  while (readFile(err).find("warning: dds: rt/besteffort/target_pose") == std::string::npos &&
         Clock::now() < deadline)
    sleepMs(20);
  const std::string warning = readFile(err);
  EXPECT_NE(warning.find("crisp run: warning: dds: rt/besteffort/target_pose: a publisher's QoS "
                         "cannot match the robot's reader (reliability"),
            std::string::npos)
      << warning;

  cli::ChildProcess topics({CRISP_BINARY, "topics", "--namespace", config.ns, "--domain",
                            std::to_string(config.domain), "--duration", "2", "--json"});
  EXPECT_EQ(topics.wait(), 0) << topics.out();
  bool listed = false;
  const json listing = json::parse(topics.out());
  for (const json& t : listing["topics"])
    if (t["topic"] == "/besteffort/target_pose") {
      listed = true;
      EXPECT_EQ(t["qos_mismatched_publishers"].get<int>(), 1) << t.dump();
    }
  EXPECT_TRUE(listed) << topics.out();

  run.signal(SIGTERM);
  const json summary = finish(run);
  std::filesystem::remove(err);
  const json& pose = summary["dds"]["targets"]["rt/besteffort/target_pose"];
  EXPECT_EQ(pose["incompatible_qos_publishers"].get<int>(), 1) << pose.dump();
  EXPECT_EQ(pose["incompatible_qos_policy"], "reliability") << pose.dump();
}

// The smallest address-space limit (kB, in steps of 10 MB) under which `crisp run` without
// DDS runs: what the binary and its libraries map (FFmpeg's alone add about 200 MB), measured
// rather than written down, so that the test follows the libraries a build links.
std::uint64_t addressSpaceToRunWithoutDds() {
  for (std::uint64_t kb = 50000; kb <= 2000000; kb += 10000) {
    const test::CommandResult run =
        test::runShell("ulimit -v " + std::to_string(kb) + "; exec " + std::string(CRISP_BINARY) +
                       " run --robot fr3 --fast --duration 0.05 >/dev/null 2>&1");
    if (run.exit_code == 0) return kb;
  }
  return 0;
}

// Cyclone DDS aborts (exit 134) when its threads' stacks do not fit under an address-space
// limit; crisp checks the room first and refuses with a clear error (exit 1). The limit here
// lets crisp run without DDS but not Cyclone's threads (measured when the binary mapped 80 MB:
// abort at 110 MB, so 10 MB above what crisp needs without DDS is far short of Cyclone's).
TEST(DdsRun, AnAddressSpaceLimitTooSmallForCycloneIsAClearErrorNotAnAbort) {
  if (CRISP_ADDRESS_SANITIZER || CRISP_THREAD_SANITIZER)
    GTEST_SKIP() << "a sanitizer's shadow memory does not fit under ulimit -v";
  const std::uint64_t without_dds = addressSpaceToRunWithoutDds();
  ASSERT_GT(without_dds, 0u) << "crisp run did not start under any limit up to 2 GB";
  const std::string limit = std::to_string(without_dds + 10000);
  const DdsConfig config = isolatedConfig(8, "limited");
  const std::string err = temporaryFile("crisp_dds_limited");
  std::string command = "ulimit -v " + limit + "; exec";
  for (const std::string& a : runArguments(config, 1.0)) command += " '" + a + "'";
  cli::ChildProcess run({"/bin/sh", "-c", command + " 2>" + err});
  EXPECT_EQ(run.wait(), 1) << run.out();
  const std::string text = readFile(err);
  std::filesystem::remove(err);
  EXPECT_NE(text.find("--dds: the address-space limit (ulimit -v " + limit + " kB) leaves"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Cyclone DDS needs about"), std::string::npos) << text;
}

}  // namespace
}  // namespace crisp::dds
