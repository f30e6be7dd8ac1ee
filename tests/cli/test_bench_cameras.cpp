// `crisp bench cameras` through the binary, at small durations: every camera at both sizes
// alone and beside the loop, the loop's figures in each case and without cameras, the goal's
// episode and the --fast throughput, consistent with each other; bad usage names the option.
// (The figures themselves are the bench's to measure, not this test's to bound.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "shell_command.hpp"

namespace crisp {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

test::CommandResult crisp(const std::string& arguments, bool with_stderr = true) {
  return test::runShell(std::string(CRISP_BINARY) + " " + arguments +
                        (with_stderr ? " 2>&1" : " 2>/dev/null"));
}

void expectLoopFigures(const json& loop, std::uint64_t ticks) {
  EXPECT_EQ(loop["ticks"], ticks) << loop.dump();
  for (const char* key : {"wakeup_latency_us", "compute_us"}) {
    const json& p = loop[key];
    EXPECT_GT(p["p50"].get<double>(), 0.0) << key;
    EXPECT_LE(p["p50"].get<double>(), p["p99"].get<double>()) << key;
    EXPECT_LE(p["p99"].get<double>(), p["max"].get<double>()) << key;
  }
  EXPECT_TRUE(loop["overruns"].is_number_unsigned());
}

TEST(BenchCameras, EveryCameraAtBothSizesAloneAndBesideTheLoop) {
  const test::CommandResult run = crisp(
      "bench cameras --robot fr3 --duration 0.5 --frames 4 --goal-duration 1 --fast-duration 0.5 "
      "--json",
      false);
  const json result = json::parse(run.out);
  SCOPED_TRACE(result.dump(1));
  EXPECT_EQ(result["robot"], "fr3");
  EXPECT_THAT(result["renderer"].get<std::string>(), HasSubstr("EGL"));
  expectLoopFigures(result["baseline"], 500);
  ASSERT_EQ(result["cameras"].size(), 6u);  // wrist, front, side at 224x224 and 640x480
  int large = 0;
  for (const json& row : result["cameras"]) {
    large += row["width"] == 640 && row["height"] == 480;
    const json& alone = row["alone"];
    EXPECT_EQ(alone["frames"], 4);
    const double ms = alone["ms_per_frame"], fps = alone["fps"];
    EXPECT_GT(ms, 0.0);
    // fps is frames over their total time, ms the median frame: the same order (median over
    // mean: a loaded machine's one slow frame among four lowers it), in their units.
    EXPECT_GT(fps * ms / 1000.0, 0.05) << row.dump();
    EXPECT_LT(fps * ms / 1000.0, 2.0) << row.dump();
    const json& with_loop = row["with_loop"];
    EXPECT_GE(with_loop["frames"].get<int>(), 1) << row.dump();
    EXPECT_GT(with_loop["ms_per_frame"].get<double>(), 0.0);
    expectLoopFigures(with_loop["loop"], 500);
  }
  EXPECT_EQ(large, 3);

  const json& goal = result["goal"];
  EXPECT_EQ(goal["cameras"], json({"wrist:224x224", "front:224x224"}));
  EXPECT_EQ(goal["fps"], 30.0);
  EXPECT_EQ(goal["samples_expected"], 30);
  EXPECT_EQ(goal["samples_written"].get<int>() + goal["samples_lost"].get<int>(), 30);
  const bool met = goal["samples_lost"] == 0 && goal["frames_failed"] == 0 &&
                   goal["episodes_saved"] == 1 && goal["episodes_lost"] == 0;
  EXPECT_EQ(goal["met"], met);
  EXPECT_EQ(run.exit_code, met ? 0 : 1);  // a goal not met is the bench's failure
  expectLoopFigures(goal["loop"], goal["loop"]["ticks"]);

  const json& fast = result["fast"];
  EXPECT_EQ(fast["samples_written"], 15);  // --fast waits for the cameras: nothing lost
  EXPECT_EQ(fast["samples_lost"], 0);
  EXPECT_GE(fast["simulated_s"].get<double>(), 0.5);
  EXPECT_NEAR(fast["simulated_s_per_wall_s"].get<double>(),
              fast["simulated_s"].get<double>() / fast["wall_s"].get<double>(), 1e-9);
  EXPECT_GT(fast["without_cameras_simulated_s_per_wall_s"].get<double>(), 0.0);
}

TEST(BenchCameras, BadUsageNamesTheOption) {
  test::CommandResult r = crisp("bench cameras --duration 0");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--duration must be within 0.1..600 s"));
  r = crisp("bench cameras --frames 0");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--frames must be within 1..10000"));
  r = crisp("bench cameras --robot gen3");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--robot gen3: the goal needs two cameras, the robot has 0"));
}

}  // namespace
}  // namespace crisp
