// The CAN gripper end to end: the control loop (its gripper's position loop with the force
// limit) over the real CAN backend, the emulated bus and a gripper motor whose fingers an
// analytic plant moves (the emulator's own, or finger_plant.hpp with an object). A target
// is reached, closing on the object holds it at the force limit, and a silent or
// over-current gripper motor puts the loop in its safe state naming the motor. A silent or
// over-current arm motor stops the arm's motors while the gripper keeps the force its
// safe state gives it (hold by default, whatever the arm's safe state is).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "crisp/control/gripper.hpp"
#include "crisp/loop/control_loop.hpp"
#include "emulated_arm.hpp"
#include "gripping_backend.hpp"
#include "loop_test_support.hpp"

namespace crisp::can {
namespace {

// The test arm's gripper figures (fr3_can_testarm.yaml).
control::GripperParameters testArmGripper() {
  control::GripperParameters p;
  p.opening_min = 0.0;
  p.opening_max = 0.08;
  p.max_speed = 0.1;
  p.default_speed = 0.1;
  p.force_continuous = 70.0;
  p.force_peak = 140.0;
  return p;
}

struct Rig {
  Model model = test::loadFr3();  // the test arm's kinematics are the FR3's
  CanConfig config = test::testArmConfig();
  std::shared_ptr<test::FingerProbe> probe = std::make_shared<test::FingerProbe>();
  std::unique_ptr<EmulatedCanBackend> backend;
  test::FakeLaw law{7};  // a joint spring holding the start
  loop::LoopConfig loop_config;

  // fingers: the plant's gripper; none: the emulator moves fingers of its own.
  explicit Rig(const FaultInjection& faults = {}, const test::FingerPlant* fingers = nullptr) {
    if (fingers != nullptr) {
      start(faults,
            std::make_unique<test::FingeredArmPlant>(test::testArmPlant(), *fingers, probe));
    } else {
      start(faults, std::make_unique<test::DampedInertiaPlant>(test::testArmPlant()));
    }
  }
  Rig(const FaultInjection& faults, std::unique_ptr<EmulatedPlant> plant) {
    start(faults, std::move(plant));
  }
  void start(const FaultInjection& faults, std::unique_ptr<EmulatedPlant> plant) {
    backend = makeEmulatedCanBackend(config, std::move(plant), faults, true);
    loop::BackendState initial;
    initial.q = test::testArmHome();
    initial.qd = VectorX::Zero(7);
    backend->configure(initial);
    backend->activate();
    loop_config.safety.safe_damping = VectorX::Constant(7, 10.0);
    loop_config.log_capacity = 1 << 13;
    loop_config.wait_for_log_space = true;
    loop_config.gripper = testArmGripper();
  }

  // Runs `ticks` ticks with the gripper command given before the first; once the loop has
  // done `snapshot_tick` ticks, the emulated motors and the fingers are read (while running:
  // at the end the shutdown's zero torque has replaced what the run commanded).
  std::vector<loop::TickRecord> run(long ticks, const control::GripperCommand& command,
                                    long snapshot_tick = -1) {
    loop_config.max_ticks = ticks;
    loop::ControlLoop loop(model, *backend, law, loop_config);
    loop::TargetPublisher targets = loop.claimTargets("test", loop::TargetKind::kGripper);
    EXPECT_TRUE(targets.publishGripper(command));
    std::vector<loop::TickRecord> records;
    loop.start();
    loop::TickRecord r;
    const auto snapshot = [&] {
      motors = backend->emulator().records();
      closing_force = probe->closing_force.load();
      contact_force = probe->contact_force.load();
      double opening = 0.0, speed = 0.0;
      backend->emulator().gripperState(opening, speed, applied_force);
      snapshot_opening = probe->opening.load();
      gripper_held = backend->can().gripperHeldAfterFault();
      snapshot_ticks = loop.ticks();
    };
    const auto due = [&] {
      return snapshot_tick >= 0 && motors.empty() &&
             loop.ticks() >= static_cast<std::uint64_t>(snapshot_tick);
    };
    // Looked at after every record: a loop that keeps pace with the reader would otherwise
    // keep the inner loop going to the run's end.
    while (loop.running()) {
      while (loop.logRing()->pop(r)) {
        records.push_back(r);
        if (due()) snapshot();
      }
      if (due()) snapshot();
    }
    loop.join();
    while (loop.logRing()->pop(r)) records.push_back(r);
    statistics = loop.statistics();
    return records;
  }

