// The recorder's parts in process: command lines, which ticks are samples, and the recorder
// fed by hand (every sample taken, a dropped one counted, discards never reach the file,
// demos numbered in the order saved), read back with h5py.
#include <gtest/gtest.h>

#include <fstream>

#include "crisp/loop/sample_clock.hpp"
#include "crisp/record/command_line_reader.hpp"
#include "crisp/record/episode_recorder.hpp"
#include "record_test_support.hpp"

namespace crisp::record {
namespace {

TEST(RecorderCommands, LinesAndKeysParse) {
  EXPECT_EQ(parseCommandLine("start")->kind, CommandKind::kStart);
  EXPECT_EQ(parseCommandLine("  save  # end of the first")->kind, CommandKind::kSave);
  EXPECT_EQ(parseCommandLine("discard")->kind, CommandKind::kDiscard);
  EXPECT_EQ(parseCommandLine("quit")->kind, CommandKind::kQuit);
  EXPECT_DOUBLE_EQ(parseCommandLine("wait 2.5")->seconds, 2.5);
  EXPECT_FALSE(parseCommandLine("   # a comment"));
  EXPECT_FALSE(parseCommandLine(""));
  EXPECT_EQ(commandForKey('r')->kind, CommandKind::kStart);
  EXPECT_EQ(commandForKey('q')->kind, CommandKind::kQuit);
  EXPECT_FALSE(commandForKey('x'));
}

TEST(RecorderCommands, BadLinesSayWhatWasExpected) {
  try {
    parseCommandLine("strat");
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("start, save, discard, quit, wait SECONDS"),
              std::string::npos);
  }
  EXPECT_THROW(parseCommandLine("wait"), CommandError);
  EXPECT_THROW(parseCommandLine("wait -1"), CommandError);
  EXPECT_THROW(parseCommandLine("save now"), CommandError);
  // In a file: the error names the file and the line.
  const auto dir = test::freshDirectory("parts_bad");
  const std::string path = (dir / "commands").string();
  std::ofstream(path) << "start\nwait 1\nsvae\n";
  CommandQueue queue;
  try {
    CommandLineReader reader(path, queue);
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find(path + " line 3"), std::string::npos) << e.what();
  }
}

TEST(SampleClock, SamplesAreTheTicksNearestToKOverFps) {
  EXPECT_EQ(loop::sampleTick(0, 1000, 30), 0u);
  EXPECT_EQ(loop::sampleTick(1, 1000, 30), 33u);
  EXPECT_EQ(loop::sampleTick(2, 1000, 30), 67u);
  EXPECT_EQ(loop::sampleTick(3, 1000, 30), 100u);
  EXPECT_EQ(loop::sampleTick(30, 1000, 30), 1000u);
  EXPECT_EQ(loop::sampleTick(7, 1000, 1000), 7u);
}

loop::TickRecord sampleAt(std::uint64_t k) {
  loop::TickRecord r;
  r.tick = loop::sampleTick(k, 1000, 30);
  r.t = static_cast<double>(r.tick) / 1000.0;
  r.dof = 7;
  for (int i = 0; i < 7; ++i) r.q[i] = 0.1 * i + 1e-3 * static_cast<double>(k);
  r.target_position[0] = 0.5;
  return r;
}

TEST(EpisodeRecorder, CommandsAtSampleBoundariesDiscardsNeverReachTheFile) {
  const auto dir = test::freshDirectory("parts_commands");
  const std::string path = (dir / "episodes.hdf5").string();
  EpisodeFile file(path,
                   R"({"env_name":"crisp/fr3","type":"crisp","env_kwargs":{"robot":"fr3",)"
                   R"("preset":"cartesian_impedance","rate_hz":1000.0,"fps":30.0,)"
                   R"("controller":{"k":1},"obs_keys":["joint_positions","joint_velocities",)"
                   R"("joint_torques","joint_torques_commanded","ee_pos","ee_quat","target_pos",)"
                   R"("target_quat","external_wrench"],)"
                   R"("action_columns":["x","y","z","qx","qy","qz","qw"]}})",
                   EpisodeLayout{7, false, 0.0, 0.08, false, {}, true});
  loop::SpscRing<loop::TickRecord> ring(512);
  // The control stream: every tick, the samples' own records at theirs (as the loop pushes).
  loop::SpscRing<loop::TickRecord> control_ring(8192);
  ControlStream control(control_ring);
  CommandQueue queue;
  for (const char* line : {"start", "wait 1", "save", "start", "wait 0.5", "discard", "start",
                           "wait 0.5", "save", "wait 0.2", "quit"})
    queue.push(*parseCommandLine(line));
  bool quit = false;
  RecorderConfig config;
  config.announce = false;
  config.control = &control;
  EpisodeRecorder recorder(config, file, ring, queue, [&quit] { quit = true; });
  std::uint64_t tick = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const loop::TickRecord sample = sampleAt(k);
    for (; tick < sample.tick; ++tick) {
      loop::TickRecord between = sample;
      between.tick = tick;
      between.t = static_cast<double>(tick) / 1000.0;
      between.q[0] = -1.0;  // not a sample's
      ASSERT_TRUE(control_ring.push(between));
    }
    ASSERT_TRUE(control_ring.push(sample));
    ++tick;
    ASSERT_TRUE(ring.push(sample));
  }
  const RecordingSummary s = recorder.finish();  // takes what is in the ring
  EXPECT_TRUE(quit);
  EXPECT_EQ(s.episodes_saved, 2);
  EXPECT_EQ(s.episodes_discarded, 1);
  EXPECT_EQ(s.samples_written, 45u);
  EXPECT_EQ(s.samples_expected, 45u);
  EXPECT_EQ(s.samples_lost, 0u);
  // Each saved demo's ticks, first sample to last: 30 samples span 968, 15 span 468.
  EXPECT_EQ(s.control_rows_written, 968u + 468u);
  EXPECT_EQ(s.control_rows_lost, 0u);
  ASSERT_EQ(s.demos, (std::vector<std::string>{"demo_0", "demo_1"}));
  // The file says fr3 but was written without the gripper's columns (its layout by hand).
  const test::CommandResult check = test::checkEpisodes(path, "demo_0:30,demo_1:15", 30, 7, "fr3",
                                                        "cartesian_impedance", 1000.0, "");
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

