// The loop with a scripted backend and a trivial control law: tick counts, the watchdog,
// the fault state machine, parameter swaps and its records (deadlines and overruns:
// test_deadlines.cpp). Also run under TSan.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/log_writer.hpp"
#include "crisp/loop/target_stream.hpp"
#include "loop_test_support.hpp"
#include "temp_path.hpp"

namespace crisp::loop {
namespace {

using test::FakeBackend;
using test::FakeLaw;

struct Fixture {
  Model model = test::loadFr3();
  FakeBackend backend{7};
  FakeLaw law{7};
  LoopConfig config;

  Fixture() {
    config.safety.safe_damping = VectorX::Constant(7, 10.0);
    config.log_capacity = 1 << 16;
  }
  // Runs max_ticks ticks and returns the log ring's records.
  std::vector<TickRecord> run(ControlLoop& loop) {
    loop.start();
    loop.join();
    std::vector<TickRecord> records;
    TickRecord r;
    while (loop.logRing()->pop(r)) records.push_back(r);
    return records;
  }
};

Transform poseAt(const Model& model, const VectorX& q) {
  Data data(model);
  return framePose(model, data, q, model.end_effector);
}

void expectSamePose(const Transform& a, const Transform& b, double tolerance = 1e-12) {
  EXPECT_LT((a.translation - b.translation).norm(), tolerance);
  EXPECT_LT((a.rotation - b.rotation).norm(), tolerance);
}

TEST(ControlLoop, RunsExactlyTheTicksAskedThenStopsTheBackendOnce) {
  Fixture f;
  f.config.max_ticks = 200;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::vector<TickRecord> records = f.run(loop);
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.ticks, 200u);
  EXPECT_EQ(loop.ticks(), 200u);
  EXPECT_EQ(f.backend.reads(), 201);  // start() reads the initial state once
  EXPECT_EQ(f.backend.writes(), 200);
  EXPECT_EQ(f.backend.stops(), 1);
  EXPECT_EQ(f.law.updates(), 200);
  EXPECT_EQ(f.law.resets_, 1);
  ASSERT_EQ(records.size(), 200u);
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_EQ(records[k].tick, k);
    EXPECT_DOUBLE_EQ(records[k].t, static_cast<double>(k) * 1e-3);
  }
  EXPECT_EQ(s.wakeup_latency.count(), 200u);
  EXPECT_EQ(s.compute_time.count(), 200u);
  EXPECT_EQ(s.ring_drops, 0u);
  EXPECT_FALSE(s.faulted());
  EXPECT_FALSE(loop.running());
  TickRecord last;
  EXPECT_EQ(loop.latestState(last), 200u);
  EXPECT_EQ(last.tick, 199u);
}

TEST(ControlLoop, AFreeRunningBackendIsNotPaced) {
  Fixture f;
  FakeBackend fast(7, 1000, true);
  f.config.max_ticks = 20000;
  f.config.log_capacity = 0;
  ControlLoop loop(f.model, fast, f.law, f.config);
  loop.start();
  loop.join();
  EXPECT_EQ(loop.statistics().ticks, 20000u);
  EXPECT_EQ(loop.statistics().wakeup_latency.count(), 0u);  // it never slept
  EXPECT_TRUE(loop.statistics().free_running);
}

