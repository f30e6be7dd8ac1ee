// The tick never touches the heap: every malloc and operator new made on the loop thread
// between its first and last tick is counted, over more than 10,000 ticks in which targets
// and parameters arrive, the watchdog trips and resumes, the log ring fills, and a fault
// puts the loop into its safe state: with the MuJoCo plant and the CRISP controller, and
// with test doubles (which also exercise what the controller never flags).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "gripping_backend.hpp"
#include "loop_test_support.hpp"
#include "sim_loop_support.hpp"

namespace crisp::loop {
namespace {

TEST(LoopAllocation, TheCounterSeesAllocationsOnTheCountingThreadOnly) {
  const long before = crisp::test::countedAllocations();
  crisp::test::beginCountingOnThisThread();
  void* volatile p = std::malloc(64);
  std::free(p);
  auto* volatile q = new int(3);
  delete q;
  crisp::test::endCountingOnThisThread();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 2);
  std::thread other([] { delete new int(4); });  // not counting there
  other.join();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 2);
}

TEST(LoopAllocation, TwentyThousandTicksWithEveryEventAllocateNothing) {
  const Model model = test::loadFr3();
  test::FakeBackend backend(7, 1000, /*free_running=*/true);
  test::FakeLaw law(7, 1000);
  LoopConfig config;
  config.max_ticks = 20000;
  config.safety.safe_damping = VectorX::Constant(7, 10.0);
  config.watchdog.timeout_s = {0.05, 0.05, 0.05, 0.05};
  config.log_capacity = 1024;  // never drained: fills, then counts drops
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  // The script writes the joints (published in the tick), the rest comes from publishers.
  ScheduledTarget a, b;
  a.t = 0.0;
  a.has_joint = true;
  a.q = test::fr3Home();
  b = a;
  b.t = 1.0;
  b.q[0] += 0.1;
  const TargetSchedule schedule({a, b}, 2.0);
  config.schedule = &schedule;
  ControlLoop loop(model, backend, law, config);
  TargetPublisher targets =
      loop.claimTargets("test", TargetKinds::all().without(TargetKind::kJoint));
  ParameterPublisher parameter_publisher = loop.claimParameters("test");
  control::ControllerParameters parameters;
  parameters.max_delta_tau = 0.3;
  backend.on_read = [&](long tick, BackendState& state) {
    // Published from the loop thread itself here (the only writer of these mailboxes), so
    // that the tick taking them is known; the publish side is counted too.
    if (tick % 3000 == 100) {
      targets.publishPose(loop.initialPose());
      targets.publishWrench(Vector6::Zero());
      targets.publishStiffness(Vector6(Vector6::Constant(100.0)));
      parameter_publisher.publish(parameters);
    }
    if (tick == 19000) state.q[0] = std::nan("");
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 20000u);
  EXPECT_GT(s.watchdog_events[0], 0u);
  EXPECT_GT(s.parameter_swaps, 0u);
  EXPECT_GT(s.ring_drops, 0u);
  EXPECT_TRUE(s.faulted());
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

// The gripper beside the arm: commands, a grasp, the watchdog and a gripper fault.
TEST(LoopAllocation, TenThousandTicksWithTheGripperAllocateNothing) {
  const Model model = test::loadFr3();
  test::GrippingBackend backend(1000);
  backend.fingers.object = true;
  backend.bad_reading_from = 9000;
  test::FakeLaw law(7, 1000);
  LoopConfig config;
  config.max_ticks = 10000;
  config.safety.safe_damping = VectorX::Constant(7, 10.0);
  config.watchdog.timeout_s.fill(0.05);
  config.log_capacity = 1024;
  config.gripper = control::GripperParameters{};
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  ControlLoop loop(model, backend, law, config);
  TargetPublisher targets = loop.claimTargets("test", TargetKinds::all());
  backend.on_read = [&](long tick, BackendState&) {
    if (tick % 3000 == 100) targets.publishGripper({0.0, 0.05, 60.0});
    if (tick % 3000 == 2000) targets.publishGripper({0.08, 0.0, 0.0});
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 10000u);
  EXPECT_GT(s.watchdog_events[static_cast<int>(TargetKind::kGripper)], 0u);
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kGripper);
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

TEST(LoopAllocation, TwelveThousandTicksOfControllerAndMujocoPlantAllocateNothing) {
  test::SimLoop sim("cartesian_impedance");
  sim.config.max_ticks = 12000;
  sim.config.watchdog.timeout_s = {0.05, 0.05, 0.05, 0.05};
  sim.config.log_capacity = 1024;
  sim.config.wait_for_log_space = false;  // nobody drains: the ring fills and counts drops
  sim.config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  sim.config.on_ticks_end = crisp::test::endCountingOnThisThread;
  sim.config.safety.hard = test::fr3HardLimits(sim.model);  // as `crisp run` has it
  const TargetSchedule schedule = demoSchedule("figure-eight", sim.homePose(), 10.0);
  sim.config.schedule = &schedule;
  ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
  // The figure-eight writes the pose; the other kinds and the parameters come from publishers.
  TargetPublisher targets =
      loop.claimTargets("test", TargetKinds::all().without(TargetKind::kPose));
  ParameterPublisher parameters = loop.claimParameters("test");
  control::ControllerParameters stiffer = sim.preset.parameters;
  stiffer.task.stiffness.head<3>().setConstant(800.0);
  sim.backend->on_read = [&](long tick, BackendState& state) {
    if (tick % 2500 == 300) {
      targets.publishJoint({test::fr3Home(), VectorX::Zero(7)});  // then silent: held 50 ms later
      targets.publishWrench(Vector6::Zero());
      targets.publishStiffness(Vector6(Vector6::Constant(300.0)));
    }
    if (tick == 6000) parameters.publish(stiffer);
    if (tick == 11500) state.q[5] = std::nan("");
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 12000u);
  EXPECT_GE(s.watchdog_events[static_cast<int>(TargetKind::kJoint)], 4u);
  EXPECT_EQ(s.parameter_swaps, 1u);
  EXPECT_GT(s.ring_drops, 0u);
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].tick, 11500u);
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