// With a gripper and a scene object: obs/gripper_opening, gripper_force, gripper_grasp,
// obs/object_pose, and the gripper's normalized target as the 8th action column.
TEST(EpisodeRecorder, TheGripperAndTheObjectHaveTheirColumns) {
  const auto dir = test::freshDirectory("parts_gripper");
  const std::string path = (dir / "episodes.hdf5").string();
  EpisodeLayout layout;
  layout.gripper = true;
  layout.gripper_opening_min = 0.0;
  layout.gripper_opening_max = 0.08;
  layout.object = true;
  EXPECT_EQ(observationKeys(layout).size(), observationKeys().size() + 4);
  EXPECT_EQ(actionColumns(layout).back(), "gripper");
  EpisodeFile file(path,
                   R"({"env_name":"crisp/fr3","type":"crisp","env_kwargs":{"robot":"fr3",)"
                   R"("preset":"cartesian_impedance","rate_hz":1000.0,"fps":30.0,)"
                   R"("controller":{"k":1},"obs_keys":["joint_positions","joint_velocities",)"
                   R"("joint_torques","joint_torques_commanded","ee_pos","ee_quat","target_pos",)"
                   R"("target_quat","external_wrench","gripper_opening","gripper_force",)"
                   R"("gripper_grasp","object_pose"],)"
                   R"("action_columns":["x","y","z","qx","qy","qz","qw","gripper"],)"
                   R"("gripper":{"opening_min_m":0.0,"opening_max_m":0.08}}})",
                   layout);
  std::vector<loop::TickRecord> samples;
  for (std::uint64_t k = 0; k < 30; ++k) {
    loop::TickRecord r = sampleAt(k);
    r.gripper_opening = 0.08 - 0.001 * static_cast<double>(k);
    r.gripper_target = k < 15 ? 0.08 : 0.0;
    r.gripper_force = k < 15 ? 0.0 : 40.0;
    r.gripper_grasp = k < 15 ? 2 : 3;
    r.object_position[2] = 0.02 + 0.001 * static_cast<double>(k);
    samples.push_back(r);
  }
  EXPECT_EQ(file.writeDemo(samples, 30, 30.0), "demo_0");
  file.close();
  const test::CommandResult check =
      test::checkEpisodes(path, "demo_0:30", 30, 7, "fr3", "cartesian_impedance", 1000.0,
                          "--gripper --object --no-control");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  // The values themselves, column by column.
  const test::CommandResult values = test::runShell(
      "/usr/bin/python3 -c \"import h5py; d = h5py.File('" + path +
      "')['data/demo_0']; a = d['actions'][()]; o = d['obs']; "
      "print(a.shape, a[0, 7], a[29, 7], o['gripper_grasp'][29, 0], o['gripper_force'][29, 0], "
      "round(float(o['gripper_opening'][29, 0]), 4), round(float(o['object_pose'][29, 2]), 4))\"");
  EXPECT_EQ(values.out, "(30, 8) 1.0 0.0 3 40.0 0.051 0.049\n");
}

TEST(EpisodeRecorder, ADroppedSampleIsCountedNotHidden) {
  const auto dir = test::freshDirectory("parts_gap");
  EpisodeFile file((dir / "episodes.hdf5").string(), "{}", 7);
  loop::SpscRing<loop::TickRecord> ring(256);
  CommandQueue queue;
  RecorderConfig config;
  config.announce = false;
  config.episode_length_s = 1.0;
  config.episodes = 1;
  EpisodeRecorder recorder(config, file, ring, queue, nullptr);
  for (std::uint64_t k = 0; k < 40; ++k) {
    if (k != 10) {
      ASSERT_TRUE(ring.push(sampleAt(k)));  // sample 10 never arrives
    }
  }
  const RecordingSummary s = recorder.finish();
  EXPECT_EQ(s.samples_lost, 1u);
  EXPECT_EQ(s.episodes_saved, 1);
  EXPECT_EQ(s.samples_written, 29u);   // the 1 s episode holds 29 samples ...
  EXPECT_EQ(s.samples_expected, 30u);  // ... of its 30 sample times: one missing, and said so
}

}  // namespace
}  // namespace crisp::record