TEST(ControlLoop, WatchdogHoldsThePoseAndJointsMeasuredThenAndResumesOnAFreshTarget) {
  Fixture f;
  f.config.max_ticks = 200;
  f.config.watchdog.timeout_s = {0.05, 0.05, 0.05, 0.05};
  f.backend.state_.qd = VectorX::Constant(7, 0.2);  // the arm drifts: held != initial
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  TargetPublisher targets = loop.claimTargets("test", TargetKind::kPose | TargetKind::kJoint);
  Transform first = poseAt(f.model, test::fr3Home());
  first.translation += Vector3d(0.05, 0, 0);
  Transform second = first;
  second.translation += Vector3d(0, 0.05, 0);
  JointTarget joint{test::fr3Home() + VectorX::Constant(7, 0.1), {}};
  f.backend.on_read = [&](long tick, BackendState&) {
    if (tick == 10) {
      targets.publishPose(first);
      targets.publishJoint(joint);
    }
    if (tick == 150) targets.publishPose(second);
  };
  const std::vector<TickRecord> records = f.run(loop);
  ASSERT_EQ(records.size(), 200u);
  long hold = -1;
  for (long k = 0; k < 200; ++k) {
    if (records[k].flags & kLoopFlagWatchdogPose) {
      hold = k;
      break;
    }
  }
  // Stale once more than 50 ms passed since tick 10.
  ASSERT_GE(hold, 60);
  ASSERT_LE(hold, 61);
  for (long k = 10; k < hold; ++k) expectSamePose(f.law.targetPose(k), first);
  // The pose measured at the hold tick, kept while silent.
  VectorX q_hold(7);
  for (int i = 0; i < 7; ++i) q_hold[i] = records[hold].q[i];
  const Transform held = poseAt(f.model, q_hold);
  EXPECT_GT((held.translation - poseAt(f.model, test::fr3Home()).translation).norm(), 1e-3);
  for (long k = hold; k < 150; ++k) {
    expectSamePose(f.law.targetPose(k), held, 1e-9);
    EXPECT_TRUE(records[k].flags & kLoopFlagWatchdogPose) << k;
    EXPECT_LT((f.law.targetQ(k) - q_hold).norm(), 1e-12) << k;  // joints held too
  }
  // A fresh target resumes tracking at once, and only the pose's hold ends.
  for (long k = 150; k < 200; ++k) {
    expectSamePose(f.law.targetPose(k), second);
    EXPECT_FALSE(records[k].flags & kLoopFlagWatchdogPose) << k;
    EXPECT_TRUE(records[k].flags & kLoopFlagWatchdogJoint) << k;
  }
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.watchdog_events[static_cast<int>(TargetKind::kPose)], 1u);
  EXPECT_EQ(s.watchdog_events[static_cast<int>(TargetKind::kJoint)], 1u);
  EXPECT_EQ(s.watchdog_events[static_cast<int>(TargetKind::kWrench)], 0u);  // never received
  EXPECT_EQ(s.targets_received[static_cast<int>(TargetKind::kPose)], 2u);
  EXPECT_FALSE(s.faulted());
}

TEST(ControlLoop, ScriptedTargetsNeverGoStale) {
  Fixture f;
  f.config.max_ticks = 300;
  f.config.watchdog.timeout_s = {0.05, 0.05, 0.05, 0.05};
  Transform target = poseAt(f.model, test::fr3Home());
  target.translation.z() += 0.02;
  ScheduledTarget sample;
  sample.t = 0.01;
  sample.has_pose = true;
  sample.pose = target;
  const TargetSchedule schedule({sample});
  f.config.schedule = &schedule;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::vector<TickRecord> records = f.run(loop);
  expectSamePose(f.law.targetPose(5), poseAt(f.model, test::fr3Home()));  // before the first
  for (long k = 10; k < 300; ++k) expectSamePose(f.law.targetPose(k), target);
  EXPECT_EQ(loop.statistics().watchdog_events[0], 0u);
  EXPECT_EQ(loop.statistics().targets_received[0], 0u);  // a script's samples are not counted
  for (const TickRecord& r : records) EXPECT_FALSE(r.flags & kLoopFlagWatchdogPose);
}

// A CSV whose samples are 3 s apart, under the default 0.5 s pose watchdog: the schedule
// writes the pose mailbox like any writer, but a script is never silent, so it never holds.
TEST(ControlLoop, ACsvScheduleWithGapsLongerThanTheWatchdogDoesNotHold) {
  Fixture f;
  FakeBackend fast(7, 1000, /*free_running=*/true);
  f.config.max_ticks = 7000;
  f.config.log_capacity = 1 << 13;
  f.config.wait_for_log_space = true;
  ASSERT_EQ(f.config.watchdog.timeout_s[0], 0.5);
  const Transform home = poseAt(f.model, test::fr3Home());
  const Eigen::Quaterniond q(home.rotation);
  std::string csv = "t,x,y,z,qx,qy,qz,qw\n";
  for (const auto& [t, dz] : {std::pair{0.0, 0.0}, {3.0, 0.02}, {6.0, -0.02}}) {
    char row[256];
    std::snprintf(row, sizeof row, "%.1f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t,
                  home.translation.x(), home.translation.y(), home.translation.z() + dz, q.x(),
                  q.y(), q.z(), q.w());
    csv += row;
  }
  const TargetSchedule schedule = parseTargetCsv(csv, "gaps.csv", f.model);
  f.config.schedule = &schedule;
  f.config.schedule_source = "gaps.csv";
  ControlLoop loop(f.model, fast, f.law, f.config);
  EXPECT_EQ(loop.targetWriter(TargetKind::kPose), "gaps.csv");
  EXPECT_EQ(loop.targetWriter(TargetKind::kJoint), "");  // a pose-only file leaves it free
  const std::vector<TickRecord> records = f.run(loop);
  ASSERT_EQ(records.size(), 7000u);
  for (const TickRecord& r : records) ASSERT_FALSE(r.flags & kLoopFlagWatchdogPose) << r.tick;
  EXPECT_NEAR(f.law.targetPose(2990).translation.z(), home.translation.z(), 1e-9);
  EXPECT_NEAR(f.law.targetPose(3010).translation.z(), home.translation.z() + 0.02, 1e-9);
  EXPECT_NEAR(f.law.targetPose(6999).translation.z(), home.translation.z() - 0.02, 1e-9);
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.watchdog_events[0], 0u);
  EXPECT_EQ(s.targets_received[0], 0u);
}

