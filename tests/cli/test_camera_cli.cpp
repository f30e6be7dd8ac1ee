// The simulator's cameras through the crisp binary: crisp info lists them, --camera on run,
// teleop and record chooses them, and bad choices are refused naming the option.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "record_test_support.hpp"

namespace crisp {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

test::CommandResult crisp(const std::string& arguments) {
  return test::runShell(std::string(CRISP_BINARY) + " " + arguments + " 2>&1");
}

TEST(CameraCli, InfoListsTheCamerasWithSizeAndRate) {
  for (const char* robot : {"fr3", "panda"}) {
    const test::CommandResult run = crisp(std::string("info --robot ") + robot + " --json");
    ASSERT_EQ(run.exit_code, 0) << run.out;
    const json cameras = json::parse(run.out).at("cameras");
    ASSERT_EQ(cameras.size(), 3u) << run.out;
    EXPECT_EQ(cameras[0]["name"], "wrist");
    for (const json& camera : cameras) {
      EXPECT_GT(camera["width"].get<int>(), 0);
      EXPECT_GT(camera["height"].get<int>(), 0);
      EXPECT_GT(camera["fps"].get<double>(), 0.0);
    }
  }
  // A robot without cameras lists none.
  EXPECT_TRUE(json::parse(crisp("info --robot gen3 --json").out).at("cameras").empty());
}

TEST(CameraCli, BadChoicesAreBadUsageNamingTheOption) {
  const std::string dir = test::freshDirectory("camera_bad").string();
  const std::string run =
      "run --robot fr3 --fast --duration 0.1 --episode-length 0.05 "
      "--record-episodes " +
      dir;
  test::CommandResult r = crisp(run + " --camera eye");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--camera eye: robot 'fr3' has no camera 'eye' (its cameras: "
                               "wrist, front, side)"));
  r = crisp(run + " --camera wrist:64by48");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("expected NAME or NAME:WIDTHxHEIGHT"));
  r = crisp("run --robot fr3 --fast --duration 0.1 --camera wrist");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--camera requires --record-episodes"));
  r = crisp("record --out " + dir +
            " --robot gen3 --fast --duration 0.1 --episode-length 0.05 "
            "--camera wrist");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("robot 'gen3' has no camera 'wrist' (its cameras: none)"));
  r = crisp(
      "teleop fr3:sim fr3:sim --fast --duration 0.1 --episode-length 0.05 "
      "--record-episodes " +
      dir + " --camera nope");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--camera nope: robot 'fr3' has no camera 'nope'"));
}

}  // namespace
}  // namespace crisp
