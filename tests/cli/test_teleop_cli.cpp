// `crisp teleop` end to end in simulation (--fast): the virtual operator drives the leader,
// the follower tracks it through its target mailbox, contact is reflected to the leader.
// Each case checks a physical property of the coupled pair, from the JSON summary or the
// recording.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include "shell_command.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "crisp/algorithms/algorithms.hpp"
#include "test_support.hpp"

namespace crisp {
namespace {

struct CommandResult {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

CommandResult crisp(const std::string& arguments) {
  const std::string err_path =
      (std::filesystem::temp_directory_path() / ("crisp_teleop_err_" + std::to_string(getpid())))
          .string();
  const test::CommandResult run =
      test::runShell(std::string(CRISP_BINARY) + " " + arguments + " 2>" + err_path);
  std::ifstream err_file(err_path);
  std::stringstream err;
  err << err_file.rdbuf();
  std::filesystem::remove(err_path);
  return {run.exit_code, run.out, err.str()};
}

nlohmann::json teleop(const std::string& arguments, int expected_exit = 0) {
  const CommandResult run = crisp("teleop " + arguments + " --fast --json");
  EXPECT_EQ(run.exit_code, expected_exit) << run.out << run.err;
  try {
    return nlohmann::json::parse(run.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << run.out << run.err;
    return nlohmann::json::object();
  }
}

// The recording as columns by name.
std::map<std::string, std::vector<double>> readRecord(const std::string& path) {
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(file, line)) {
    std::stringstream row(line);
    std::size_t i = 0;
    for (std::string cell; std::getline(row, cell, ','); ++i)
      columns[names.at(i)].push_back(std::stod(cell));
  }
  return columns;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + std::to_string(getpid()) + ".csv"))
      .string();
}

TEST(TeleopCli, SummaryHasEveryContractKey) {
  const nlohmann::json j = teleop("fr3:sim fr3:sim --duration 1");
  for (const char* key : {"position_rms_m", "position_max_m", "rotation_rms_rad"})
    EXPECT_TRUE(j["follower_tracking"].contains(key)) << key;
  for (const char* key : {"rate_hz", "latency_ms"}) EXPECT_TRUE(j["stream"].contains(key)) << key;
  for (const char* key : {"rms_n", "max_n"}) EXPECT_TRUE(j["feedback_wrench"].contains(key)) << key;
  ASSERT_TRUE(j.contains("faults"));
  EXPECT_TRUE(j["faults"].is_array());
  EXPECT_TRUE(j["faults"].empty());
  EXPECT_EQ(j["leader"]["ticks"], 1000);
  EXPECT_EQ(j["follower"]["ticks"], 1000);
}

// Free motion (the default circle, 10 cm radius, 4 s a turn: 16 cm/s): the follower tracks
// the operator-driven leader. The leader's motion reaches it as short trajectories (pose and
// velocity) and its law takes the velocity and the task's inertia along (crisp.feedforward):
// within 3 mm RMS at 30 Hz and every tick. Without (--no-feedforward: the paper's law, damping
// against the absolute velocity) the Cartesian impedance (600 N/m, 60 N s/m) lags a target
// moving at v by about (d / k) v = 16 mm.
TEST(TeleopCli, FollowerTracksTheLeaderAt30HzAndAtEveryTick) {
  const nlohmann::json at30 = teleop("fr3:sim fr3:sim --duration 6");
  const nlohmann::json every = teleop("fr3:sim fr3:sim --duration 6 --stream-rate 0");
  const nlohmann::json paper = teleop("fr3:sim fr3:sim --duration 6 --no-feedforward");
  for (const nlohmann::json* j : {&at30, &every}) {
    EXPECT_TRUE((*j)["faults"].empty());
    EXPECT_LT((*j)["follower_tracking"]["position_rms_m"].get<double>(), 0.003);
    EXPECT_LT((*j)["follower_tracking"]["position_max_m"].get<double>(), 0.006);
    EXPECT_LT((*j)["follower_tracking"]["rotation_rms_rad"].get<double>(), 0.02);
    EXPECT_LT((*j)["contact"]["follower_force_max_n"].get<double>(), 1e-6);  // free space
    EXPECT_LT((*j)["stream"]["latency_ms"].get<double>(), 3.0);
  }
  EXPECT_GT(paper["follower_tracking"]["position_rms_m"].get<double>(), 0.010);
  EXPECT_LT(paper["follower_tracking"]["position_rms_m"].get<double>(), 0.025);
  // The stream runs at the rate asked for, in simulated time.
  EXPECT_NEAR(at30["stream"]["rate_hz"].get<double>(), 30.0, 1.0);
  EXPECT_NEAR(every["stream"]["rate_hz"].get<double>(), 1000.0, 5.0);
  // The leader really moved (the test would be empty otherwise): the hand needed force.
  EXPECT_GT(at30["operator"]["hand_force_max_n"].get<double>(), 1.0);
}

// Teleoperated pick and place on the table-cube scene: the operator comes over the
// follower's cube, goes down, triggers, waits for the grasp, lifts, carries and releases at
// 7 s. The follower's hand closes on the cube and holds it with the continuous grasp force
// through the carry: about 4.9 s at any stream rate (the run is deterministic: the two
// simulations take their ticks in turn).
TEST(TeleopCli, TheFollowerPicksTheCubeTheOperatorReachesFor) {
  const std::string path = tempPath("crisp_teleop_pick");
  const nlohmann::json j = teleop(
      "fr3:sim fr3:sim --scene table-cube --operator pick-place --duration 14 --record " + path);
  EXPECT_TRUE(j["faults"].empty());
  const nlohmann::json& g = j["gripper"];
  EXPECT_GE(g["follower_grasp_force_max_n"].get<double>(), 60.0);  // 70 N continuous
  EXPECT_GE(g["follower_held_s"].get<double>(), 4.0);              // lifted and carried
  // The recording's follower gripper columns say the same, row by row (leader ticks).
  const auto record = readRecord(path);
  const std::vector<double>& grasp = record.at("follower_gripper_grasp");
  const std::vector<double>& force = record.at("follower_gripper_force");
  const std::vector<double>& opening = record.at("follower_gripper_opening");
  const std::vector<double>& target = record.at("follower_gripper_target");
  ASSERT_EQ(grasp.size(), record.at("t").size());
  std::size_t held = 0;
  double force_max = 0.0;
  for (std::size_t k = 0; k < grasp.size(); ++k) {
    force_max = std::max(force_max, force[k]);
    if (grasp[k] != 3.0) continue;  // control::GraspState kHeld
    ++held;
    EXPECT_GT(opening[k], 0.045) << k;  // the 5 cm cube between the fingers
    // Closing, or opening by less than the gripper's hold_gap (2 mm): a release starts once
    // the target has passed the fingers by more.
    EXPECT_LT(target[k], opening[k] + 0.002) << k;
  }
  EXPECT_NEAR(static_cast<double>(held) * 1e-3, g["follower_held_s"].get<double>(), 0.05);
  EXPECT_NEAR(force_max, g["follower_grasp_force_max_n"].get<double>(), 1.0);
  EXPECT_NEAR(opening.front(), 0.08, 1e-3);  // open before the follower's first tick
  std::filesystem::remove(path);
}

// A follower without a gripper: its recording has no gripper columns.
TEST(TeleopCli, ARecordingOfAFollowerWithoutAGripperHasNoGripperColumns) {
  const std::string path = tempPath("crisp_teleop_flange");
  teleop("fr3_flange:sim fr3_flange:sim --duration 0.5 --record " + path);
  const auto record = readRecord(path);
  EXPECT_TRUE(record.count("follower_flags"));
  for (const auto& [name, values] : record)
    EXPECT_EQ(name.find("gripper"), std::string::npos) << name;
  std::filesystem::remove(path);
}

// SIGINT in the middle of the operator's circle, in real time: both arms in the safe state's
// damping for the default --stop-damping 0.5 s (flag 1 << 24), no fault, the follower
// slowed tenfold at least by the end, the recording complete. The signal comes once the
// recording holds 2000 rows (leader ticks: 2 s, past the operator's 1 s ease-in), however
// long the machine takes to get there.
TEST(TeleopCli, SigintDampsBothArmsToRestThenStops) {
  const std::string path = tempPath("crisp_teleop_sigint");
  const std::string out = tempPath("crisp_teleop_sigint_out");
  std::filesystem::remove(path);
  test::LineCounter recorded(path);
  const test::SignalledRun run = test::runThenSignalWhen(
      {CRISP_BINARY, "teleop", "fr3:sim", "fr3:sim", "--record", path, "--json", "--no-status"},
      out, [&] { return recorded.lines() > 2000; }, std::chrono::seconds(120), SIGINT);
  ASSERT_TRUE(run.reached) << "the recording never reached 2000 rows"
                           << (run.exited_early ? " (teleop ended by itself)" : "");
  EXPECT_EQ(run.exit_code, 0);
  std::ifstream out_file(out);
  const nlohmann::json j = nlohmann::json::parse(out_file, nullptr, false);
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["stopped_by"], "signal");
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();