// One writer per mailbox (PX4 uORB): a claim of a kind that has a writer is refused, naming
// both; different kinds may go to different writers.
TEST(ControlLoop, ASecondClaimOfAKindIsRefusedWhileOtherKindsGoToOtherWriters) {
  Fixture f;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const TargetPublisher stream = loop.claimTargets("stdin", TargetKind::kPose | TargetKind::kJoint);
  EXPECT_EQ(stream.kinds(), TargetKind::kPose | TargetKind::kJoint);
  try {
    (void)loop.claimTargets("DDS topics", TargetKinds::all());
    FAIL() << "a second pose writer was accepted";
  } catch (const ClaimError& e) {
    EXPECT_STREQ(e.what(),
                 "pose targets: 'DDS topics' cannot write them, 'stdin' already does (one writer "
                 "per mailbox)");
  }
  EXPECT_THROW((void)loop.claimTargets("teleop leader", TargetKind::kJoint), ClaimError);
  // The refused claim of all four took none: wrench and stiffness are still free.
  EXPECT_EQ(loop.targetWriter(TargetKind::kWrench), "");
  const TargetPublisher wrench = loop.claimTargets("force sensor", TargetKind::kWrench);
  const TargetPublisher stiffness = loop.claimTargets("a policy", TargetKind::kStiffness);
  EXPECT_EQ(loop.targetWriter(TargetKind::kPose), "stdin");
  EXPECT_EQ(loop.targetWriter(TargetKind::kWrench), "force sensor");
  EXPECT_EQ(loop.targetWriter(TargetKind::kStiffness), "a policy");
  const ParameterPublisher parameters = loop.claimParameters("run-time parameters");
  try {
    (void)loop.claimParameters("stdin");
    FAIL() << "a second parameter writer was accepted";
  } catch (const ClaimError& e) {
    EXPECT_STREQ(e.what(),
                 "controller parameters: 'stdin' cannot write them, 'run-time parameters' "
                 "already does (one writer per mailbox)");
  }
}

TEST(ControlLoop, AReleasedTargetClaimCanBeTakenAgain) {
  Fixture f;
  f.config.max_ticks = 20;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  { const TargetPublisher first = loop.claimTargets("first", TargetKinds::all()); }
  EXPECT_EQ(loop.targetWriter(TargetKind::kPose), "");
  TargetPublisher second = loop.claimTargets("second", TargetKind::kPose);
  Transform target = poseAt(f.model, test::fr3Home());
  target.translation.x() += 0.01;
  f.backend.on_read = [&](long tick, BackendState&) {
    if (tick == 5) {
      EXPECT_TRUE(second.publishPose(target));
    }
  };
  f.run(loop);
  expectSamePose(f.law.targetPose(10), target);
  EXPECT_EQ(loop.statistics().targets_received[0], 1u);
}

// The schedule is a writer like the others: it holds the kinds its samples write.
TEST(ControlLoop, AScheduleAndAStreamCannotBothWriteThePose) {
  Fixture f;
  const TargetSchedule schedule =
      demoSchedule("figure-eight", poseAt(f.model, test::fr3Home()), 10);
  f.config.schedule = &schedule;
  f.config.schedule_source = "demo figure-eight";
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  EXPECT_EQ(loop.targetWriter(TargetKind::kPose), "demo figure-eight");
  try {
    TargetStream stream(-1, "stdin", loop);
    FAIL() << "a stream was accepted next to the schedule";
  } catch (const ClaimError& e) {
    EXPECT_STREQ(e.what(),
                 "pose targets: 'stdin' cannot write them, 'demo figure-eight' already does (one "
                 "writer per mailbox)");
  }
  // What the script leaves free, another writer may take.
  const TargetPublisher stiffness = loop.claimTargets("a policy", TargetKind::kStiffness);
  EXPECT_EQ(loop.targetWriter(TargetKind::kJoint), "");
}

