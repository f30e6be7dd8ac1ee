// --image-size: the episodes' frames stored at the policy's size. The same --fast run recorded
// twice (the simulator is deterministic), once as rendered and once resized: the stored frames
// are the rendered ones' 3 x 3 block means, (N, 24, 32, 3) for every camera; bad sizes are bad
// usage naming the option.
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

json recordingOf(const test::CommandResult& run) {
  const std::size_t brace = run.out.rfind("\n{\n") + 1;  // stderr's lines come first
  return json::parse(run.out.substr(brace)).at("recording");
}

TEST(ImageSizeCli, FramesAreStoredAtTheSizeAskedAsBlockMeansOfTheRenderedOnes) {
  const std::string dir = test::freshDirectory("image_size").string();
  const std::string run = "record --out " + dir +
                          " --robot fr3 --scene table-cube --demo figure-eight --fast "
                          "--duration 2 --episode-length 0.5 --episodes 1 --camera front:96x72 "
                          "--camera wrist:64x48 --json";
  const test::CommandResult rendered = crisp(run);
  ASSERT_EQ(rendered.exit_code, 0) << rendered.out;
  const test::CommandResult resized = crisp(run + " --image-size 32x24");
  ASSERT_EQ(resized.exit_code, 0) << resized.out;
  const json r = recordingOf(resized);
  EXPECT_EQ(r["frames_failed"], 0);
  ASSERT_EQ(r["cameras"].size(), 2u);
  EXPECT_EQ(r["cameras"][0], json({{"name", "front"},
                                   {"width", 32},
                                   {"height", 24},
                                   {"rendered_width", 96},
                                   {"rendered_height", 72},
                                   {"source", "simulator"},
                                   {"stale_samples", 0}}));
  const std::string script = R"(
import h5py, numpy as np, sys
full = h5py.File(sys.argv[1], "r")["data/demo_0"]
small = h5py.File(sys.argv[2], "r")["data/demo_0"]
n = small.attrs["num_samples"]
for name, (w, h) in {"front": (96, 72), "wrist": (64, 48)}.items():
    images = small["obs"][name + "_image"]
    assert images.shape == (n, 24, 32, 3) and images.dtype == np.uint8, images.shape
    assert images.chunks == (1, 24, 32, 3) and images.compression == "gzip", images.chunks
    big = full["obs"][name + "_image"][()].astype(float)
    assert big.shape == (n, h, w, 3), big.shape
    fy, fx = h // 24, w // 32
    means = big.reshape(n, 24, fy, 32, fx, 3).mean(axis=(2, 4))
    diff = np.abs(means - images[()].astype(float)).max()
    assert diff <= 0.5 + 1e-9, f"{name}: {diff} from the block means"
    assert np.abs(images[0].astype(int) - images[-1].astype(int)).sum() > 0, name
    print(name, images.shape, "within", diff)
print("ok")
)";
  const test::CommandResult check = test::runShell(
      "/usr/bin/python3 -c '" + script + "' " + recordingOf(rendered)["path"].get<std::string>() +
      " " + r["path"].get<std::string>() + " 2>&1");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  EXPECT_THAT(check.out, HasSubstr("ok"));
}

TEST(ImageSizeCli, BadSizesAndNoCameraAreBadUsageNamingTheOption) {
  const std::string dir = test::freshDirectory("image_size_bad").string();
  const std::string run =
      "record --out " + dir + " --robot fr3 --fast --duration 0.1 --episode-length 0.05";
  test::CommandResult r = crisp(run + " --camera wrist --image-size 224by224");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--image-size 224by224: expected WIDTHxHEIGHT with sides of 1 to "
                               "4096 pixels"));
  r = crisp(run + " --camera wrist --image-size 0x224");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--image-size 0x224"));
  r = crisp(run + " --image-size 224x224");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--image-size needs --camera NAME"));
  r = crisp("run --robot fr3 --fast --duration 0.1 --image-size 224x224");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--image-size requires --record-episodes"));
}

// In real time, with two cameras rendered at 96x72 and stored at 48x48 on the recorder's
// thread, one episode of 9 s: 8968 control rows, more than the loop's control ring holds (8192),
// so only the stream's own thread draining it while the recorder renders keeps them all.
TEST(ImageSizeCli, ARealTimeEpisodeLongerThanTheControlRingKeepsEveryRow) {
  const std::string dir = test::freshDirectory("image_size_realtime").string();
  const test::CommandResult run =
      crisp("record --out " + dir +
            " --robot fr3 --scene table-cube --demo figure-eight --duration 9.6 "
            "--episode-length 9 --episodes 1 --camera front:96x72 --camera wrist:96x72 "
            "--image-size 48x48 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json r = recordingOf(run);
  EXPECT_EQ(r["episodes_saved"], 1);
  EXPECT_EQ(r["frames_failed"], 0);
  EXPECT_EQ(r["samples_lost"], 0);
  EXPECT_EQ(r["control_rows_lost"], 0);
  // 270 samples, the last at tick round(269 * 1000 / 30) = 8967.
  EXPECT_EQ(r["control_rows_written"], 8968);
  const test::CommandResult check =
      test::checkEpisodes(r["path"], "demo_0:270", 30, 7, "fr3", "cartesian_impedance", 1000.0,
                          "--gripper --object --images front:48x48,wrist:48x48");
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

}  // namespace
}  // namespace crisp