  const auto record = readRecord(path);
  const std::vector<double>& leader_flags = record.at("leader_flags");
  const std::vector<double>& follower_flags = record.at("follower_flags");
  const std::size_t rows = follower_flags.size();
  ASSERT_GT(rows, 1000u);
  const auto stopping = [](double flags) {
    return (static_cast<std::uint32_t>(flags) & (1u << 24)) != 0;
  };
  const std::size_t leader_stopping =
      std::count_if(leader_flags.begin(), leader_flags.end(), stopping);
  const std::size_t follower_stopping =
      std::count_if(follower_flags.begin(), follower_flags.end(), stopping);
  // The rows are the leader's ticks (the bridge runs in them): the leader's 500 ticks of damping
  // are all there. The follower's flags are its latest state sampled at those ticks; on a loaded
  // machine its thread sees the request some ticks after the leader, and its last damping ticks
  // fall after the leader's last row. The exact 500 ticks per loop: ControlLoop's own test.
  EXPECT_NEAR(static_cast<double>(leader_stopping), 500.0, 2.0);
  EXPECT_LE(follower_stopping, 502u);
  EXPECT_GE(follower_stopping, 400u);
  // Once the follower damps it keeps damping to the end: one contiguous block at the end.
  const std::size_t first_follower_stopping = rows - follower_stopping;
  for (std::size_t k = 0; k < rows; ++k)
    ASSERT_EQ(stopping(follower_flags[k]), k >= first_follower_stopping) << k;
  // The follower tracked the moving leader when the signal came, and is at rest at the end.
  const auto fastest_joint = [&](std::size_t row) {
    double fastest = 0.0;
    for (int i = 1; i <= 7; ++i)
      fastest = std::max(fastest, std::abs(record.at("follower_qd" + std::to_string(i))[row]));
    return fastest;
  };
  // Alone: 0.36 -> 0.0017 rad/s; under a loaded CI machine the last row was seen at 0.017.
  const double at_signal = fastest_joint(rows - 501);
  EXPECT_GT(at_signal, 0.01);
  EXPECT_LT(fastest_joint(rows - 1), 0.1 * at_signal);
  std::filesystem::remove(path);
  std::filesystem::remove(out);
}