// The safe state: damping torque -D qd, reached at the torque-rate limit; the law is no
// longer asked; logging goes on.
TEST(ControlLoop, NaNInTheMeasuredStateGoesToTheSafeStateWithTheReasonAndTick) {
  Fixture f;
  f.config.max_ticks = 120;
  f.law.gain = 0.0;
  f.law.bias = VectorX::Constant(7, 3.0);
  f.backend.state_.qd = VectorX::Constant(7, 0.2);
  f.backend.on_read = [](long tick, BackendState& state) {
    if (tick == 50) state.q[2] = std::nan("");
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::vector<TickRecord> records = f.run(loop);
  const LoopStatistics& s = loop.statistics();
  ASSERT_EQ(s.fault_count, 1);
  EXPECT_EQ(s.faults[0].reason, FaultReason::kNonFiniteState);
  EXPECT_EQ(s.faults[0].tick, 50u);
  EXPECT_DOUBLE_EQ(s.faults[0].t, 0.05);
  EXPECT_EQ(s.faults[0].joint, 2);
  EXPECT_STREQ(faultReasonName(s.faults[0].reason), "non_finite_state");
  EXPECT_NE(describeFault(s.faults[0], f.model, 0.05).find("NaN"), std::string::npos);
  EXPECT_EQ(f.law.updates(), 50);   // not asked again once faulted
  ASSERT_EQ(records.size(), 120u);  // logging continues
  const double safe = -10.0 * 0.2;
  for (long k = 0; k < 120; ++k) {
    const VectorX& tau = f.backend.written(k);
    if (k < 50) {
      EXPECT_NEAR(tau[0], 3.0, 1e-12) << k;
      EXPECT_FALSE(records[k].flags & kLoopFlagFault);
    } else {
      EXPECT_TRUE(records[k].flags & kLoopFlagFault) << k;
      const double expected = std::max(safe, 3.0 - 0.5 * static_cast<double>(k - 49));
      for (int i = 0; i < 7; ++i) EXPECT_NEAR(tau[i], expected, 1e-12) << k;
    }
    if (k > 0) {
      EXPECT_LE((tau - f.backend.written(k - 1)).cwiseAbs().maxCoeff(), 0.5 + 1e-12);
    }
  }
}

TEST(ControlLoop, ZeroTorqueSafeState) {
  Fixture f;
  f.config.max_ticks = 60;
  f.config.safety.safe_state = SafeState::kZeroTorque;
  f.law.gain = 0.0;
  f.law.bias = VectorX::Constant(7, 1.0);
  f.backend.on_read = [](long tick, BackendState& state) {
    if (tick == 20) state.qd[0] = INFINITY;
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.run(loop);
  ASSERT_TRUE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().faults[0].reason, FaultReason::kNonFiniteState);
  EXPECT_NEAR(f.backend.written(20)[3], 0.5, 1e-12);
  for (long k = 21; k < 60; ++k) EXPECT_EQ(f.backend.written(k).norm(), 0.0) << k;
}

TEST(ControlLoop, AJointBeyondItsLimitPlusTheMarginFaults) {
  Fixture f;
  f.config.max_ticks = 60;
  const double upper = f.model.joints[3].limits.upper;
  f.backend.on_read = [upper](long tick, BackendState& state) {
    if (tick == 30) state.q[3] = upper + 0.04;  // within the 0.05 margin: fine
    if (tick == 40) state.q[3] = upper + 0.06;
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.run(loop);
  const LoopStatistics& s = loop.statistics();
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kJointLimit);
  EXPECT_EQ(s.faults[0].tick, 40u);
  EXPECT_EQ(s.faults[0].joint, 3);
  EXPECT_NEAR(s.faults[0].value, upper + 0.06, 1e-12);
  const std::string text = describeFault(s.faults[0], f.model, 0.05);
  EXPECT_NE(text.find("fr3_joint4"), std::string::npos) << text;
}

// 60 ticks whose backend reports `status` from tick 20 on, with a timeout of 5 ticks.
struct BackendStatusRun {
  LoopStatistics statistics;
  std::vector<TickRecord> records;
};
BackendStatusRun runWithBackendStatusFromTick20(BackendStatus status) {
  Fixture f;
  f.config.max_ticks = 60;
  f.config.safety.backend_timeout_ticks = 5;
  f.backend.status = status;
  f.backend.status_from = 20;
  f.backend.status_until = 1000;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  std::vector<TickRecord> records = f.run(loop);
  return {loop.statistics(), std::move(records)};
}

TEST(ControlLoop, ABackendThatStopsAnsweringTripsAFaultAfterNTicks) {
  const auto [s, records] = runWithBackendStatusFromTick20(BackendStatus::kTimeout);
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kBackendTimeout);
  EXPECT_EQ(s.faults[0].tick, 24u);
  EXPECT_EQ(s.faults[0].status, BackendStatus::kTimeout);
  EXPECT_TRUE(records[20].flags & kLoopFlagBackendNotOk);
  EXPECT_FALSE(records[23].flags & kLoopFlagFault);
  EXPECT_TRUE(records[24].flags & kLoopFlagFault);
  EXPECT_EQ(s.backend_not_ok_ticks, 40u);
}

