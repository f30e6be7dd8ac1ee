// The cameras add nothing to the heap on the loop thread: an FR3 loop on the MuJoCo plant in
// real time, moving, with two cameras rendered into recorded episodes (the sample ring) and a
// third filmed into a video (the frame ring). Every malloc and operator new on the loop thread
// between its first and last tick is counted.
#include <gtest/gtest.h>

#include <filesystem>

#include "allocation_counter.hpp"

#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "crisp/session/episode_recording.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/session/video_recording.hpp"

namespace crisp::session {
namespace {

namespace fs = std::filesystem;

TEST(CameraAllocation, EpisodeCamerasAndAVideoAllocateNothingOnTheLoopThread) {
  setDataDirectoryOverride(CRISP_DATA_DIR);
  RigSpec spec;
  spec.robot = loadRobotDescription("fr3");
  spec.sim.scene = "table-cube";
  Rig rig = buildRig(spec);
  const fs::path dir =
      fs::temp_directory_path() / ("crisp_camera_allocation_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  control::Controller controller;
  controller.configure(*rig.model, rig.parameters.preset.parameters);
  loop::ControllerLaw law(controller);
  const loop::TargetSchedule schedule = loop::demoSchedule("figure-eight", rig.start_pose, 10.0);
  loop::LoopConfig config;
  config.max_ticks = 1500;  // 1.5 s in real time
  config.safety = rig.safety;
  config.gripper = loopGripper(rig);
  config.schedule = &schedule;
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  RecordingOptions recording;
  recording.directory = dir.string();
  recording.episode_length = 0.5;
  recording.cameras = {"wrist:64x64", "front:96x72"};
  configureRecording(recording, config);
  const VideoChoice choice{(dir / "allocation.mp4").string(), "side:96x72", nullptr};
  const CameraDescription camera = videoCamera(choice, rig.robot.cameras, rig.robot.name);
  configureVideo(camera, config);
  loop::ControlLoop loop(*rig.model, rig.driven(), law, config);

  std::unique_ptr<EpisodeRecording> episodes =
      EpisodeRecording::open(recording, loop,
                             {"run", rig.robot.name, rig.parameters.name, rig.driven().name(),
                              rig.rate_hz, &rig.parameters.preset.parameters, rig.model.get(),
                              nlohmann::json::object(), true, rig.robot.cameras, rig.plant},
                             false, nullptr);
  std::unique_ptr<VideoRecording> video =
      VideoRecording::open(choice, camera, loop, rig.plant, rig.driven().name());
  ASSERT_TRUE(episodes);
  ASSERT_TRUE(video);
  episodes->start();
  video->start();

  rig.driven().activate();
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const long during = crisp::test::countedAllocations() - before;
  const nlohmann::json recorded = episodes->finish();
  const nlohmann::json filmed = video->finish();

  EXPECT_EQ(during, 0);
  EXPECT_EQ(loop.statistics().ticks, 1500u);
  EXPECT_FALSE(loop.statistics().faulted());
  // The cameras did render meanwhile: episodes of images, and a video.
  EXPECT_GE(recorded["episodes_saved"].get<int>(), 2) << recorded.dump();
  EXPECT_EQ(recorded["frames_failed"], 0);
  EXPECT_GE(recorded["samples_written"].get<int>(), 30) << recorded.dump();
  EXPECT_GE(filmed["frames"].get<int>(), 30) << filmed.dump();
  std::cout << "episodes: " << recorded["samples_written"]
            << " samples with 2 cameras; video: " << filmed["frames"] << " frames, "
            << filmed["dropped"] << " dropped\n";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace crisp::session