TEST(TeleopCli, JointModeTracksTheLeadersJoints) {
  const nlohmann::json j = teleop("fr3:sim fr3:sim --duration 4 --mode joint --stream-rate 0");
  EXPECT_TRUE(j["faults"].empty());
  EXPECT_LT(j["follower_tracking"]["position_rms_m"].get<double>(), 0.02);
}

// Contact: the operator presses the leader down 15 cm; the follower meets the table 10 cm
// below its TCP (with its fingertips, 9 cm down). In the last second (steady): the table pushes
// the follower up, the leader's feedback pushes it up too, against the operator's hand, with
// k_fb times the contact force.
class TeleopFeedbackGain : public ::testing::TestWithParam<double> {};

TEST_P(TeleopFeedbackGain, OpposesThePushWithKfbTimesTheContactForce) {
  const std::string path = tempPath("crisp_teleop_press");
  const double gain = GetParam(), deadband = 0.1, damping = 0.1;
  const nlohmann::json j = teleop("fr3:sim fr3:sim --operator press --duration 4 --record " + path +
                                  " --feedback-gain " + std::to_string(gain));
  ASSERT_TRUE(j["faults"].empty());
  EXPECT_EQ(j["feedback_wrench"]["gain"].get<double>(), gain);
  const auto record = readRecord(path);
  std::filesystem::remove(path);
  ASSERT_EQ(record.at("t").size(), 4000u);

  const Model model = test::loadRobot(test::kRobots[0]);
  Data data(model);
  const int n = model.dof();
  const auto wrenchAt = [&](const std::string& stem, std::size_t k) {
    Vector6 w;
    int i = 0;
    for (const char* axis : {"fx", "fy", "fz", "tx", "ty", "tz"})
      w[i++] = record.at(stem + axis)[k];
    return w;
  };
  double worst_magnitude = 0.0, worst_torque = 0.0, worst_spring = 0.0, worst_balance = 0.0;
  double least_contact = 1e9, most_contact = 0.0, most_opposition = -1e9, most_hand_z = -1e9;
  for (std::size_t k = 3000; k < 4000; ++k) {
    const Vector3d contact = wrenchAt("follower_", k).head<3>();
    const Vector6 reflected = wrenchAt("fb_", k);
    const Vector3d hand = wrenchAt("hand_", k).head<3>();
    // The follower is on the table, pushed up by it.
    least_contact = std::min(least_contact, contact.z());
    most_contact = std::max(most_contact, contact.norm());
    // The operator pushes down; the reflected force pushes up, against it.
    most_hand_z = std::max(most_hand_z, hand.z());
    most_opposition = std::max(most_opposition, reflected.head<3>().dot(hand));
    // Magnitude: k_fb times the contact force, after the deadband.
    worst_magnitude = std::max(
        worst_magnitude, std::abs(reflected.head<3>().norm() - gain * (contact.norm() - deadband)));
    // The leader's feedback torque is the reflected wrench (taken at the tick after it was
    // published) through the leader's Jacobian: J^T F - kd qd, clamped to 10 Nm.
    VectorX q(n), qd(n), tau(n);
    for (int i = 0; i < n; ++i) {
      q[i] = record.at("leader_q" + std::to_string(i + 1))[k];
      qd[i] = record.at("leader_qd" + std::to_string(i + 1))[k];
      tau[i] = record.at("fb_tau" + std::to_string(i + 1))[k];
    }
    const Matrix6X& jacobian =
        frameJacobian(model, data, q, model.end_effector, ReferenceFrame::kLocalWorldAligned);
    const VectorX expected =
        (jacobian.transpose() * wrenchAt("fb_", k - 1) - damping * qd).cwiseMax(-10).cwiseMin(10);
    worst_torque = std::max(worst_torque, (tau - expected).cwiseAbs().maxCoeff());
    // Bounded by the impedance: the follower rests on the table with its spring stretched
    // toward the target below, F = k e (600 N/m), at most k times the clip (0.1 m).
    const double stretch = record.at("follower_z")[k] - record.at("target_z")[k];
    worst_spring = std::max(worst_spring,
                            std::abs(contact.z() - 600.0 * std::min(stretch, 0.1)) / contact.z());
    // The leader is nearly still: the operator's hand and the reflected force balance.
    worst_balance = std::max(worst_balance, std::abs(-hand.z() - reflected.z()) / reflected.z());
  }
  EXPECT_GT(least_contact, 3.0);
  EXPECT_LT(most_contact, 600.0 * 0.1);
  EXPECT_LT(most_hand_z, 0.0);
  EXPECT_LT(most_opposition, 0.0);
  EXPECT_LT(worst_magnitude, 1e-6);
  EXPECT_LT(worst_torque, 1e-3);
  EXPECT_LT(worst_spring, 0.1);
  EXPECT_LT(worst_balance, 0.25);
  // The impact peak too stays near the spring's bound (the approach is slow): the Franka
  // Hand's fingertips meet the table 9 cm down, still approaching at 0.21 m/s, and peak at
  // 94 N (the bare flange's wrist met it at the end of the approach, 0.16 m/s: 67 N).
  EXPECT_LT(j["contact"]["follower_force_max_n"].get<double>(), 60.0 * 1.75);
  EXPECT_GT(j["feedback_wrench"]["max_n"].get<double>(), 1.0);
}