// A backend that has given up on its own (a CAN bus past its motors' miss limit, the motors
// already off) is not waited for.
TEST(ControlLoop, ABackendThatHasGivenUpTripsAFaultAtOnce) {
  const auto [s, records] = runWithBackendStatusFromTick20(BackendStatus::kSilent);
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kBackendTimeout);
  EXPECT_EQ(s.faults[0].tick, 20u);
  EXPECT_EQ(s.faults[0].status, BackendStatus::kSilent);
  EXPECT_FALSE(records[19].flags & kLoopFlagFault);
  EXPECT_TRUE(records[20].flags & kLoopFlagFault);
}

// A loop held up for longer than the stall limit (here one tick's read takes 300 ms, as
// when the process is stopped) faults at the next tick: the torque was held unsupervised.
TEST(ControlLoop, ATickLaterThanTheStallLimitIsALoopStallFault) {
  Fixture f;
  f.config.max_ticks = 100;
  f.config.safety.stall_limit_s = 0.1;
  f.backend.on_read = [](long tick, BackendState&) {
    if (tick == 30) std::this_thread::sleep_for(std::chrono::milliseconds(300));
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::vector<TickRecord> records = f.run(loop);
  const LoopStatistics& s = loop.statistics();
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kLoopStall);
  EXPECT_STREQ(faultReasonName(s.faults[0].reason), "loop_stall");
  EXPECT_EQ(s.faults[0].tick, 31u);
  EXPECT_GE(s.faults[0].value, 0.1);
  EXPECT_DOUBLE_EQ(s.faults[0].bound, 0.1);
  EXPECT_EQ(s.stalls, 1u);  // counted once, not again at the tick after
  EXPECT_FALSE(records[30].flags & kLoopFlagFault);
  EXPECT_TRUE(records[31].flags & kLoopFlagFault);
  EXPECT_TRUE(records.back().flags & kLoopFlagFault);
  EXPECT_NE(describeFault(s.faults[0], f.model, 0.05).find("stall limit of 100.0 ms"),
            std::string::npos);
}

// Free-running there is no deadline to be late for: the same pause is no fault.
TEST(ControlLoop, AFreeRunningLoopNeverStalls) {
  Fixture f;
  FakeBackend fast(7, 1000, true);
  f.config.max_ticks = 100;
  f.config.log_capacity = 0;
  f.config.safety.stall_limit_s = 0.01;
  fast.on_read = [](long tick, BackendState&) {
    if (tick == 30) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  };
  ControlLoop loop(f.model, fast, f.law, f.config);
  loop.start();
  loop.join();
  EXPECT_FALSE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().stalls, 0u);
}

TEST(ControlLoop, ANegativeStallLimitIsRefused) {
  Fixture f;
  f.config.safety.stall_limit_s = -1.0;
  EXPECT_THROW(ControlLoop(f.model, f.backend, f.law, f.config), std::invalid_argument);
}

// SIGINT/SIGTERM in `crisp run`: the safe state's damping for stop_damping_s, reached at the
// torque-rate limit, then the end; no fault, the controller no longer runs.
TEST(ControlLoop, ADampedStopDampsForItsTimeThenEnds) {
  Fixture f;
  f.config.max_ticks = 1000;
  f.config.stop_damping_s = 0.05;  // 50 ticks
  f.backend.state_.qd = VectorX::Constant(7, 0.2);
  f.law.bias = VectorX::Constant(7, 3.0);
  ControlLoop* running = nullptr;
  f.backend.on_read = [&running](long tick, BackendState&) {
    if (tick == 100) running->requestDampedStop();
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  running = &loop;
  const std::vector<TickRecord> records = f.run(loop);
  const LoopStatistics& s = loop.statistics();
  EXPECT_FALSE(s.faulted());
  ASSERT_EQ(records.size(), 151u);  // the request is seen at tick 101: 50 ticks from there
  EXPECT_EQ(s.ticks, 151u);
  EXPECT_EQ(f.law.updates(), 101);
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_EQ((records[k].flags & kLoopFlagStopping) != 0, k >= 101) << k;
    EXPECT_FALSE(records[k].flags & kLoopFlagFault) << k;
  }
  // From the law's last torque (3 Nm less the spring's pull on the drifting arm) to
  // -D qd = -2 Nm at 0.5 Nm per tick: there within 11 ticks, and held.
  const double last_law_torque = f.backend.written(100)[0];
  EXPECT_NEAR(last_law_torque, 3.0 - 10.0 * 0.2 * 0.1, 1e-9);
  for (long k = 101; k < 151; ++k) {
    const double expected = std::fmax(-2.0, last_law_torque - 0.5 * static_cast<double>(k - 100));
    EXPECT_NEAR(f.backend.written(k)[0], expected, 1e-12) << k;
  }
  EXPECT_EQ(f.backend.stops(), 1);  // once, after the damping
}

