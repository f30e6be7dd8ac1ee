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
  EXPECT_THAT(r.out, HasSubstr("--camera requires --record-episodes DIR or --dds"));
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

// Two cameras at small sizes in a recorded run of the table-cube scene; the file read back by
// h5py: (N, H, W, 3) uint8 per camera, one frame a chunk, deflated, N = num_samples, one
// timestamp per frame equal to its sample's, the frames change as the arm moves, obs_keys
// name them.
TEST(CameraCli, EpisodesHoldTheCamerasFramesOnePerSample) {
  const std::string dir = test::freshDirectory("camera_episodes").string();
  const test::CommandResult run =
      crisp("record --out " + dir +
            " --robot fr3 --scene table-cube --demo figure-eight --fast "
            "--duration 2 --episode-length 0.5 --episodes 1 --camera wrist:64x48 --camera "
            "front:80x60 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const std::size_t brace = run.out.rfind("\n{\n") + 1;  // stderr's lines come first
  ASSERT_GT(brace, 0u) << run.out;
  const json recording = json::parse(run.out.substr(brace)).at("recording");
  EXPECT_EQ(recording["frames_failed"], 0);
  ASSERT_EQ(recording["cameras"].size(), 2u);
  const std::string path = recording["path"];
  const std::string script = R"(
import h5py, json, numpy as np, sys
f = h5py.File(sys.argv[1], "r")
demo = f["data/demo_0"]
n = demo.attrs["num_samples"]
assert n == 15, n
keys = json.loads(f["data"].attrs["env_args"])["env_kwargs"]["obs_keys"]
for name, (w, h) in {"wrist": (64, 48), "front": (80, 60)}.items():
    images = demo["obs"][name + "_image"]
    assert name + "_image" in keys, keys
    assert images.shape == (n, h, w, 3), images.shape
    assert images.dtype == np.uint8, images.dtype
    assert images.compression == "gzip" and images.chunks == (1, h, w, 3), images.chunks
    stamps = demo["image_timestamps"][name][()]
    assert np.array_equal(stamps, demo["timestamps"][()]), stamps
    frames = images[()].astype(int)
    assert frames.max() > 0
    assert np.abs(frames[0] - frames[-1]).sum() > 0, name + ": the arm moved, the frames did not"
print("ok")
)";
  const test::CommandResult check =
      test::runShell("/usr/bin/python3 -c '" + script + "' " + path + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_THAT(check.out, HasSubstr("ok"));
}

}  // namespace
}  // namespace crisp