INSTANTIATE_TEST_SUITE_P(TeleopCli, TeleopFeedbackGain, ::testing::Values(0.3, 0.6));

// The operator feels the table and stops short: with feedback the follower presses less
// hard than without (over the run; the impact peak depends on the approach speed only).
TEST(TeleopCli, FeedbackReducesTheContactForce) {
  const nlohmann::json with = teleop("fr3:sim fr3:sim --operator press --duration 3");
  const nlohmann::json without =
      teleop("fr3:sim fr3:sim --operator press --duration 3 --force-feedback off");
  EXPECT_EQ(without["feedback_wrench"]["max_n"].get<double>(), 0.0);
  EXPECT_LT(with["contact"]["follower_force_rms_n"].get<double>(),
            0.8 * without["contact"]["follower_force_rms_n"].get<double>());
}

// A fault on either arm puts the other into its safe state within a few ticks, also when the
// faulting loop stops at the very tick of its fault (--stop-after-fault 0).
// Without an F/T sensor the follower's wrench comes from its external joint torques
// (tau_ext = J^T F): for a contact on the last link it is the same force.
TEST(TeleopCli, EstimatedWrenchMatchesTheSensor) {
  const nlohmann::json sensor = teleop("fr3:sim fr3:sim --operator press --duration 3");
  const nlohmann::json estimate =
      teleop("fr3:sim fr3:sim --operator press --duration 3 --feedback-source estimate");
  EXPECT_EQ(estimate["feedback_wrench"]["source"], "estimate");
  const double expected = sensor["contact"]["follower_force_rms_n"].get<double>();
  EXPECT_GT(expected, 3.0);
  EXPECT_NEAR(estimate["contact"]["follower_force_rms_n"].get<double>(), expected, 0.05 * expected);
  EXPECT_NEAR(estimate["feedback_wrench"]["rms_n"].get<double>(),
              sensor["feedback_wrench"]["rms_n"].get<double>(),
              0.05 * sensor["feedback_wrench"]["rms_n"].get<double>());
}