TEST(ControlLoop, ABriefBackendHiccupIsNotAFault) {
  Fixture f;
  f.config.max_ticks = 60;
  f.config.safety.backend_timeout_ticks = 5;
  f.backend.status = BackendStatus::kTimeout;
  f.backend.status_from = 20;
  f.backend.status_until = 24;  // four ticks
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.run(loop);
  EXPECT_FALSE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().backend_not_ok_ticks, 4u);
}

TEST(ControlLoop, ABackendErrorFaultsAtOnce) {
  Fixture f;
  f.config.max_ticks = 40;
  f.backend.status = BackendStatus::kError;
  f.backend.status_from = 20;
  f.backend.status_until = 21;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.run(loop);
  ASSERT_TRUE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().faults[0].reason, FaultReason::kBackendError);
  EXPECT_EQ(loop.statistics().faults[0].tick, 20u);
}

TEST(ControlLoop, TheControllersInvalidStateFlagFaults) {
  Fixture f;
  f.config.max_ticks = 60;
  f.law.flag_at_tick = 33;
  f.law.flag = control::kFlagInvalidState;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::vector<TickRecord> records = f.run(loop);
  ASSERT_TRUE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().faults[0].reason, FaultReason::kControllerInvalidState);
  EXPECT_EQ(loop.statistics().faults[0].tick, 33u);
  EXPECT_TRUE(records[33].flags & control::kFlagInvalidState);
}

TEST(ControlLoop, ANonFiniteTorqueFaultsAndIsNeverWritten) {
  Fixture f;
  f.config.max_ticks = 60;
  f.law.gain = 0.0;
  f.law.bias = VectorX::Constant(7, 1.0);
  f.backend.on_read = [&f](long tick, BackendState&) {
    if (tick == 25) f.law.bias[4] = std::nan("");
  };
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.run(loop);
  ASSERT_TRUE(loop.statistics().faulted());
  EXPECT_EQ(loop.statistics().faults[0].reason, FaultReason::kNonFiniteTorque);
  for (long k = 0; k < 60; ++k) EXPECT_TRUE(f.backend.written(k).allFinite()) << k;
}

TEST(ControlLoop, AFaultRequestedFromOutsideAndTheStopAfterIt) {
  Fixture f;
  f.config.stop_after_fault_s = 0.02;
  f.config.max_ticks = 100000;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  f.backend.on_read = [&loop](long tick, BackendState&) {
    if (tick == 15) loop.requestFault();
  };
  f.run(loop);
  const LoopStatistics& s = loop.statistics();
  ASSERT_TRUE(s.faulted());
  EXPECT_EQ(s.faults[0].reason, FaultReason::kExternal);
  EXPECT_EQ(s.faults[0].tick, 15u);
  EXPECT_EQ(s.ticks, 35u);  // 20 ticks of safe state, then the loop stops itself
}

TEST(ControlLoop, ParametersSwapAtATickBoundaryAndARejectedSetIsCounted) {
  Fixture f;
  f.config.max_ticks = 80;
  f.law.gain = 0.0;
  f.law.bias = VectorX::Constant(7, 2.0);
  control::ControllerParameters slow;
  slow.max_delta_tau = 0.25;
  control::ControllerParameters rejected;
  rejected.max_delta_tau = -1.0;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  ParameterPublisher parameters = loop.claimParameters("test");
  f.backend.on_read = [&](long tick, BackendState& state) {
    if (tick == 25) parameters.publish(slow);
    if (tick == 30) parameters.publish(rejected);
    if (tick == 40) state.q[0] = std::nan("");
  };
  const std::vector<TickRecord> records = f.run(loop);
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(s.parameter_swaps, 1u);
  EXPECT_EQ(s.parameter_rejections, 1u);
  EXPECT_EQ(f.law.parameter_ticks_.load(), 25);  // before the law's update of tick 25
  EXPECT_TRUE(records[25].flags & kLoopFlagParameters);
  EXPECT_FALSE(records[26].flags & kLoopFlagParameters);
  // The safe state is approached at the new rate limit.
  EXPECT_NEAR(f.backend.written(40)[1], 2.0 - 0.25, 1e-12);
}

TEST(ControlLoop, AnUnsafeInitialStateDoesNotStart) {
  Fixture f;
  f.backend.state_.q[1] = std::nan("");
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  EXPECT_THROW(loop.start(), std::runtime_error);
  EXPECT_FALSE(loop.running());
  EXPECT_EQ(f.backend.writes(), 0);
}