  loop::LoopStatistics statistics;
  std::vector<EmulatedMotorRecord> motors;          // at snapshot_tick
  double closing_force = 0.0, contact_force = 0.0;  // the probe's
  double applied_force = 0.0;                       // the emulated motor's closing force
  double snapshot_opening = 0.0;                    // the probe's
  bool gripper_held = false;                        // gripperHeldAfterFault()
  std::uint64_t snapshot_ticks = 0;                 // when the snapshot was taken
};

const control::GraspState kHeld = control::GraspState::kHeld;

TEST(CanGripperLoop, ReachesATargetOpening) {
  Rig rig;  // the emulator's own fingers (the plant has no gripper)
  EXPECT_EQ(rig.backend->emulator().gripperPlant(), "analytic fingers");
  // From open (0.08 m) to 0.03 m at 0.1 m/s: 0.5 s, then settled.
  const std::vector<loop::TickRecord> records = rig.run(1500, {0.03, 0.1, 0.0});
  ASSERT_EQ(records.size(), 1500u);
  EXPECT_FALSE(rig.statistics.faulted()) << rig.backend->lastError();
  EXPECT_TRUE(records.front().flags & loop::kLoopFlagGripper);
  EXPECT_NEAR(records.front().gripper_opening, 0.08, 1e-4);  // started open
  const loop::TickRecord& last = records.back();
  EXPECT_NEAR(last.gripper_opening, 0.03, 0.3e-3);
  EXPECT_EQ(last.gripper_grasp, static_cast<std::uint32_t>(control::GraspState::kReached));
  // The opening the loop read is the emulated fingers' (one reply old, one position count
  // 0.38 mrad = 7.6 um at 0.02 m/rad), and it never moved faster than the speed asked.
  double opening = 0.0, speed = 0.0, force = 0.0;
  rig.backend->emulator().gripperState(opening, speed, force);
  EXPECT_NEAR(last.gripper_opening, opening, 2e-5);
  double fastest = 0.0;
  for (const loop::TickRecord& r : records) fastest = std::fmax(fastest, std::abs(r.gripper_speed));
  EXPECT_LT(fastest, 0.1 * 1.1);
  EXPECT_GT(fastest, 0.1 * 0.8);
}

TEST(CanGripperLoop, ClosingOnAnObjectHoldsItAtTheForceLimit) {
  test::FingerPlant fingers;
  fingers.object = true;  // 5 cm wide
  Rig rig({}, &fingers);
  EXPECT_EQ(rig.backend->emulator().gripperPlant(), "the plant's gripper");
  const std::vector<loop::TickRecord> records = rig.run(2000, {0.0, 0.0, 40.0}, 1800);
  EXPECT_FALSE(rig.statistics.faulted()) << rig.backend->lastError();
  ASSERT_EQ(rig.motors.size(), 8u);
  const loop::TickRecord& last = records.back();
  EXPECT_EQ(last.gripper_grasp, static_cast<std::uint32_t>(kHeld));
  EXPECT_DOUBLE_EQ(last.gripper_force_limit, 40.0);
  // Stopped at the object (squeezed by 0.2 mm at 40 N), short of the target.
  EXPECT_NEAR(last.gripper_opening, 0.05, 0.5e-3);
  // The fingers squeeze with the limit: the force through the 12-bit torque field is within
  // a count (4.9 mNm / 0.02 m/rad = 0.24 N) of the command, as is the object's push back.
  const double count = quantum(-10.0, 10.0, kTorqueBits) / 0.02;
  EXPECT_NEAR(last.gripper_force_cmd, 40.0, 0.5);
  EXPECT_NEAR(rig.closing_force, last.gripper_force_cmd, count);
  EXPECT_NEAR(rig.contact_force, 40.0, 0.5 + count);
  // The motor's measured torque comes back as the force (+ closing).
  EXPECT_NEAR(last.gripper_force, 40.0, 0.5 + 2 * count);
  // The torque the motor was sent: force times the lever, positive closing (direction -1).
  const EmulatedMotorRecord& motor = rig.motors[7];
  EXPECT_EQ(motor.last_command.kp, 0.0);
  EXPECT_EQ(motor.last_command.kd, 0.0);
  EXPECT_NEAR(motor.last_command.t, 0.02 * last.gripper_force_cmd, 2 * count * 0.02);
  EXPECT_TRUE(motor.enabled);
  // Held from some tick on, and from then to the end.
  std::size_t held_from = records.size();
  for (std::size_t k = records.size(); k-- > 0;) {
    if (records[k].gripper_grasp != static_cast<std::uint32_t>(kHeld)) break;
    held_from = k;
  }
  EXPECT_LT(held_from, 1500u);
}

// BackendPlant (what `crisp run --can-emulate` wraps the MuJoCo plant in): the wrapped
// backend's gripper is the emulated gripper motor's plant, as the MJCF's fingers are once the
// MuJoCo plant has them. Here a scripted arm with analytic fingers (gripping_backend.hpp).
TEST(CanGripperLoop, ABackendPlantsGripperIsTheMotorsPlant) {
  auto inner = std::make_unique<test::GrippingBackend>(1000);
  inner->fingers.object = true;
  test::GrippingBackend* gripping = inner.get();
  Rig rig({}, std::make_unique<BackendPlant>(std::move(inner)));
  EXPECT_EQ(rig.backend->emulator().gripperPlant(), "the plant's gripper");
  const std::vector<loop::TickRecord> records = rig.run(2000, {0.0, 0.0, 40.0}, 1800);
  EXPECT_FALSE(rig.statistics.faulted()) << rig.backend->lastError();
  const loop::TickRecord& last = records.back();
  EXPECT_EQ(last.gripper_grasp, static_cast<std::uint32_t>(kHeld));
  EXPECT_NEAR(last.gripper_opening, 0.05, 0.5e-3);
  const double count = quantum(-10.0, 10.0, kTorqueBits) / 0.02;
  EXPECT_NEAR(rig.applied_force, 40.0, 0.5 + count);
  // The wrapped backend's fingers stopped at the object (the emulator's thread has ended).
  EXPECT_NEAR(gripping->fingers.x, 0.05, 0.5e-3);
}

// The fault's last steps: every motor (the gripper's too) got zero torque and left motor mode.
void expectAllMotorsOff(const Rig& rig) {
  const std::vector<EmulatedMotorRecord> records = rig.backend->emulator().records();
  ASSERT_EQ(records.size(), 8u);
  for (int m = 0; m < 8; ++m) {
    const CanJoint& motor = rig.config.motor(m);
    EXPECT_FALSE(records[m].enabled) << motor.joint;
    EXPECT_GE(records[m].exit, 2u) << motor.joint;  // the probe's, the fault's
    EXPECT_LE(std::abs(records[m].last_command_before_exit.t),
              quantum(-motor.limits.t_max, motor.limits.t_max, kTorqueBits))
        << motor.joint;
  }
}

TEST(CanGripperLoop, ASilentGripperMotorReachesTheSafeState) {
  FaultInjection faults;
  faults.joint = 7;  // the gripper's motor alone
  faults.silence_after = 0.3;
  test::FingerPlant fingers;
  fingers.object = true;
  Rig rig(faults, &fingers);
  const std::vector<loop::TickRecord> records = rig.run(1000, {0.0, 0.0, 40.0});
  ASSERT_TRUE(rig.statistics.faulted());
  const loop::FaultEvent& fault = rig.statistics.faults[0];
  EXPECT_EQ(fault.reason, loop::FaultReason::kBackendTimeout);
  EXPECT_EQ(fault.status, loop::BackendStatus::kSilent);
  // Silent from 0.3 s of emulated time; five misses in a row (the preset's) fault.
  EXPECT_GE(fault.tick, 300u);
  EXPECT_LE(fault.tick, 310u);
  const std::string error = rig.backend->lastError();
  EXPECT_NE(error.find("gripper motor 0x08 on can2: no usable reply for 5 ticks in a row"),
            std::string::npos)
      << error;
  EXPECT_EQ(rig.backend->can().faultJoint(), 7);
  for (std::size_t k = fault.tick; k < records.size(); ++k)
    ASSERT_TRUE(records[k].flags & loop::kLoopFlagFault) << k;
  EXPECT_FALSE(records[fault.tick - 1].flags & loop::kLoopFlagFault);
  expectAllMotorsOff(rig);
}

TEST(CanGripperLoop, AnOverCurrentGripperMotorReachesTheSafeState) {
  FaultInjection faults;
  faults.error = parseMotorError("gripper:0xA@0.3", test::testArmConfig());
  test::FingerPlant fingers;
  fingers.object = true;
  Rig rig(faults, &fingers);
  const std::vector<loop::TickRecord> records = rig.run(1000, {0.0, 0.0, 40.0});
  ASSERT_TRUE(rig.statistics.faulted());
  const loop::FaultEvent& fault = rig.statistics.faults[0];
  EXPECT_EQ(fault.reason, loop::FaultReason::kBackendError);
  EXPECT_EQ(fault.status, loop::BackendStatus::kError);
  EXPECT_GE(fault.tick, 300u);
  EXPECT_LE(fault.tick, 303u);
  const std::string error = rig.backend->lastError();
  EXPECT_NE(
      error.find("gripper motor 0x08 on can2: the motor reports over-current (Damiao state 0xA)"),
      std::string::npos)
      << error;
  EXPECT_NE(error.find("all motors were commanded zero torque and left motor mode"),
            std::string::npos)
      << error;
  for (std::size_t k = fault.tick; k < records.size(); ++k)
    ASSERT_TRUE(records[k].flags & loop::kLoopFlagFault) << k;
  expectAllMotorsOff(rig);
}

// ---------------------------------------------------------------------------------------
// An arm motor's fault while the gripper holds the 5 cm object at 40 N (closed from 0.08 m
// at 0.1 m/s: held well before 1 s, when the fault comes).

struct ArmFault {
  const char* name;
  bool silent;  // a silent arm motor; else one reporting over-current
};

FaultInjection armFaultAtOneSecond(const ArmFault& kind) {
  FaultInjection faults;
  if (kind.silent) {
    faults.joint = 3;  // fr3_joint4's motor alone
    faults.silence_after = 1.0;
  } else {
    faults.error = parseMotorError("4:2@1.0", test::testArmConfig());  // AK80-64: over-current
  }
  return faults;
}

// After the fault: the arm's motors off, the gripper's still commanded.
void expectArmOffGripperOn(const Rig& rig) {
  ASSERT_EQ(rig.motors.size(), 8u);
  for (int m = 0; m < 7; ++m) {
    EXPECT_FALSE(rig.motors[m].enabled) << rig.config.motor(m).joint;
    EXPECT_GE(rig.motors[m].exit, 2u) << rig.config.motor(m).joint;  // the probe's, the fault's
  }
  EXPECT_TRUE(rig.motors[7].enabled)
      << rig.backend->lastError() << " snapshot at tick " << rig.snapshot_ticks;
  EXPECT_EQ(rig.motors[7].exit, 1u);  // the start-up probe's only
  EXPECT_TRUE(rig.gripper_held);
}

// The snapshot within a few ticks of its tick: the free-running loop waits for the test to
// take its records, 64 at most ahead.
constexpr std::size_t kPacedLog = 64;

// A fault and the arm's safe state; printed by its name (the test's name ends with it).
struct ArmFaultCase {
  const char* name;
  ArmFault fault;
  loop::SafeState arm_safe_state;
};
void PrintTo(const ArmFaultCase& c, std::ostream* os) { *os << c.name; }

class CanGripperAfterAnArmFault : public ::testing::TestWithParam<ArmFaultCase> {};

// The default gripper safe state, hold: the fingers go on squeezing with the force they had,
// for the second after the fault, whether the arm's safe state damps or lets go.
TEST_P(CanGripperAfterAnArmFault, TheGripperHoldsItsForce) {
  const ArmFault kind = GetParam().fault;
  const loop::SafeState arm_safe_state = GetParam().arm_safe_state;
  test::FingerPlant fingers;
  fingers.object = true;
  Rig rig(armFaultAtOneSecond(kind), &fingers);
  rig.loop_config.log_capacity = kPacedLog;
  rig.loop_config.safety.safe_state = arm_safe_state;
  const std::vector<loop::TickRecord> records = rig.run(2200, {0.0, 0.0, 40.0}, 2000);
  ASSERT_TRUE(rig.statistics.faulted());
  const loop::FaultEvent& fault = rig.statistics.faults[0];
  EXPECT_EQ(fault.reason,
            kind.silent ? loop::FaultReason::kBackendTimeout : loop::FaultReason::kBackendError);
  EXPECT_GE(fault.tick, 1000u);
  EXPECT_LE(fault.tick, 1010u);
  EXPECT_EQ(rig.backend->can().faultJoint(), 3);
  EXPECT_NE(
      rig.backend->lastError().find(kind.silent ? "fr3_joint4 (motor 0x04 on can1): no usable reply"
                                                : "fr3_joint4 (motor 0x04 on can1): the motor "
                                                  "reports over-current"),
      std::string::npos)
      << rig.backend->lastError();
  EXPECT_EQ(records[fault.tick - 1].gripper_grasp, static_cast<std::uint32_t>(kHeld));
  const std::string error = rig.backend->lastError();
  EXPECT_NE(error.find("the arm's motors were commanded zero torque and left motor mode; the "
                       "gripper's motor (gripper motor 0x08 on can2) kept its safe state"),
            std::string::npos)
      << error;
  EXPECT_EQ(error.find("stopped too"), std::string::npos) << error;
  expectArmOffGripperOn(rig);
  // A second after the fault: the motor still gets the force times the lever, the fingers
  // still squeeze the object with it and the loop reads it back.
  const double count = quantum(-10.0, 10.0, kTorqueBits) / 0.02;
  EXPECT_GT(rig.motors[7].commands, 1900u);  // one a tick, before and after the fault
  EXPECT_NEAR(rig.motors[7].last_command.t, 0.02 * 40.0, 2 * count * 0.02);
  EXPECT_NEAR(rig.closing_force, 40.0, 0.5 + count);
  EXPECT_NEAR(rig.contact_force, 40.0, 0.5 + 2 * count);
  EXPECT_NEAR(rig.snapshot_opening, 0.05, 0.5e-3);
  for (std::size_t k = fault.tick + 20; k < 2000; ++k) {
    ASSERT_TRUE(records[k].flags & loop::kLoopFlagFault) << k;
    ASSERT_NEAR(records[k].gripper_force, 40.0, 0.5 + 2 * count) << k;
    ASSERT_NEAR(records[k].gripper_opening, 0.05, 0.5e-3) << k;
  }
  // The run's end stops every motor, the gripper's too.
  EXPECT_FALSE(rig.backend->can().gripperHeldAfterFault());
  expectAllMotorsOff(rig);
}

INSTANTIATE_TEST_SUITE_P(
    SilentOrOverCurrentMotorAnyArmSafeState, CanGripperAfterAnArmFault,
    ::testing::Values(
        ArmFaultCase{"silentJointDamping", {"silent", true}, loop::SafeState::kJointDamping},
        ArmFaultCase{"silentZeroTorque", {"silent", true}, loop::SafeState::kZeroTorque},
        ArmFaultCase{
            "overcurrentJointDamping", {"overcurrent", false}, loop::SafeState::kJointDamping},
        ArmFaultCase{
            "overcurrentZeroTorque", {"overcurrent", false}, loop::SafeState::kZeroTorque}),
    [](const auto& info) { return std::string(info.param.name); });

// The robot preset says otherwise: relax lets the object go (zero force, the motor still in
// motor mode), open opens at the continuous force.
TEST(CanGripperLoop, AfterAnArmFaultTheGrippersSafeStateIsThePresets) {
  for (const loop::GripperSafeState safe :
       {loop::GripperSafeState::kRelax, loop::GripperSafeState::kOpen}) {
    SCOPED_TRACE(loop::gripperSafeStateName(safe));
    test::FingerPlant fingers;
    fingers.object = true;
    // A drive's drag: opening at 70 N the fingers move at 0.35 m/s, within what the motor's
    // reply can say (30 rad/s x 0.02 m/rad); an undamped 0.2 kg would outrun it, and its
    // replies would be refused as position jumps.
    fingers.damping = 200.0;
    Rig rig(armFaultAtOneSecond({"silent", true}), &fingers);
    rig.loop_config.log_capacity = kPacedLog;
    rig.loop_config.safety.gripper_safe_state = safe;
    const std::vector<loop::TickRecord> records = rig.run(2200, {0.0, 0.0, 40.0}, 2000);
    ASSERT_TRUE(rig.statistics.faulted());
    expectArmOffGripperOn(rig);
    const double count = quantum(-10.0, 10.0, kTorqueBits) / 0.02;
    if (safe == loop::GripperSafeState::kRelax) {
      EXPECT_NEAR(rig.motors[7].last_command.t, 0.0, count * 0.02);
      EXPECT_NEAR(rig.closing_force, 0.0, count);
      EXPECT_NEAR(rig.contact_force, 0.0, count);  // nothing squeezes the object any more
    } else {
      EXPECT_NEAR(rig.motors[7].last_command.t, -0.02 * 70.0, 2 * count * 0.02);
      EXPECT_NEAR(rig.snapshot_opening, 0.08, 1e-3);  // opened to the stop
    }
  }
}

// The gripper's motor spared by the arm's fault, then silent too: after its own miss run it
// is stopped as well, and the error says so.
TEST(CanGripperLoop, ASparedGripperMotorThatFailsInTurnIsStoppedToo) {
  FaultInjection faults;
  faults.silence_after = 1.0;  // every motor
  test::FingerPlant fingers;
  fingers.object = true;
  Rig rig(faults, &fingers);
  rig.loop_config.log_capacity = kPacedLog;
  const std::vector<loop::TickRecord> records = rig.run(1500, {0.0, 0.0, 40.0}, 1400);
  ASSERT_TRUE(rig.statistics.faulted());
  EXPECT_LT(rig.backend->can().faultJoint(), 7);  // an arm motor's run ended first
  EXPECT_FALSE(rig.gripper_held);
  ASSERT_EQ(rig.motors.size(), 8u);
  EXPECT_FALSE(rig.motors[7].enabled);
  EXPECT_GE(rig.motors[7].exit, 2u);
  // Its last commands came a few ticks after the fault, not to the snapshot.
  EXPECT_LT(rig.motors[7].commands, 1030u);
  const std::string error = rig.backend->lastError();
  EXPECT_NE(error.find("kept its safe state (gripper: safe_state), then missed its replies and "
                       "was stopped too"),
            std::string::npos)
      << error;
  expectAllMotorsOff(rig);
}

}  // namespace
}  // namespace crisp::can
