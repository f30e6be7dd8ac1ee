// In a running loop (real time: the renderers lag the loop by whole frames), the image stored
// with episode sample k is a render of the state of tick k, the tick that sample's
// proprioception comes from, and video frame j one of tick sampleTick(j): each is compared with
// a render made afterwards from the log's record of that tick, and with a render of the
// neighbouring sample's tick (which the arm has moved away from), so a frame drawn from a
// newer state (the state mailbox, the plant's own mjData) fails.
#include <hdf5.h>

#include <gtest/gtest.h>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "crisp/loop/sample_clock.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/run_session.hpp"
#include "crisp/sim/camera_renderer.hpp"
#include "video_decoder.hpp"

namespace crisp::session {
namespace {

namespace fs = std::filesystem;

template <typename T>
std::vector<T> readDataset(hid_t file, const std::string& name, hid_t type) {
  const hid_t set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(set, 0) << name;
  const hid_t space = H5Dget_space(set);
  std::vector<T> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  EXPECT_GE(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0) << name;
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

struct RecordedRun {
  std::map<std::uint64_t, loop::TickRecord> log;  // every tick's record
  std::string episode_file, video_file;
  nlohmann::json recording, video;
};

// 1.5 s of the figure-eight in real time over the table-cube scene, recorded at 30 fps with
// the wrist and front cameras and filmed with the wrist camera at another size, every tick kept.
RecordedRun recordInRealTime(Rig& rig, const fs::path& dir) {
  SessionConfig config;
  config.duration_s = 1.5;
  config.targets.demo = "figure-eight";
  config.keep_log = true;
  config.recording.directory = dir.string();
  config.recording.fps = 30.0;
  config.recording.episode_length = 1.0;
  config.recording.cameras = {"wrist:48x48", "front:64x48"};
  config.video = VideoChoice{(dir / "run.mp4").string(), "wrist:96x96", nullptr};
  RunSession run(rig, config);
  run.start();
  RecordedRun recorded;
  loop::TickRecord record;
  const auto drain = [&] {
    while (run.loop().logRing()->pop(record)) recorded.log[record.tick] = record;
  };
  while (run.supervise()) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const RunReport& report = run.finish();
  drain();
  EXPECT_EQ(report.statistics->ring_drops, 0u);
  recorded.recording = report.recording;
  recorded.video = report.video;
  recorded.episode_file = report.recording.at("path");
  recorded.video_file = report.video.at("path");
  return recorded;
}

TEST(CameraAlignment, EachStoredFrameIsARenderOfItsOwnTicksState) {
  setDataDirectoryOverride(CRISP_DATA_DIR);
  RigSpec spec;
  spec.robot = loadRobotDescription("fr3");
  spec.sim.scene = "table-cube";
  Rig rig = buildRig(spec);
  const fs::path dir = fs::temp_directory_path() / ("crisp_alignment_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const RecordedRun run = recordInRealTime(rig, dir);
  ASSERT_EQ(run.recording["samples_lost"], 0) << run.recording.dump();
  ASSERT_EQ(run.recording["frames_failed"], 0);
  ASSERT_EQ(run.log.size(), 1500u);

  // Rendered afterwards, on this thread, from the log.
  sim::CameraRenderer renderer(*rig.plant,
                               {{"wrist", 48, 48}, {"front", 64, 48}, {"wrist", 96, 96}});
  const auto render = [&](std::uint64_t tick, std::size_t camera, int width, int height) {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * width * height);
    renderer.pose(run.log.at(tick));
    EXPECT_TRUE(renderer.render(camera, rgb.data()));
    return rgb;
  };

  // The episode: every frame of both cameras is exactly its own tick's render.
  const hid_t file = H5Fopen(run.episode_file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0) << run.episode_file;
  const std::vector<std::uint64_t> ticks =
      readDataset<std::uint64_t>(file, "data/demo_0/ticks", H5T_NATIVE_UINT64);
  ASSERT_EQ(ticks.size(), 30u);
  const struct {
    const char* name;
    std::size_t index;
    int width, height;
  } cameras[] = {{"wrist", 0, 48, 48}, {"front", 1, 64, 48}};
  for (const auto& camera : cameras) {
    const std::vector<std::uint8_t> stored = readDataset<std::uint8_t>(
        file, std::string("data/demo_0/obs/") + camera.name + "_image", H5T_NATIVE_UINT8);
    const std::size_t bytes = static_cast<std::size_t>(3) * camera.width * camera.height;
    ASSERT_EQ(stored.size(), ticks.size() * bytes) << camera.name;
    int own = 0, neighbour = 0;
    for (std::size_t k = 0; k < ticks.size(); ++k) {
      const std::uint8_t* frame = stored.data() + k * bytes;
      own += std::memcmp(frame, render(ticks[k], camera.index, camera.width, camera.height).data(),
                         bytes) == 0;
      const std::uint64_t other = k > 0 ? ticks[k - 1] : ticks[k + 1];
      neighbour +=
          std::memcmp(frame, render(other, camera.index, camera.width, camera.height).data(),
                      bytes) == 0;
    }
    EXPECT_EQ(own, static_cast<int>(ticks.size())) << camera.name;
    // The check can tell: a sample's neighbour shows the arm elsewhere.
    EXPECT_LT(neighbour, static_cast<int>(ticks.size()) / 2) << camera.name;
    std::cout << camera.name << ": " << own << " of " << ticks.size()
              << " frames equal their tick's render, " << neighbour
              << " their neighbour sample's\n";
  }
  H5Fclose(file);

  // The video (lossy): frame j is nearer to its own tick's render than to the renders of the
  // frames two before and two after it.
  const test::DecodedVideo video = test::decodeVideo(run.video_file);
  ASSERT_EQ(run.video["dropped"], 0) << run.video.dump();
  ASSERT_GE(video.frames.size(), 44u);
  int nearest_own = 0, compared = 0;
  double own_sum = 0.0;
  for (std::size_t j = 2; j + 2 < video.frames.size(); ++j) {
    const auto at = [&](std::size_t frame) {
      return render(loop::sampleTick(frame, 1000.0, 30.0), 2, 96, 96);
    };
    const double own = test::meanAbsoluteDifference(video.frames[j], at(j));
    const double before = test::meanAbsoluteDifference(video.frames[j], at(j - 2));
    const double after = test::meanAbsoluteDifference(video.frames[j], at(j + 2));
    nearest_own += own < before && own < after;
    own_sum += own;
    ++compared;
  }
  std::cout << "video: " << nearest_own << " of " << compared
            << " frames nearest their own tick's render (mean difference " << own_sum / compared
            << ")\n";
  EXPECT_GE(nearest_own, compared * 9 / 10);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace crisp::session