TEST(ControlLoop, RejectsNonFiniteTargetsAtPublication) {
  Fixture f;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  TargetPublisher targets =
      loop.claimTargets("test", TargetKinds::all().without(TargetKind::kJoint));
  Transform bad;
  bad.translation.x() = std::nan("");
  EXPECT_FALSE(targets.publishPose(bad));
  EXPECT_FALSE(targets.publishJoint({test::fr3Home(), {}}));  // not claimed
  EXPECT_FALSE(targets.publishStiffness(Vector6(Vector6::Constant(-1.0))));
  EXPECT_TRUE(targets.publishWrench(Vector6::Zero()));
  TargetPublisher joint = loop.claimTargets("joint test", TargetKind::kJoint);
  EXPECT_FALSE(joint.publishJoint({VectorX::Constant(7, INFINITY), {}}));
  EXPECT_FALSE(joint.publishJoint({VectorX::Zero(6), {}}));
  EXPECT_TRUE(joint.publishJoint({test::fr3Home(), {}}));
}

TEST(ControlLoop, RealtimeTryReportsWhatItGot) {
  Fixture f;
  f.config.max_ticks = 50;
  f.config.realtime.mode = RealtimeMode::kTry;
  f.config.realtime.lock_memory = false;  // process-wide: not in a test
  f.config.realtime.cpu = 0;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const RealtimeReport report = loop.start();
  loop.join();
  EXPECT_EQ(loop.statistics().ticks, 50u);
  // Either granted, or each refusal explained with a fix.
  if (!report.fifo) {
    ASSERT_FALSE(report.problems.empty());
    EXPECT_NE(report.problems[0].find("limits.conf"), std::string::npos) << report.problems[0];
  } else {
    EXPECT_EQ(report.priority, 80);
  }
}

