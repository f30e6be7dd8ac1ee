// `crisp run` as users' scripts see it: the JSON summary, the log CSV (one row per tick,
// parsing back), a clean stop on SIGINT, and errors for bad input before anything starts.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "shell_command.hpp"
#include "temp_path.hpp"

namespace crisp {
namespace {

using test::CommandResult;

// out: stdout and stderr, or stdout alone with stderr_to set (a file for stderr).
CommandResult crisp(const std::string& arguments, const std::string& input = "",
                    const std::string& stderr_to = "") {
  std::string command = std::string(CRISP_BINARY) + " " + arguments +
                        (stderr_to.empty() ? " 2>&1" : " 2>" + stderr_to);
  if (!input.empty()) command = "printf '%s' '" + input + "' | " + command;
  return test::runShell(command);
}

// stdout only, parsed.
nlohmann::json runJson(const std::string& arguments, int expected_exit = 0,
                       const std::string& input = "") {
  const std::string err = test::tempPath("run_stderr.txt");
  const CommandResult run = crisp(arguments + " --json", input, err);
  EXPECT_EQ(run.exit_code, expected_exit) << run.out;
  return nlohmann::json::parse(run.out);
}

std::string temp(const std::string& name) { return test::tempPath(name); }

void writeFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Csv readCsv(const std::string& path) {
  Csv csv;
  std::ifstream file(path);
  std::string line, field;
  std::getline(file, line);
  std::stringstream header(line);
  while (std::getline(header, field, ',')) csv.header.push_back(field);
  while (std::getline(file, line)) {
    std::vector<double> row;
    std::stringstream stream(line);
    while (std::getline(stream, field, ',')) row.push_back(std::stod(field));
    csv.rows.push_back(row);
  }
  return csv;
}

std::vector<std::string> expectedColumns(int n) {
  std::vector<std::string> columns = {"t"};
  for (const char* prefix : {"q", "qd", "tau", "tau_cmd"})
    for (int i = 1; i <= n; ++i) columns.push_back(std::string(prefix) + std::to_string(i));
  for (const char* pose : {"target_", "ee_"})
    for (const char* axis : {"x", "y", "z", "qx", "qy", "qz", "qw"})
      columns.push_back(std::string(pose) + axis);
  for (const char* name : {"e_x", "e_y", "e_z", "e_rx", "e_ry", "e_rz", "position_error",
                           "rotation_error", "flags", "tick", "wakeup_latency_us", "compute_us"})
    columns.push_back(name);
  return columns;
}

// The columns a robot with a gripper adds at the end (crisp-run(1) LOG).
std::vector<std::string> expectedColumnsWithGripper(int n) {
  std::vector<std::string> columns = expectedColumns(n);
  for (const char* name : {"gripper_opening", "gripper_target", "gripper_force", "gripper_grasp"})
    columns.push_back(name);
  return columns;
}

std::size_t columnOf(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

TEST(RunCli, TheFigureEightDemoReportsItsTrackingAndEveryDocumentedKey) {
  const nlohmann::json r =
      runJson("run --robot fr3 --demo figure-eight --target-rate 10 --duration 3 --fast");
  EXPECT_EQ(r["ticks"], 3000);
  EXPECT_DOUBLE_EQ(r["duration_s"].get<double>(), 3.0);
  for (const char* key :
       {"position_rms_m", "position_max_m", "rotation_rms_rad", "rotation_max_rad"})
    ASSERT_TRUE(r["tracking"].contains(key)) << key;
  // The arm moved (the pattern is 5 cm in amplitude) and followed within a centimetre.
  EXPECT_GT(r["tracking"]["position_max_m"].get<double>(), 1e-3);
  EXPECT_LT(r["tracking"]["position_rms_m"].get<double>(), 0.01);
  for (const char* histogram : {"wakeup_latency_us", "compute_us"})
    for (const char* key : {"p50", "p99", "p999", "max"})
      ASSERT_TRUE(r["loop"][histogram].contains(key)) << histogram << " " << key;
  EXPECT_TRUE(r["loop"].contains("overruns"));
  EXPECT_TRUE(r["faults"].is_array());
  EXPECT_TRUE(r["faults"].empty());
  EXPECT_EQ(r["ring_drops"], 0);
  EXPECT_EQ(r["stopped_by"], "duration");
  EXPECT_EQ(r["preset"], "cartesian_impedance");
  // Targets at 10 Hz: no torque step beyond the preset's 0.5 Nm per tick.
  EXPECT_LE(r["max_torque_step_nm"].get<double>(), 0.5 + 1e-9);
}

TEST(RunCli, SigintStopsCleanlyWithACompleteLogThatParsesBack) {
  const std::string log = temp("crisp_run_sigint.csv");
  const std::string out = temp("crisp_run_sigint.json");
  std::remove(log.c_str());
  // Real time, no duration: it runs until the signal, sent once the log has 500 rows.
  test::LineCounter logged(log);
  const test::SignalledRun run = test::runThenSignalWhen(
      {CRISP_BINARY, "run", "--robot", "fr3", "--demo", "circle", "--log", log, "--json"}, out,
      [&] { return logged.lines() > 500; }, std::chrono::seconds(120), SIGINT);
  ASSERT_TRUE(run.reached) << "the log never reached 500 rows"
                           << (run.exited_early ? " (crisp run ended by itself)" : "");
  EXPECT_EQ(run.exit_code, 0);

  std::ifstream json_file(out);
  const nlohmann::json r = nlohmann::json::parse(json_file);
  EXPECT_EQ(r["stopped_by"], "signal");
  const std::uint64_t ticks = r["ticks"];
  EXPECT_GT(ticks, 200u);
  EXPECT_EQ(r["log"]["rows"], ticks);
  EXPECT_EQ(r["ring_drops"], 0);

  const Csv csv = readCsv(log);
  EXPECT_EQ(csv.header, expectedColumnsWithGripper(7));  // fr3 carries the Franka Hand
  ASSERT_EQ(csv.rows.size(), ticks);                     // rows = ticks: nothing lost
  const std::size_t tick_column = columnOf(csv.header, "tick");
  ASSERT_LT(tick_column, csv.header.size());
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    ASSERT_EQ(csv.rows[k].size(), csv.header.size()) << "row " << k;
    EXPECT_EQ(csv.rows[k][tick_column], static_cast<double>(k));
    EXPECT_NEAR(csv.rows[k][0], static_cast<double>(k) * 1e-3, 1e-12);
    for (double v : csv.rows[k]) ASSERT_TRUE(std::isfinite(v)) << "row " << k;
  }
  // The default --stop-damping 0.5 s: the last 500 rows in the safe state's damping.
  const std::size_t flags_column =
      std::find(csv.header.begin(), csv.header.end(), "flags") - csv.header.begin();
  ASSERT_LT(flags_column, csv.header.size());
  std::size_t stopping_rows = 0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const bool stopping = static_cast<std::uint32_t>(csv.rows[k][flags_column]) & (1u << 24);
    if (stopping) ++stopping_rows;
    EXPECT_EQ(stopping, k + 500 >= csv.rows.size()) << "row " << k;
  }
  EXPECT_EQ(stopping_rows, 500u);
  // The commanded torque is what was applied; in the sim the measured torque adds the
  // firmware's gravity torque (Franka), which is large on joint 2 at home.
  EXPECT_GT(std::abs(csv.rows.back()[15 + 1] - csv.rows.back()[22 + 1]), 1.0);
}

// Lines in a file so far (a log being written).
std::size_t linesIn(const std::string& path) {
  std::ifstream file(path);
  return static_cast<std::size_t>(
      std::count(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>(), '\n'));
}

// A stopped process (SIGSTOP, then SIGCONT) held its last torque unsupervised: the loop,
// later than its stall limit, faults loop_stall, the log shows the safe state from then on,
// and the run fails.
TEST(RunCli, AProcessStoppedLongerThanTheStallLimitFaultsLoopStall) {
  const std::string log = temp("crisp_run_stall.csv");
  const std::string out = temp("crisp_run_stall.json");
  std::remove(log.c_str());
  const pid_t pid = test::spawnToFiles(
      {CRISP_BINARY, "run", "--robot", "fr3", "--stall-limit", "0.1", "--demo", "circle",
       "--duration", "30", "--stop-after-fault", "0.2", "--log", log, "--json", "--no-status"},
      out);
  ASSERT_GT(pid, 0);
  // Running: the log has rows (the writer flushes as it goes).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (linesIn(log) < 300 && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(linesIn(log), 300u) << "crisp run never got going";
  kill(pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the stall itself
  kill(pid, SIGCONT);
  EXPECT_EQ(test::waitExitCode(pid), 1);

  std::ifstream json_file(out);
  const nlohmann::json r = nlohmann::json::parse(json_file);
  EXPECT_EQ(r["stopped_by"], "fault");
  ASSERT_FALSE(r["faults"].empty()) << r.dump();
  EXPECT_EQ(r["faults"][0]["reason"], "loop_stall");
  EXPECT_NE(r["faults"][0]["detail"].get<std::string>().find("stall limit"), std::string::npos);
  EXPECT_GE(r["loop"]["stalls"].get<int>(), 1);
  EXPECT_GE(r["loop"]["longest_stall_s"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(r["loop"]["stall_limit_s"].get<double>(), 0.1);  // as --stall-limit says

  // From the fault's tick on, every row is in the safe state (flag 1 << 20).
  const Csv csv = readCsv(log);
  const std::size_t flags_column =
      std::find(csv.header.begin(), csv.header.end(), "flags") - csv.header.begin();
  ASSERT_LT(flags_column, csv.header.size());
  const std::uint64_t fault_tick = r["faults"][0]["tick"];
  ASSERT_LT(fault_tick, csv.rows.size());
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const bool safe = static_cast<std::uint32_t>(csv.rows[k][flags_column]) & (1u << 20);
    EXPECT_EQ(safe, k >= fault_tick) << "row " << k;
  }
}

// --stall-limit: in the summary; values that are no time > 0 are usage errors.
TEST(RunCli, TheStallLimitIsAnOptionAndBadValuesAreUsageErrors) {
  CommandResult run = crisp("run --robot fr3 --stall-limit 0 --duration 0.1 --fast");
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_NE(run.out.find("--stall-limit"), std::string::npos) << run.out;
  run = crisp("run --robot fr3 --stall-limit -1 --duration 0.1 --fast");
  EXPECT_EQ(run.exit_code, 2) << run.out;
  const nlohmann::json r = runJson("run --robot fr3 --stall-limit 0.2 --duration 0.2 --fast");
  EXPECT_DOUBLE_EQ(r["loop"]["stall_limit_s"].get<double>(), 0.2);
  EXPECT_EQ(r["loop"]["stalls"], 0);
}

// A bare arm's log is the layout from before the gripper, column for column.
TEST(RunCli, ALogOfARobotWithoutAGripperHasNoGripperColumns) {
  const std::string log = temp("crisp_run_flange_log.csv");
  const nlohmann::json r =
      runJson("run --robot fr3_flange --demo circle --duration 0.3 --fast --log " + log);
  EXPECT_FALSE(r.contains("gripper")) << r.dump();
  const Csv csv = readCsv(log);
  EXPECT_EQ(csv.header, expectedColumns(7));
  ASSERT_EQ(csv.rows.size(), 300u);
  for (const std::vector<double>& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size());
}

// The pick-and-place's log: the fingers close on the 5 cm cube (the opening stops at it,
// short of the closing target), squeeze with the script's 42 N and the verdict is held
// (code 3) through the hold, then the hand opens again at the place.
TEST(RunCli, TheLogOfAPickAndPlaceShowsTheGraspInTheGrippersColumns) {
  const std::string log = temp("crisp_run_pick_log.csv");
  const nlohmann::json r =
      runJson("run --robot fr3 --demo pick-and-place --scene table-cube --fast --log " + log);
  ASSERT_TRUE(r["pick_and_place"]["success"].get<bool>()) << r.dump();
  const Csv csv = readCsv(log);
  ASSERT_EQ(csv.header, expectedColumnsWithGripper(7));
  ASSERT_EQ(csv.rows.size(), r["ticks"].get<std::size_t>());
  const std::size_t opening = columnOf(csv.header, "gripper_opening");
  const std::size_t target = columnOf(csv.header, "gripper_target");
  const std::size_t force = columnOf(csv.header, "gripper_force");
  const std::size_t grasp = columnOf(csv.header, "gripper_grasp");
  std::size_t held_rows = 0;
  double held_opening_min = 1, held_opening_max = 0;
  for (const std::vector<double>& row : csv.rows) {
    ASSERT_EQ(row.size(), csv.header.size());
    ASSERT_GE(row[grasp], 0.0);
    ASSERT_LE(row[grasp], 4.0);  // a GraspState code
    ASSERT_GE(row[opening], -0.005);
    ASSERT_LE(row[opening], 0.085);
    if (row[grasp] != 3.0) continue;
    ++held_rows;
    held_opening_min = std::min(held_opening_min, row[opening]);
    held_opening_max = std::max(held_opening_max, row[opening]);
    EXPECT_LT(row[target], row[opening] - 0.002);  // stopped short of the closing target
    EXPECT_NEAR(row[force], 42.0, 42.0 * 0.05);
  }
  EXPECT_GT(held_rows, 2000u);         // at least the 2 s hold
  EXPECT_GT(held_opening_min, 0.045);  // the cube's 5 cm between the fingers
  EXPECT_LT(held_opening_max, 0.051);
  EXPECT_GT(csv.rows.front()[opening], 0.07);  // open at the start
  EXPECT_GT(csv.rows.back()[opening], 0.07);   // and again after the place
}

TEST(RunCli, JointTargetsFromACsvAreReached) {
  const std::string targets = temp("crisp_run_joints.csv");
  writeFile(targets,
            "t,q1,q2,q3,q4,q5,q6,q7\n"
            "0.2,0.1,-0.7,0.1,-2.3,0.1,1.6,0.8\n");
  const std::string log = temp("crisp_run_joints_log.csv");
  const nlohmann::json r = runJson("run --robot fr3 --preset joint_impedance --targets " + targets +
                                   " --duration 3 --fast --log " + log);
  ASSERT_TRUE(r["tracking"].contains("joint_rms_rad"));
  const Csv csv = readCsv(log);
  const std::vector<double>& last = csv.rows.back();
  const std::vector<double> target = {0.1, -0.7, 0.1, -2.3, 0.1, 1.6, 0.8};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(last[1 + i], target[i], 0.02) << "q" << i + 1;
}

TEST(RunCli, StreamedTargetsAndParametersOnStdin) {
  const nlohmann::json r = runJson(
      "run --robot fr3 --targets - --duration 1.5 --fast", 0,
      "{\"pose\": [0.32, 0.02, 0.47, 1, 0, 0, 0]}\n{\"parameters\": {\"task.k_pos_x\": 800}}\n");
  EXPECT_TRUE(r["faults"].empty()) << r.dump();
  EXPECT_FALSE(r.contains("input_error"));
}

TEST(RunCli, NaNOnStdinGoesToTheSafeStateAndFails) {
  const nlohmann::json r = runJson("run --robot fr3 --targets - --duration 3", 1,
                                   "{\"pose\": [0.32, 0.02, 0.47, 1, 0, 0, 0]}\n"
                                   "{\"pose\": [0.32, NaN, 0.47, 1, 0, 0, 0]}\n");
  ASSERT_EQ(r["faults"].size(), 1u);
  EXPECT_EQ(r["faults"][0]["reason"], "external");
  EXPECT_NE(r["input_error"].get<std::string>().find("stdin:2:"), std::string::npos);
  EXPECT_EQ(r["stopped_by"], "fault");
}

// Bad gripper targets on stdin, each an invalid line naming the field and the bound: the run
// fails, also when --fast ends the loop before the line is read (the loop then has no tick
// left to fault at, and the exit status is the input's).
TEST(RunCli, ABadGripperLineFailsTheRunHoweverSoonTheLoopEnds) {
  const std::vector<std::pair<std::string, std::string>> lines = {
      {R"({"gripper": 1.5})", "gripper value 1.5 is outside [0, 1] (0 closed, 1 open)"},
      {R"({"gripper": -0.1})", "gripper value -0.1 is outside [0, 1]"},
      {R"({"gripper": {"opening": 0.2}})",
       "gripper opening 0.2 m is outside the gripper's range [0, 0.08] m"},
      {R"({"gripper": {"opening": 0.04, "force": 1e308}})", "gripper force 1e+308 N is outside"},
      {R"({"gripper": {"opening": 0.04, "speed": -1}})", "gripper speed -1 m/s is outside"},
      {R"({"gripper": NaN})", "NaN and Inf are not JSON numbers"},
      {R"({"gripper": "0.5"})", "\"gripper\" must be a number"},
      {R"({"gripper": {"speed": 0.05}})", "give \"value\" (0 closed, 1 open) or \"opening\""},
  };
  for (const double duration : {0.005, 1.0}) {
    for (const auto& [line, message] : lines) {
      const nlohmann::json r =
          runJson("run --robot fr3 --targets - --fast --duration " + std::to_string(duration), 1,
                  line + "\n");
      ASSERT_TRUE(r.contains("input_error")) << line << ": " << r.dump();
      EXPECT_NE(r["input_error"].get<std::string>().find("stdin:1: "), std::string::npos) << line;
      EXPECT_NE(r["input_error"].get<std::string>().find(message), std::string::npos)
          << line << ": " << r["input_error"];
    }
  }
  // A robot without a gripper: any gripper target is an invalid line.
  const nlohmann::json r =
      runJson("run --robot fr3_flange --targets - --duration 0.5", 1, "{\"gripper\": 0.5}\n");
  EXPECT_NE(r["input_error"].get<std::string>().find("this robot has no gripper"),
            std::string::npos)
      << r["input_error"];
  ASSERT_EQ(r["faults"].size(), 1u);
  EXPECT_EQ(r["faults"][0]["reason"], "external");
}

// Issue 18: lifting the controller's limits, then a 1e6 N wrench, used to command 9.4 MNm
// in steps of 210,412 Nm per tick. Now the change is refused (said on stderr, counted), the
// wrench is an invalid line (the safe state), and no torque written leaves the hard layer:
// the effort limits, 1 Nm per tick.
TEST(RunCli, AnAttemptToLiftTheLimitsIsRefusedAndTheTorqueStaysOnTheHardFloor) {
  const std::string log = temp("crisp_run_lift_attempt.csv");
  const std::string err = temp("crisp_run_lift_attempt_stderr.txt");
  const CommandResult run =
      crisp("run --robot fr3 --targets - --duration 2 --fast --json --log " + log,
            "{\"parameters\":{\"limit_torques\":false,\"max_delta_tau\":-1}}\n"
            "{\"wrench\":[1e6,0,0,0,0,0]}\n",
            err);
  EXPECT_EQ(run.exit_code, 1) << run.out;
  const nlohmann::json r = nlohmann::json::parse(run.out);
  std::ifstream err_file(err);
  const std::string stderr_text((std::istreambuf_iterator<char>(err_file)),
                                std::istreambuf_iterator<char>());
  EXPECT_NE(stderr_text.find("stdin:1: parameters refused: max_delta_tau must be in (0, 1] Nm per "
                             "tick (got -1)"),
            std::string::npos)
      << stderr_text;
  EXPECT_EQ(r["parameter_changes"], 0);
  EXPECT_EQ(r["parameter_changes_refused"], 1);
  ASSERT_EQ(r["parameter_refusals"].size(), 1u);
  EXPECT_NE(r["input_error"].get<std::string>().find(
                "stdin:2: \"wrench\" force 1e+06 N exceeds the robot's bound of 870 N"),
            std::string::npos)
      << r["input_error"];
  ASSERT_EQ(r["faults"].size(), 1u);
  EXPECT_EQ(r["faults"][0]["reason"], "external");
  EXPECT_LE(r["max_torque_step_nm"].get<double>(), 1.0 + 1e-9);
  EXPECT_LE(r["max_torque_nm"].get<double>(), 87.0);
  EXPECT_TRUE(r["hard_limit"].contains("torque_clamped_ticks"));
  EXPECT_TRUE(r["hard_limit"].contains("rate_clamped_ticks"));

  const Csv csv = readCsv(log);
  ASSERT_EQ(csv.rows.size(), r["ticks"].get<std::size_t>());
  const double effort[7] = {87, 87, 87, 87, 12, 12, 12};
  double torque_over = -1e300, step = 0.0;
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    for (double v : csv.rows[k]) ASSERT_TRUE(std::isfinite(v)) << "row " << k;  // no divergence
    for (int i = 0; i < 7; ++i) {
      const double tau = csv.rows[k][22 + i];  // tau_cmd1..7
      torque_over = std::max(torque_over, std::abs(tau) - effort[i]);
      if (k > 0) step = std::max(step, std::abs(tau - csv.rows[k - 1][22 + i]));
    }
  }
  EXPECT_LE(torque_over, 0.0);
  EXPECT_LE(step, 1.0 + 1e-9);
}

TEST(RunCli, ABadTargetFileNamesItsLineAndColumnAndNothingStarts) {
  const std::string bad = temp("crisp_run_bad.csv");
  writeFile(bad, "t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,1,0,0,0\n1,0.3,nan,0.5,1,0,0,0\n");
  CommandResult run = crisp("run --robot fr3 --targets " + bad);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find(bad + ":3: column 3 (y)"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("ticks"), std::string::npos) << run.out;

  writeFile(bad, "t,x,y,z\n0,0.3,0,0.5\n");
  run = crisp("run --robot fr3 --targets " + bad);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find(":1: the header must be"), std::string::npos) << run.out;

  writeFile(bad, "t,q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,0,0\n");  // q4 = 0 is beyond its limit
  run = crisp("run --robot fr3 --targets " + bad);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find(":2: column 5 (q4)"), std::string::npos) << run.out;
}

