// The hand as users see it through the crisp binary: the scripted pick-and-place on the
// table-cube scene lifts the cube and puts it down where it was told, `crisp bench grasp`
// reports its keys, an episode recorded of it holds the cube rising and the gripper's
// columns, JSON lines move the gripper, and wrong uses say what is missing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "record_test_support.hpp"
#include "shell_command.hpp"

namespace crisp {
namespace {

using nlohmann::json;

// out: stdout and stderr; with --json in the arguments stdout alone (the summary).
test::CommandResult crisp(const std::string& arguments, const std::string& input = "") {
  const bool json_only = arguments.find("--json") != std::string::npos;
  std::string command =
      std::string(CRISP_BINARY) + " " + arguments + (json_only ? " 2>/dev/null" : " 2>&1");
  if (!input.empty()) command = "printf '%s' '" + input + "' | " + command;
  return test::runShell(command);
}

json parse(const test::CommandResult& run) {
  try {
    return json::parse(run.out);
  } catch (const std::exception&) {
    ADD_FAILURE() << "not JSON: " << run.out;
    return json::object();
  }
}

TEST(PickAndPlaceCli, TheDemoLiftsTheCubeAndPutsItDownAtThePlaceTarget) {
  const test::CommandResult run =
      crisp("run --robot fr3 --demo pick-and-place --scene table-cube --seed 3 --fast --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json j = parse(run);
  const json& p = j["pick_and_place"];
  EXPECT_TRUE(p["held"].get<bool>()) << p;
  EXPECT_EQ(p["grasp"], "held");
  EXPECT_GE(p["lift_m"].get<double>(), 0.05);
  EXPECT_LT(p["slip_mm"].get<double>(), 1.0);
  EXPECT_NEAR(p["grasp_force_n"].get<double>(), 42.0, 1.0);  // 0.6 of the continuous 70 N
  EXPECT_TRUE(p["placed"].get<bool>()) << p;
  EXPECT_LE(p["place_error_m"].get<double>(), 0.01);
  EXPECT_NEAR(p["final_height_m"].get<double>(), 0.0, 0.005);
  EXPECT_TRUE(p["success"].get<bool>());
  EXPECT_TRUE(j["faults"].empty());
}

TEST(PickAndPlaceCli, TheTextSummaryPrintsTheVerdictAndTheCubesHeight) {
  const test::CommandResult run =
      crisp("run --robot fr3 --demo pick-and-place --scene table-cube --fast --no-status");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("  pick       held: cube 0.1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("  verdict    pick-and-place succeeded"), std::string::npos) << run.out;
}

TEST(PickAndPlaceCli, WithoutACubeOrAGripperItSaysWhatIsMissing) {
  const test::CommandResult no_cube = crisp("run --robot fr3 --demo pick-and-place --fast");
  EXPECT_EQ(no_cube.exit_code, 2) << no_cube.out;
  EXPECT_NE(no_cube.out.find("--demo pick-and-place: needs a cube to pick: --scene table-cube"),
            std::string::npos)
      << no_cube.out;
  const test::CommandResult no_hand =
      crisp("run --robot fr3_flange --demo pick-and-place --scene table-cube --fast");
  EXPECT_EQ(no_hand.exit_code, 2) << no_hand.out;
  EXPECT_NE(no_hand.out.find("robot fr3_flange has no gripper"), std::string::npos) << no_hand.out;
}

TEST(PickAndPlaceCli, BenchGraspReportsItsKeys) {
  const test::CommandResult run = crisp("bench grasp --robot fr3 --trials 2 --seed 5 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json j = parse(run);
  for (const char* key :
       {"trials", "successes", "success_rate", "slip_mm_max", "grasp_force_n", "trial_s"})
    EXPECT_TRUE(j.contains(key)) << key << " missing: " << j;
  EXPECT_EQ(j["trials"], 2);
  EXPECT_EQ(j["successes"], 2);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 1.0);
  EXPECT_LT(j["slip_mm_max"].get<double>(), 1.0);
  ASSERT_EQ(j["per_trial"].size(), 2u);
  // Each trial: the keys of crisp run's pick_and_place (one function builds both), and its own.
  for (const char* key :
       {"success", "held", "placed", "grasp", "lift_m", "slip_mm", "grasp_force_n", "place_error_m",
        "final_height_m", "seed", "cube", "trial_s", "wall_s", "fault"})
    EXPECT_TRUE(j["per_trial"][0].contains(key)) << key << " missing: " << j["per_trial"][0];
  EXPECT_EQ(j["per_trial"][1]["seed"], 6);
  EXPECT_TRUE(j["per_trial"][0]["fault"].is_null());
  // Two seeds, two cube poses.
  EXPECT_NE(j["per_trial"][0]["cube"]["x_m"], j["per_trial"][1]["cube"]["x_m"]);
  EXPECT_GT(j["trial_s"].get<double>(), 5.0);
  const test::CommandResult bad = crisp("bench grasp --trials 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.out.find("--trials must be within 1..1000"), std::string::npos) << bad.out;
}

TEST(PickAndPlaceCli, ARecordedEpisodeHoldsTheCubeRisingAndTheGrippersColumns) {
  const auto dir = test::freshDirectory("cli_pick");
  const test::CommandResult run =
      crisp("record --robot fr3 --demo pick-and-place --scene table-cube --fast --json --out " +
            dir.string() + " --episode-length 11 --episodes 1 --fps 20");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const std::string path = parse(run)["recording"]["path"];
  const test::CommandResult check = test::checkEpisodes(
      path, "demo_0:220", 20, 7, "fr3", "cartesian_impedance", 1000.0, "--gripper --object");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  // The cube rises at least 5 cm while the gripper holds it, and the gripper's action column
  // goes from open to closed and back.
  const test::CommandResult values = test::runShell(
      "/usr/bin/python3 -c \"import h5py; d = h5py.File('" + path +
      "')['data/demo_0']; o = d['obs']; z = o['object_pose'][:, 2]; g = o['gripper_grasp'][:, 0]; "
      "a = d['actions'][:, 7]; print(round(float(z.max() - z[0]), 3) >= 0.05, (g == 3).sum() > "
      "20, a[0] == 1.0, a.min() == 0.0, a[-1] == 1.0)\"");
  EXPECT_EQ(values.out, "True True True True True\n");
}

// In real time (--fast would outrun the line and end first).
TEST(PickAndPlaceCli, JsonLinesMoveTheGripperAndBadValuesAreRefused) {
  const test::CommandResult run =
      crisp("run --robot fr3 --duration 1.5 --targets - --json", "{\"gripper\": 0.5}\n");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json j = parse(run);
  ASSERT_TRUE(j.contains("gripper")) << j;
  EXPECT_NEAR(j["gripper"]["target_m"].get<double>(), 0.04, 1e-9);  // 0.5 of 0.08 m
  EXPECT_NEAR(j["gripper"]["opening_m"].get<double>(), 0.04, 2e-3) << j["gripper"];
  const test::CommandResult bad =
      crisp("run --robot fr3 --duration 1 --targets -", "{\"gripper\": 1.5}\n");
  EXPECT_EQ(bad.exit_code, 1) << bad.out;
  EXPECT_NE(bad.out.find("stdin:1: \"gripper\": gripper value 1.5 is outside [0, 1]"),
            std::string::npos)
      << bad.out;
  const test::CommandResult strong = crisp("run --robot fr3 --duration 1 --targets -",
                                           "{\"gripper\": {\"value\": 0, \"force\": 500}}\n");
  EXPECT_EQ(strong.exit_code, 1) << strong.out;
  EXPECT_NE(strong.out.find("gripper force 500 N is outside [0, 140] N"), std::string::npos)
      << strong.out;
  const test::CommandResult none =
      crisp("run --robot fr3_flange --duration 1 --targets -", "{\"gripper\": 0}\n");
  EXPECT_EQ(none.exit_code, 1) << none.out;
  EXPECT_NE(none.out.find("this robot has no gripper"), std::string::npos) << none.out;
}

}  // namespace
}  // namespace crisp