// Every crossing at once, from real threads: four target publishers and a parameter
// publisher, back to back (>= 10 kHz each), a status reader and the log writer. Targets carry
// internal checksums; the law sees only whole values and the log has a row per tick.
TEST(ControlLoop, ConcurrentPublishersAt10kHzCrossWhole) {
  Fixture f;
  f.config.rate_hz = 1000.0;
  f.config.log_capacity = 1 << 12;
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  // One writer per mailbox, each on its own thread.
  TargetPublisher pose = loop.claimTargets("pose thread", TargetKind::kPose);
  TargetPublisher joint = loop.claimTargets("joint thread", TargetKind::kJoint);
  TargetPublisher wrench = loop.claimTargets("wrench thread", TargetKind::kWrench);
  TargetPublisher stiffness = loop.claimTargets("stiffness thread", TargetKind::kStiffness);
  ParameterPublisher parameters = loop.claimParameters("parameter thread");
  const std::string path = test::tempPath("loop_concurrent.csv");
  LogWriter writer(path, 7, false, *loop.logRing());
  writer.start();
  loop.start();
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> published[5] = {};
  const auto paced = [&](int index, auto publish) {
    return std::thread([&, index, publish] {
      std::uint64_t s = 0;
      while (!stop.load(std::memory_order_relaxed)) {
        publish(++s);
        published[index].store(s, std::memory_order_relaxed);
        std::this_thread::yield();  // back to back, but fair to the other threads
      }
    });
  };
  const Transform home = poseAt(f.model, test::fr3Home());
  std::vector<std::thread> threads;
  threads.push_back(paced(0, [&](std::uint64_t s) {
    Transform p = home;
    const double a = 1e-6 * static_cast<double>(s % 1000);
    p.translation += Vector3d(a, 2 * a, 3 * a);
    p.rotation = so3Exp(Vector3d(0, 0, 100 * a)) * home.rotation;
    pose.publishPose(p);
  }));
  threads.push_back(paced(1, [&](std::uint64_t s) {
    JointTarget j{test::fr3Home(), VectorX::Zero(7)};
    for (int i = 0; i < 7; ++i) j.q[i] += 1e-6 * static_cast<double>(s % 1000) * (i + 1);
    joint.publishJoint(j);
  }));
  threads.push_back(paced(2, [&](std::uint64_t s) {
    wrench.publishWrench(Vector6::Constant(static_cast<double>(s % 100)));
  }));
  threads.push_back(paced(3, [&](std::uint64_t s) {
    stiffness.publishStiffness(Vector6(Vector6::Constant(static_cast<double>(s % 100))));
  }));
  threads.push_back(paced(4, [&](std::uint64_t s) {
    control::ControllerParameters p;
    p.max_delta_tau = 0.1 + 1e-3 * static_cast<double>(s % 100);
    parameters.publish(p);
  }));
  std::uint64_t status_reads = 0, status_torn = 0;
  // A fixed amount of work, not a rate: 20000 values from every writer and 0.5 s (their rate on an
  // idle machine is printed; these machines are shared, so it is not asserted).
  constexpr std::uint64_t kValuesPerWriter = 20000;
  const auto begin = std::chrono::steady_clock::now();
  const auto enough = [&] {
    for (const auto& p : published)
      if (p.load(std::memory_order_relaxed) < kValuesPerWriter) return false;
    return std::chrono::steady_clock::now() > begin + std::chrono::milliseconds(500);
  };
  while (!enough() && std::chrono::steady_clock::now() < begin + std::chrono::seconds(120)) {
    TickRecord r;
    if (loop.latestState(r) == 0) continue;  // before the first tick
    ++status_reads;
    if (r.dof != 7 || std::abs(r.t - static_cast<double>(r.tick) * 1e-3) > 1e-12) ++status_torn;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  stop = true;
  for (std::thread& t : threads) t.join();
  loop.requestStop();
  loop.join();
  const std::uint64_t rows = writer.finish();
  const LoopStatistics& s = loop.statistics();
  EXPECT_EQ(status_torn, 0u);
  EXPECT_GT(status_reads, 100u);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  for (int i = 0; i < 5; ++i) {
    EXPECT_GE(published[i].load(), kValuesPerWriter) << i;
    std::printf("writer %d: %.1f kHz against the %.0f Hz loop (%llu ticks)\n", i,
                1e-3 * static_cast<double>(published[i].load()) / seconds, 1.0 / s.period_s,
                static_cast<unsigned long long>(s.ticks));
  }
  EXPECT_EQ(rows, s.ticks);
  EXPECT_EQ(s.ring_drops, 0u);
  EXPECT_GT(s.parameter_swaps, 0u);
  EXPECT_LE(s.parameter_swaps, s.ticks);
  EXPECT_FALSE(s.faulted());
  // Every pose and joint target the law got is one whole published value.
  for (long k = 0; k < f.law.updates(); ++k) {
    const Transform& p = f.law.targetPose(k);
    const Vector3d d = p.translation - home.translation;
    EXPECT_NEAR(d.y(), 2 * d.x(), 1e-12) << k;
    EXPECT_NEAR(d.z(), 3 * d.x(), 1e-12) << k;
    const Vector3d w = so3Log(p.rotation * home.rotation.transpose());
    EXPECT_NEAR(w.z(), 100 * d.x(), 1e-9) << k;
    const VectorX dq = f.law.targetQ(k) - test::fr3Home();
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(dq[i], dq[0] * (i + 1), 1e-12) << k;
  }
  std::remove(path.c_str());
}

TEST(LogWriter, OneRowPerTickThatParsesBack) {
  Fixture f;
  f.config.max_ticks = 500;
  f.config.log_capacity = 64;  // smaller than the run: the writer drains while it runs
  f.backend.state_.qd = VectorX::Constant(7, 0.1);
  ControlLoop loop(f.model, f.backend, f.law, f.config);
  const std::string path = test::tempPath("loop_log.csv");
  LogWriter writer(path, 7, false, *loop.logRing());
  writer.start();
  loop.start();
  loop.join();
  EXPECT_EQ(writer.finish(), 500u);
  EXPECT_EQ(loop.statistics().ring_drops, 0u);

  std::ifstream file(path);
  std::string line;
  ASSERT_TRUE(std::getline(file, line));
  const std::vector<std::string> columns = logColumnNames(7);
  std::string expected_header;
  for (const std::string& c : columns) expected_header += (expected_header.empty() ? "" : ",") + c;
  EXPECT_EQ(line, expected_header);
  // The layout of architecture.md: t, q1..qn, qd1..qdn, tau1..taun first.
  EXPECT_EQ(columns[0], "t");
  EXPECT_EQ(columns[1], "q1");
  EXPECT_EQ(columns[8], "qd1");
  EXPECT_EQ(columns[15], "tau1");
  EXPECT_EQ(columns[22], "tau_cmd1");
  long rows = 0;
  while (std::getline(file, line)) {
    std::vector<double> values;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, ',')) values.push_back(std::stod(field));
    ASSERT_EQ(values.size(), columns.size()) << "row " << rows;
    EXPECT_NEAR(values[0], rows * 1e-3, 1e-12);
    EXPECT_EQ(values[columns.size() - 3], static_cast<double>(rows));  // tick
    EXPECT_NEAR(values[8], 0.1, 1e-12);                                // qd1
    EXPECT_NEAR(values[1], test::fr3Home()[0] + 0.1e-3 * static_cast<double>(rows), 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, 500);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace crisp::loop