TEST(RunCli, UsageErrorsListWhatIsValid) {
  CommandResult run = crisp("run --robot fr3 --preset nope");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.out.find("cartesian_impedance"), std::string::npos) << run.out;
  run = crisp("run --robot fr3 --rate 50");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.out.find("--rate"), std::string::npos) << run.out;
  run = crisp("run --robot fr3 --demo spiral");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.out.find("figure-eight"), std::string::npos) << run.out;
  run = crisp("run --robot fr3 --backend can0");
  EXPECT_EQ(run.exit_code, 2);
  run = crisp("run --robot fr3 --watchdog pose=x");
  EXPECT_EQ(run.exit_code, 2);
  run = crisp("run --robot fr3 --targets a.csv --demo step");
  EXPECT_EQ(run.exit_code, 2);
}

// Two writers for one target mailbox (the arm would alternate between their targets): bad
// usage, refused before the loop starts, naming both.
TEST(RunCli, DdsAndStdinTargetsTogetherAreRefusedNamingBoth) {
  const std::string ns = "refused_" + std::to_string(getpid());
  const CommandResult run = crisp("run --robot fr3 --dds --domain 211 --namespace " + ns +
                                  " --targets - --duration 1 --no-status");
  EXPECT_EQ(run.exit_code, 2) << run.out;
#ifdef CRISP_TEST_WITH_DDS
  EXPECT_NE(run.out.find("pose targets: 'stdin' cannot write them, 'DDS topics' already does "
                         "(one writer per mailbox)"),
            std::string::npos)
      << run.out;
#else  // CRISP_DDS=OFF: --dds itself is refused, by name
  EXPECT_NE(run.out.find("--dds: this crisp was built without Cyclone DDS"), std::string::npos)
      << run.out;
#endif
  EXPECT_EQ(run.out.find("ticks"), std::string::npos) << run.out;  // nothing ran
}

TEST(RunCli, AnOutOfRangeParameterInAConfigIsAnErrorBeforeStarting) {
  const std::string config = temp("crisp_run_config.yaml");
  writeFile(config, "task.k_pos_x: -5\n");
  const CommandResult run = crisp("run --robot fr3 --config " + config + " --duration 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.out.find("k_pos_x"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("ticks"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace crisp