TEST(TeleopCli, EitherArmFaultingPutsBothInTheSafeState) {
  for (const char* side : {"leader", "follower"}) {
    for (const double stop_after : {0.5, 0.0}) {
      const std::string arguments = "fr3:sim fr3:sim --duration 3 --stop-after-fault " +
                                    std::to_string(stop_after) + " --inject-fault " + side + "@1";
      const nlohmann::json j = teleop(arguments, 1);
      EXPECT_TRUE(j["leader"]["safe_state"].get<bool>()) << arguments;
      EXPECT_TRUE(j["follower"]["safe_state"].get<bool>()) << arguments;
      EXPECT_EQ(j["stopped_by"], "fault");
      ASSERT_EQ(j["faults"].size(), 2u) << j["faults"].dump();
      for (const auto& fault : j["faults"]) {
        EXPECT_EQ(fault["reason"], "external");
        EXPECT_NEAR(fault["t"].get<double>(), 1.0, 0.005) << arguments;
      }
      // Both stopped stop_after seconds after the fault, not at the end of the duration.
      EXPECT_LT(j["duration_s"].get<double>(), 1.0 + stop_after + 0.1) << arguments;
    }
  }
}

TEST(TeleopCli, BadSpecsAreUsageErrors) {
  struct Case {
    const char* arguments;
    const char* message;
  };
  for (const Case& c : {Case{"fr3 fr3:sim", "expected ROBOT:sim or ROBOT:can:INTERFACE"},
                        Case{"fr3:sim fr3:bullet", "expected ROBOT:sim"},
                        Case{"nosuch:sim fr3:sim", "unknown robot 'nosuch'"},
                        Case{"fr3:can:can0 fr3:sim", "robot fr3 has no CAN joint map"},
                        Case{"fr3_can_testarm:can:can0 fr3:sim --fast", "--fast needs both arms"},
                        Case{"gen3:sim fr3:sim --mode joint", "same robot on both sides"},
                        Case{"fr3:sim fr3:sim --stream-rate -1", "--stream-rate"},
                        Case{"fr3:sim fr3:sim --inject-fault arm@1", "--inject-fault"}}) {
    const CommandResult run =
        crisp(std::string("teleop ") + c.arguments + " --duration 0.1 --fast");
    EXPECT_EQ(run.exit_code, 2) << c.arguments << ": " << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.arguments << ": " << run.err;
  }
}

// A CAN arm whose interface cannot be opened is a failure (exit 1) naming the interface.
TEST(TeleopCli, UnavailableCanInterfaceIsAFailureNamingIt) {
  const CommandResult run = crisp(
      "teleop fr3:sim fr3_can_testarm:can:crispnosuch0 --follower-preset cartesian_impedance "
      "--duration 0.1");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("crispnosuch0"), std::string::npos) << run.err;
}

TEST(TeleopCli, PlotShowsTargetPositionAndFeedback) {
  const std::string path = tempPath("crisp_teleop_plot") + ".svg";
  const nlohmann::json j = teleop("fr3:sim fr3:sim --operator press --duration 2 --plot " + path);
  EXPECT_EQ(j["plot"], path);
  EXPECT_TRUE(j["record"].is_null());
  std::ifstream file(path);
  std::stringstream svg;
  svg << file.rdbuf();
  std::filesystem::remove(path);
  const std::string text = svg.str();
  EXPECT_EQ(text.rfind("<?xml", 0), 0u);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  for (const char* label :
       {"follower x", "follower y", "follower z", "force", "target", "end effector", "feedback z"})
    EXPECT_NE(text.find(label), std::string::npos) << label;
  // Three position panels of two lines and the force panel of four.
  std::size_t lines = 0;
  for (auto at = text.find("<polyline"); at != std::string::npos;
       at = text.find("<polyline", at + 1))
    ++lines;
  EXPECT_EQ(lines, 10u);
}

TEST(TeleopCli, DifferentRobotsWorkInPoseMode) {
  const nlohmann::json j = teleop("gen3:sim fr3:sim --duration 3 --stream-rate 0");
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  EXPECT_EQ(j["leader"]["robot"], "gen3");
  EXPECT_LT(j["follower_tracking"]["position_rms_m"].get<double>(), 0.02);
}

}  // namespace
}  // namespace crisp
