// --video FILE.mp4 [--video-camera NAME] through the crisp binary (run, teleop, record, bench
// grasp): the file decoded back by FFmpeg's libraries as a player reads it: H.264 in MP4,
// the camera's size and fps, duration x fps frames (within one), the frames following the arm;
// and bad inputs refused naming the option.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "png_file.hpp"
#include "record_test_support.hpp"
#include "video_decoder.hpp"

namespace crisp {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

test::CommandResult crisp(const std::string& arguments) {
  return test::runShell(std::string(CRISP_BINARY) + " " + arguments + " 2>&1");
}

// The summary JSON at the end of a run's output (stderr's lines come first).
json summaryOf(const test::CommandResult& run) {
  const std::size_t brace = run.out.rfind("\n{\n");
  return json::parse(brace == std::string::npos ? run.out : run.out.substr(brace + 1));
}

// The largest difference between one frame and the next, and the frames' count.
double largestStep(const test::DecodedVideo& video) {
  double largest = 0.0;
  for (std::size_t i = 1; i < video.frames.size(); ++i)
    largest = std::max(largest, test::meanAbsoluteDifference(video.frames[i - 1], video.frames[i]));
  return largest;
}

void expectPlayableH264(const test::DecodedVideo& video, int width, int height, double fps) {
  EXPECT_EQ(video.codec, "h264");
  EXPECT_THAT(video.format, HasSubstr("mp4"));
  EXPECT_EQ(video.pixel_format, "yuv420p");  // what every standard player takes
  EXPECT_EQ(video.width, width);
  EXPECT_EQ(video.height, height);
  EXPECT_NEAR(video.fps, fps, 1e-6);
}

TEST(VideoCli, RunWritesDurationTimesFpsFramesThatFollowTheArm) {
  const std::string dir = test::freshDirectory("video_run").string();
  const std::string path = dir + "/figure_eight.mp4";
  const test::CommandResult run =
      crisp("run --robot fr3 --scene table-cube --demo figure-eight --fast --duration 2 --video " +
            path + " --video-camera front:160x120 --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json video = summaryOf(run).at("video");
  EXPECT_EQ(video["path"], path);
  EXPECT_EQ(video["camera"], "front");
  EXPECT_EQ(video["fps"], 30.0);
  EXPECT_EQ(video["dropped"], 0);  // --fast: the loop waits for the renderer
  EXPECT_TRUE(video["error"].is_null());

  const test::DecodedVideo decoded = test::decodeVideo(path);
  expectPlayableH264(decoded, 160, 120, 30.0);
  EXPECT_EQ(decoded.frames.size(), video["frames"].get<std::size_t>());
  EXPECT_LE(std::abs(static_cast<double>(decoded.frames.size()) - 2.0 * 30.0), 1.0)
      << decoded.frames.size() << " frames for 2 s at 30 fps";
  // Frame k at k / fps: the timeline is the run's.
  ASSERT_GE(decoded.times_s.size(), 2u);
  EXPECT_NEAR(decoded.times_s.front(), 0.0, 1e-9);
  EXPECT_NEAR(decoded.times_s.back(), (decoded.frames.size() - 1) / 30.0, 1e-3);
  // The arm draws its figure eight in front of the camera: the pictures change with it.
  const std::size_t middle = decoded.frames.size() / 2;
  EXPECT_GT(test::meanAbsoluteDifference(decoded.frames.front(), decoded.frames[middle]), 1.0);
  EXPECT_GT(largestStep(decoded), 0.2);
  test::writePng(dir + "/figure_eight_middle.png", decoded.frames[middle].data(), decoded.width,
                 decoded.height);
  std::cout << "a frame: " << dir << "/figure_eight_middle.png; first to middle "
            << test::meanAbsoluteDifference(decoded.frames.front(), decoded.frames[middle])
            << ", largest step " << largestStep(decoded) << "\n";
}

TEST(VideoCli, AloneItFilmsTheRobotsFirstCameraAndAStillArmGivesStillFrames) {
  // No --camera, no --record-episodes: fr3's first camera (wrist) at its preset size.
  const std::string dir = test::freshDirectory("video_default").string();
  const std::string path = dir + "/hold.mp4";
  const test::CommandResult run =
      crisp("run --robot fr3 --fast --duration 1 --video " + path + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const json video = summaryOf(run).at("video");
  EXPECT_EQ(video["camera"], "wrist");
  const test::DecodedVideo decoded = test::decodeVideo(path);
  expectPlayableH264(decoded, 224, 224, 30.0);
  EXPECT_LE(std::abs(static_cast<double>(decoded.frames.size()) - 30.0), 1.0);
  // Holding its start pose, the arm (and the camera on its hand) stays: frame to frame only
  // the codec's noise, well below the moving arm's change above.
  EXPECT_LT(largestStep(decoded), 0.2);
  std::cout << "holding: largest step " << largestStep(decoded) << "\n";
}

TEST(VideoCli, TeleopRecordAndBenchGraspTakeItToo) {
  const std::string dir = test::freshDirectory("video_commands").string();
  test::CommandResult r = crisp("teleop fr3:sim fr3:sim --fast --duration 1 --video " + dir +
                                "/teleop.mp4 --video-camera side --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(summaryOf(r).at("video")["camera"], "side");
  test::DecodedVideo decoded = test::decodeVideo(dir + "/teleop.mp4");
  expectPlayableH264(decoded, 224, 224, 30.0);
  EXPECT_LE(std::abs(static_cast<double>(decoded.frames.size()) - 30.0), 1.0);
  EXPECT_GT(largestStep(decoded), 0.2);  // the virtual operator moves the follower
  std::cout << "teleop: largest step " << largestStep(decoded) << "\n";

  r = crisp("record --out " + dir + " --robot fr3 --demo circle --fast --duration 1 " +
            "--episode-length 0.5 --episodes 1 --camera wrist:64x48 --video " + dir +
            "/record.mp4 --video-camera front:96x64 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json summary = summaryOf(r);
  EXPECT_EQ(summary.at("recording")["frames_failed"], 0);
  EXPECT_EQ(summary.at("video")["camera"], "front");
  decoded = test::decodeVideo(dir + "/record.mp4");
  expectPlayableH264(decoded, 96, 64, 30.0);
  // The episodes stop the run after 0.5 s.
  const double run_s = summary.at("ticks").get<double>() / 1000.0;
  EXPECT_LE(std::abs(static_cast<double>(decoded.frames.size()) - run_s * 30.0), 1.0)
      << decoded.frames.size() << " frames for " << run_s << " s";

  // Every trial, one after the other, in one file.
  r = crisp("bench grasp --trials 2 --video " + dir + "/grasp.mp4 --video-camera front:64x48 " +
            "--json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json grasp = summaryOf(r);
  decoded = test::decodeVideo(dir + "/grasp.mp4");
  expectPlayableH264(decoded, 64, 48, 30.0);
  EXPECT_EQ(decoded.frames.size(), grasp.at("video")["frames"].get<std::size_t>());
  double trials_s = 0.0;
  for (const json& trial : grasp.at("per_trial")) trials_s += trial["trial_s"].get<double>();
  EXPECT_LE(std::abs(static_cast<double>(decoded.frames.size()) - trials_s * 30.0), 2.0)
      << decoded.frames.size() << " frames for " << trials_s << " s of two trials";
}

TEST(VideoCli, BadInputsAreRefusedNamingTheOption) {
  const std::string dir = test::freshDirectory("video_bad").string();
  const std::string run = "run --robot fr3 --fast --duration 0.1 ";
  test::CommandResult r = crisp(run + "--video " + dir + "/clip.avi");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out,
              HasSubstr("--video " + dir + "/clip.avi: expected a file name ending in .mp4"));
  r = crisp(run + "--video " + dir + "/no/such/folder/clip.mp4");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--video " + dir +
                               "/no/such/folder/clip.mp4: cannot write the file (No such file or "
                               "directory)"));
  r = crisp(run + "--video " + dir + "/clip.mp4 --video-camera eye");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--video-camera eye: robot 'fr3' has no camera 'eye' (its "
                               "cameras: wrist, front, side)"));
  r = crisp(run + "--video " + dir + "/clip.mp4 --video-camera wrist:225x224");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--video-camera wrist:225x224: H.264 (yuv420p) needs even image "
                               "sides"));
  r = crisp(run + "--video-camera wrist");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--video-camera requires --video"));
  r = crisp("run --robot gen3 --fast --duration 0.1 --video " + dir + "/clip.mp4");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--video: robot 'gen3' has no cameras"));
  // Nothing refused left a file behind.
  EXPECT_FALSE(std::filesystem::exists(dir + "/clip.mp4"));
}

}  // namespace
}  // namespace crisp
