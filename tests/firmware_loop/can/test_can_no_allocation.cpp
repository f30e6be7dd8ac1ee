// read() and write() of the CAN backend run in the 1 kHz tick: no heap. Every malloc and
// operator new made by the loop's thread is counted (the emulator's thread may allocate).
// The test arm has a gripper's motor: commanded, read and faulted here too.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <thread>

#include "crisp/loop/control_loop.hpp"
#include "emulated_arm.hpp"
#include "loop_test_support.hpp"

namespace crisp::can {
namespace {

TEST(CanNoAllocation, ReadAndWriteOverTenThousandTicks) {
  const CanConfig config = test::testArmConfig();
  auto emulated = test::emulatedTestArm(config);
  loop::Backend& backend = *emulated;
  backend.configure({});
  backend.activate();
  loop::BackendState state;
  VectorX tau = VectorX::Zero(7);
  const VectorX home = test::testArmHome();
  // The counter must see this thread's allocations at all.
  crisp::test::beginCountingOnThisThread();
  {
    auto* volatile probe = new int(1);  // a volatile pointer: the pair cannot be elided
    delete probe;
  }
  ASSERT_EQ(crisp::test::countedAllocations(), 1);
  const long before = crisp::test::countedAllocations();
  const int ticks = 10000;
  int failures = 0;
  double opening_min = 1.0;
  for (int k = 0; k < ticks; ++k) {
    if (backend.read(state) != loop::BackendStatus::kOk) ++failures;
    for (int j = 0; j < 7; ++j) tau[j] = 50.0 * (home[j] - state.q[j]) - 5.0 * state.qd[j];
    // The gripper: a spring-damper towards 0.02 m, then 0.06 m (N, + closing), at most
    // 10 N against 200 N s/m: 0.05 m/s, well within the motor's velocity range.
    const double target = (k / 2500) % 2 == 0 ? 0.02 : 0.06;
    backend.commandGripper(std::fmax(
        -10.0,
        std::fmin(10.0, 2000.0 * (state.gripper.opening - target) + 200.0 * state.gripper.speed)));
    opening_min = std::fmin(opening_min, state.gripper.opening);
    if (backend.write(tau) != loop::BackendStatus::kOk) ++failures;
  }
  crisp::test::endCountingOnThisThread();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0)
      << "heap allocations in " << ticks << " ticks";
  EXPECT_EQ(failures, 0) << backend.lastError();
  EXPECT_TRUE(state.gripper.present);
  EXPECT_EQ(emulated->can().statistics(0).replies, static_cast<std::uint64_t>(ticks - 1));
  EXPECT_EQ(emulated->can().statistics(7).replies, static_cast<std::uint64_t>(ticks - 1));
  EXPECT_NEAR(opening_min, 0.02, 2e-3);  // the gripper moved
  backend.stop();
}

// The loop thread with the gripper's motor active: its position loop, a grasp, the watchdog's
// hold of the gripper target, and at the end the gripper's motor failing (over-current).
TEST(CanNoAllocation, TheLoopWithTheGripperMotorAllocatesNothing) {
  const Model model = test::loadFr3();
  const CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.error = parseMotorError("gripper:0xA@4.0", config);
  test::FingerPlant fingers;
  fingers.object = true;
  auto probe = std::make_shared<test::FingerProbe>();
  auto backend = makeEmulatedCanBackend(
      config, std::make_unique<test::FingeredArmPlant>(test::testArmPlant(), fingers, probe),
      faults, true);
  loop::BackendState initial;
  initial.q = test::testArmHome();
  initial.qd = VectorX::Zero(7);
  backend->configure(initial);
  backend->activate();
  test::FakeLaw law(7, 1000);
  loop::LoopConfig lc;
  lc.max_ticks = 5000;
  lc.safety.safe_damping = VectorX::Constant(7, 10.0);
  lc.watchdog.timeout_s.fill(0.05);
  lc.log_capacity = 1024;  // nobody drains: the ring fills and counts drops
  control::GripperParameters gripper;
  gripper.opening_max = 0.08;
  gripper.force_peak = 140.0;
  lc.gripper = gripper;
  lc.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  lc.on_ticks_end = crisp::test::endCountingOnThisThread;
  loop::ControlLoop loop(model, *backend, law, lc);
  loop::TargetPublisher targets = loop.claimTargets("test", loop::TargetKind::kGripper);
  ASSERT_TRUE(targets.publishGripper({0.0, 0.0, 50.0}));  // close on the object
  const long before = crisp::test::countedAllocations();
  loop.start();
  // Open again later (published from this thread, which is not counted).
  while (loop.running() && loop.ticks() < 2500) std::this_thread::yield();
  targets.publishGripper({0.08, 0.0, 0.0});
  loop.join();
  const loop::LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 5000u);
  EXPECT_GT(s.watchdog_events[static_cast<int>(loop::TargetKind::kGripper)], 0u);
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, loop::FaultReason::kBackendError);
  EXPECT_NE(backend->lastError().find("gripper motor 0x08 on can2"), std::string::npos)
      << backend->lastError();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
}

// An arm motor's fault while the gripper holds an object: the gripper's motor is commanded on
// past the fault (its replies awaited and checked), then falls silent itself and is stopped.
TEST(CanNoAllocation, TheGripperHeldPastAnArmFaultAllocatesNothing) {
  const Model model = test::loadFr3();
  const CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.error = parseMotorError("4:2@2.0", config);  // fr3_joint4 (AK80-64): over-current
  faults.joint = 7;                                   // the gripper's motor, silent from 3 s
  faults.silence_after = 3.0;
  test::FingerPlant fingers;
  fingers.object = true;
  auto probe = std::make_shared<test::FingerProbe>();
  auto backend = makeEmulatedCanBackend(
      config, std::make_unique<test::FingeredArmPlant>(test::testArmPlant(), fingers, probe),
      faults, true);
  loop::BackendState initial;
  initial.q = test::testArmHome();
  initial.qd = VectorX::Zero(7);
  backend->configure(initial);
  backend->activate();
  test::FakeLaw law(7, 1000);
  loop::LoopConfig lc;
  lc.max_ticks = 4000;
  lc.safety.safe_damping = VectorX::Constant(7, 10.0);
  lc.log_capacity = 1024;  // nobody drains: the ring fills and counts drops
  control::GripperParameters gripper;
  lc.gripper = gripper;
  lc.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  lc.on_ticks_end = crisp::test::endCountingOnThisThread;
  loop::ControlLoop loop(model, *backend, law, lc);
  loop::TargetPublisher targets = loop.claimTargets("test", loop::TargetKind::kGripper);
  ASSERT_TRUE(targets.publishGripper({0.0, 0.0, 40.0}));  // close on the object
  const long before = crisp::test::countedAllocations();
  loop.start();
  bool held_after_fault = false;
  while (loop.running()) {
    held_after_fault = held_after_fault || backend->can().gripperHeldAfterFault();
    std::this_thread::yield();
  }
  loop.join();
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
  ASSERT_TRUE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().faults[0].reason, loop::FaultReason::kBackendError);
  EXPECT_TRUE(held_after_fault);
  EXPECT_NE(backend->lastError().find("then missed its replies and was stopped too"),
            std::string::npos)
      << backend->lastError();
  EXPECT_GT(backend->can().statistics(7).replies, 2500u);  // answered past the arm's fault
}

}  // namespace
}  // namespace crisp::can
