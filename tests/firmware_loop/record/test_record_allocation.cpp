// Recording adds nothing to the heap on the loop thread: an FR3 loop on the MuJoCo plant
// (as fast as possible) feeding its sample ring at 30 fps and its control ring every tick while
// the recorder thread buffers episodes and writes them, with their control rows, to HDF5. Every
// malloc and operator new on the loop thread between its first and last tick is counted.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/record/episode_recorder.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "loop_test_support.hpp"
#include "record_test_support.hpp"

namespace crisp::record {
namespace {

TEST(RecordAllocation, SamplingAndWritingEpisodesAllocateNothingOnTheLoopThread) {
  const Model model = test::loadFr3();
  const control::ControllerParameters parameters =
      presets::loadRobotPreset(std::string(CRISP_DATA_DIR) + "/robots/fr3", "cartesian_impedance",
                               model)
          .parameters;
  control::Controller controller;
  controller.configure(model, parameters);
  sim::PlantOptions options;
  options.firmware_gravity_compensation = true;
  options.home = test::fr3Home();
  options.free_running = true;
  sim::MujocoPlant plant(test::robotFile("fr3", ".xml"), model, options);
  loop::BackendState initial;
  initial.q = test::fr3Home();
  initial.qd = VectorX::Zero(7);
  plant.configure(initial);

  loop::ControllerLaw law(controller);
  loop::LoopConfig config;
  config.max_ticks = 3000;
  config.sample_fps = 30.0;
  config.sample_capacity = 64;  // small: the loop waits for the recorder while it writes
  config.control_capacity = 256;
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  loop::ControlLoop loop(model, plant, law, config);

  const auto dir = test::freshDirectory("allocation");
  EpisodeLayout layout;
  layout.control = true;
  EpisodeFile file((dir / "episodes.hdf5").string(), "{}", layout);
  CommandQueue commands;
  ControlStream control(*loop.controlRing());
  RecorderConfig recorder_config;
  recorder_config.control = &control;
  recorder_config.announce = false;
  recorder_config.episode_length_s = 0.9;
  EpisodeRecorder recorder(recorder_config, file, *loop.sampleRing(), commands, nullptr);

  const long before = crisp::test::countedAllocations();
  recorder.start();
  loop.start();
  loop.join();
  const RecordingSummary s = recorder.finish();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
  EXPECT_EQ(loop.statistics().ticks, 3000u);
  EXPECT_EQ(s.episodes_saved, 3);  // 3 s: three of 0.9 s, the fourth unfinished
  EXPECT_EQ(s.episodes_unsaved_at_exit, 1);
  EXPECT_EQ(s.samples_written, 81u);
  EXPECT_EQ(s.samples_lost, 0u);
  EXPECT_EQ(loop.sampleRing()->drops(), 0u);
  // Every tick of the three episodes (27 samples of 0.9 s: ticks 0..867, 900..1767, 1800..2667).
  EXPECT_EQ(s.control_rows_written, 3u * 868u);
  EXPECT_EQ(s.control_rows_lost, 0u);
  EXPECT_EQ(loop.controlRing()->drops(), 0u);
}

}  // namespace
}  // namespace crisp::record