// Trajectories: a policy's chunks, a joint trajectory, a stale and a refused one published from
// the loop thread, the hold after the last point and the watchdog after it, then single pose
// targets with an estimated velocity; feed-forward on, under operational space.
TEST(LoopAllocation, TenThousandTicksOfTrajectoriesAllocateNothing) {
  test::SimLoop sim("operational_space");
  control::ControllerParameters p = sim.preset.parameters;
  p.feedforward.enabled = true;
  p.feedforward.held_target_velocity = true;
  sim.controller.setParameters(p);
  sim.config.max_ticks = 10000;
  sim.config.log_capacity = 1024;
  sim.config.wait_for_log_space = false;
  sim.config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  sim.config.on_ticks_end = crisp::test::endCountingOnThisThread;
  // The chunks are built before the run; the loop thread only publishes them.
  ChunkPolicyOptions chunks;
  chunks.duration_s = 4.0;
  const TargetSchedule chunk_schedule = demoChunkSchedule("figure-eight", sim.homePose(), chunks);
  ControlLoop loop(sim.model, *sim.backend, *sim.law, sim.config);
  TargetPublisher writer = loop.claimTargets(
      "test", TargetKinds(TargetKind::kJoint) | TargetKind::kPose | TargetKind::kTrajectory);
  TargetTrajectory joints;
  joints.space = TrajectorySpace::kJoint;
  joints.has_stamp = true;
  joints.stamp = 4.2;
  joints.size = 3;
  for (int i = 0; i < 3; ++i) {
    joints.points[static_cast<std::size_t>(i)].t = 0.2 * (i + 1);
    joints.points[static_cast<std::size_t>(i)].q = test::fr3Home();
    joints.points[static_cast<std::size_t>(i)].q[0] += 0.05 * i;
  }
  TargetTrajectory stale = joints;
  stale.stamp = 4.0;
  TargetTrajectory bad = joints;
  bad.stamp = 4.3;
  bad.points[1].t = -1.0;
  std::size_t next_chunk = 0;
  const std::vector<ScheduledTarget>& arrivals = chunk_schedule.samples();
  sim.backend->on_read = [&](long tick, BackendState&) {
    const double t = static_cast<double>(tick) * 1e-3;
    while (next_chunk < arrivals.size() && arrivals[next_chunk].t <= t)
      writer.publishTrajectory(*arrivals[next_chunk++].trajectory);
    if (tick == 4200) writer.publishTrajectory(joints);
    if (tick == 4300) writer.publishTrajectory(stale);
    if (tick == 4400) writer.publishTrajectory(bad);
    // Then single pose targets streaming at 50 Hz (the velocity estimate), then silence.
    if (tick > 5500 && tick < 7000 && tick % 20 == 0) {
      Transform pose = sim.homePose();
      pose.translation.y() += 1e-5 * static_cast<double>(tick - 5500);
      writer.publishPose(pose);
    }
    if (tick == 7500) writer.publishJoint({test::fr3Home(), VectorX::Zero(7)});
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 10000u);
  EXPECT_GT(s.trajectory_points_skipped, 0u);
  EXPECT_GE(s.targets_received[static_cast<int>(TargetKind::kTrajectory)], 30u);
  EXPECT_EQ(s.trajectories_stale, 1u);
  EXPECT_EQ(s.trajectories_refused, 1u);
  EXPECT_GE(s.watchdog_events[static_cast<int>(TargetKind::kTrajectory)], 1u);
  EXPECT_FALSE(s.faulted());
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

// The hard layer clamping torque and step on every tick, in control and in the safe state
// its velocity fault puts the loop into.
TEST(LoopAllocation, TheHardLayerClampingEveryTickAndItsVelocityFaultAllocateNothing) {
  const Model model = test::loadFr3();
  test::FakeBackend backend(7, 1000, /*free_running=*/true);
  test::FakeLaw law(7, 1000);
  law.gain = 0.0;
  LoopConfig config;
  config.max_ticks = 6000;
  config.safety.safe_damping = VectorX::Constant(7, 10.0);
  config.safety.hard = test::fr3HardLimits(model);
  config.safety.check_joint_limits = false;  // the fake arm integrates its velocity
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  ControlLoop loop(model, backend, law, config);
  backend.on_read = [&](long tick, BackendState& state) {
    law.bias.setConstant(tick % 2 == 0 ? 9.4e6 : -9.4e6);
    if (tick == 4000) state.qd[6] = 20.0;
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 6000u);
  EXPECT_GT(s.hard_torque_clamped_ticks, 3000u);
  EXPECT_GT(s.hard_rate_clamped_ticks, 1500u);  // every other tick: +-87 Nm, 1 Nm steps
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kJointVelocity);
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

// Publishing through publishers on the loop thread, every tick, of every kind: a schedule
// whose sample changes each tick (published in the tick itself) and a publisher of the other
// kinds and of parameters (from the backend's read, which the loop thread calls).
TEST(LoopAllocation, PublishingThroughPublishersEveryTickAllocatesNothing) {
  const Model model = test::loadFr3();
  test::FakeBackend backend(7, 1000, /*free_running=*/true);
  test::FakeLaw law(7, 1000);
  LoopConfig config;
  config.max_ticks = 5000;
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  std::vector<ScheduledTarget> samples(1000);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    samples[k].t = 1e-3 * static_cast<double>(k);
    samples[k].has_pose = true;
    samples[k].pose.translation = Vector3d(0.4, 0.0, 0.3 + 1e-5 * static_cast<double>(k));
    samples[k].has_joint = true;
    samples[k].q = test::fr3Home();
    samples[k].q[6] += 1e-5 * static_cast<double>(k);
  }
  const TargetSchedule schedule(samples, 1.0);
  config.schedule = &schedule;
  ControlLoop loop(model, backend, law, config);
  TargetPublisher targets = loop.claimTargets("test", TargetKind::kWrench | TargetKind::kStiffness);
  ParameterPublisher parameter_publisher = loop.claimParameters("test");
  control::ControllerParameters parameters;
  backend.on_read = [&](long tick, BackendState&) {
    targets.publishWrench(Vector6::Constant(1e-3 * static_cast<double>(tick % 100)));
    targets.publishStiffness(Vector6(Vector6::Constant(static_cast<double>(100 + tick % 100))));
    parameters.max_delta_tau = 0.1 + 1e-3 * static_cast<double>(tick % 100);
    parameter_publisher.publish(parameters);
  };
  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 5000u);
  EXPECT_EQ(s.targets_received[static_cast<int>(TargetKind::kWrench)], 5000u);
  EXPECT_EQ(s.parameter_swaps, 5000u);
  EXPECT_GT(law.targetQ(999)[6], law.targetQ(10)[6]);  // the script's joints arrived
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

}  // namespace
}  // namespace crisp::loop
