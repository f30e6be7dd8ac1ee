// End to end through the emulated bus: the real CAN backend, socketpairs, the motor
// emulator and damped-inertia joints; then every injected fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>
#include <vector>

#include "crisp/can/can_error.hpp"
#include "emulated_arm.hpp"

namespace crisp::can {
namespace {

using test::DampedInertia;

constexpr double kPi = 3.14159265358979323846;

// Joint-space PD: tau = kp (q_ref - q) + kd (qd_ref - qd), kd critical for the plant's inertia.
struct PdLaw {
  double kp = 100.0;
  VectorX kd;
  VectorX q0;
  double amplitude = 0.2;  // rad
  double frequency = 0.5;  // Hz

  VectorX limit;  // the controller's torque limit: min(model, motor), here the motor's

  PdLaw(const DampedInertia& plant, const CanConfig& config)
      : kd(7), q0(plant.q), limit(config.jointTorqueLimits()) {
    for (int j = 0; j < 7; ++j) kd[j] = 2.0 * std::sqrt(kp * plant.inertia[j]);
  }
  // Starts at q0 with a velocity step only; phases differ per joint.
  double reference(int j, double t) const {
    return q0[j] + amplitude * (std::sin(2 * kPi * frequency * t + 0.5 * j) - std::sin(0.5 * j));
  }
  double referenceRate(int j, double t) const {
    return amplitude * 2 * kPi * frequency * std::cos(2 * kPi * frequency * t + 0.5 * j);
  }
  VectorX torque(const VectorX& q, const VectorX& qd, double t) const {
    VectorX tau(7);
    for (int j = 0; j < 7; ++j)
      tau[j] = std::clamp(kp * (reference(j, t) - q[j]) + kd[j] * (referenceRate(j, t) - qd[j]),
                          -limit[j], limit[j]);
    return tau;
  }
};

struct RunResult {
  int fault_tick = -1;  // first tick whose read() or write() was not kOk
  loop::BackendStatus status = loop::BackendStatus::kOk;
  std::vector<VectorX> q;  // measured, per tick
};

// The loop's order: read, control, write. Time is tick * period (the emulated plant's).
RunResult runLoop(loop::Backend& backend, const PdLaw& law, int ticks, double period = 0.001) {
  RunResult result;
  loop::BackendState state;
  for (int k = 1; k <= ticks; ++k) {
    loop::BackendStatus status = backend.read(state);
    const double t = (k - 1) * period;
    if (status == loop::BackendStatus::kOk) {
      result.q.push_back(state.q);
      status = backend.write(law.torque(state.q, state.qd, t));
    }
    if (status != loop::BackendStatus::kOk) {
      result.fault_tick = k;
      result.status = status;
      return result;
    }
  }
  return result;
}

// What a motor measures when it answers a command is the state before that command acts:
// the host sees, at tick k, the plant after k - 2 steps (k >= 2). delay = false: the sim
// backend's order (the state after k - 1 steps).
std::vector<VectorX> referenceRun(const PdLaw& law, int ticks, bool delay) {
  DampedInertia plant = test::testArmPlant();
  std::vector<VectorX> history{plant.q};
  std::vector<VectorX> history_qd{plant.qd};
  std::vector<VectorX> measured;
  for (int k = 1; k <= ticks; ++k) {
    const int index = delay ? std::max(k - 2, 0) : k - 1;
    const VectorX q = history[index];
    measured.push_back(q);
    plant.step(law.torque(q, history_qd[index], (k - 1) * 0.001));
    history.push_back(plant.q);
    history_qd.push_back(plant.qd);
  }
  return measured;
}

// Waits (not in the tick) until the emulator has seen `count` exit frames per motor.
std::vector<EmulatedMotorRecord> waitForExits(const MotorEmulator& emulator, std::uint64_t count) {
  for (int i = 0; i < 500; ++i) {
    const std::vector<EmulatedMotorRecord> records = emulator.records();
    bool all = true;
    for (const EmulatedMotorRecord& r : records) all = all && r.exit >= count;
    if (all) return records;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return emulator.records();
}

// stop(), then the records once every motor has handled stop()'s exit frame: the emulator
// answers on its own thread, and stop() may return on answers to earlier frames.
std::vector<EmulatedMotorRecord> stopAndWaitForExits(EmulatedCanBackend& backend) {
  std::uint64_t exits = std::numeric_limits<std::uint64_t>::max();
  for (const EmulatedMotorRecord& r : backend.emulator().records()) exits = std::min(exits, r.exit);
  backend.stop();
  return waitForExits(backend.emulator(), exits + 1);
}

// Every motor's last command before it left motor mode was zero torque, and it is disabled
// (the gripper's too).
void expectZeroTorqueAndDisabled(const CanConfig& config,
                                 const std::vector<EmulatedMotorRecord>& records) {
  for (int j = 0; j < config.motorCount(); ++j) {
    const EmulatedMotorRecord& r = records[j];
    const MitLimits& l = config.motor(j).limits;
    EXPECT_FALSE(r.enabled) << config.motor(j).joint;
    ASSERT_TRUE(r.last_command_before_exit_valid) << config.motor(j).joint;
    EXPECT_EQ(r.last_command_before_exit.kp, 0.0) << config.motor(j).joint;
    EXPECT_EQ(r.last_command_before_exit.kd, 0.0) << config.motor(j).joint;
    // Zero torque, as near as 12 bits come (half a count below).
    EXPECT_LE(std::abs(r.last_command_before_exit.t), quantum(-l.t_max, l.t_max, kTorqueBits))
        << config.motor(j).joint;
  }
}

TEST(EmulatedBus, TracksLikeTheDirectSimulationUpToQuantisation) {
  const CanConfig config = test::testArmConfig();
  auto backend = test::emulatedTestArm(config);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const int ticks = 3000;
  const RunResult run = runLoop(*backend, law, ticks);
  ASSERT_EQ(run.fault_tick, -1) << backend->lastError();
  backend->stop();
  const std::vector<VectorX> reference = referenceRun(law, ticks, true);
  const std::vector<VectorX> no_latency = referenceRun(law, ticks, false);
  for (int j = 0; j < 7; ++j) {
    const CanJoint& joint = config.joints[j];
    const MitLimits& l = joint.limits;
    // One count of each field, seen at the joint.
    const double dq = quantum(-l.p_max, l.p_max, kPositionBits) / joint.gear_ratio;
    const double dqd = quantum(-l.v_max, l.v_max, kVelocityBits) / joint.gear_ratio;
    const double dtau = quantum(-l.t_max, l.t_max, kTorqueBits) * joint.gear_ratio;
    // A torque disturbance d moves a critically damped PD joint by at most about d / kp; the
    // quantisation is at most one count of torque plus the gains times one count of q and qd.
    const double bound = 3.0 * (dtau + law.kp * dq + law.kd[j] * dqd) / law.kp;
    double worst = 0.0, worst_latency = 0.0, worst_tracking = 0.0;
    for (int k = 0; k < ticks; ++k) {
      worst = std::max(worst, std::abs(run.q[k][j] - reference[k][j]));
      worst_latency = std::max(worst_latency, std::abs(run.q[k][j] - no_latency[k][j]));
      if (k > 500)
        worst_tracking =
            std::max(worst_tracking, std::abs(run.q[k][j] - law.reference(j, k * 0.001)));
    }
    std::printf(
        "%s (%s): |q_can - q_ref| max %.2e rad (bound %.2e; counts q %.1e rad, qd %.1e "
        "rad/s, tau %.1e Nm); vs the sim order without the reply latency %.2e; tracking "
        "error %.2e\n",
        joint.joint.c_str(), joint.model.c_str(), worst, bound, dq, dqd, dtau, worst_latency,
        worst_tracking);
    EXPECT_LT(worst, bound) << joint.joint;
    EXPECT_LT(worst_latency, 0.01) << joint.joint;
    EXPECT_LT(worst_tracking, 0.05) << joint.joint;
  }
  for (int j = 0; j < 7; ++j) {
    const MotorStatistics s = backend->can().statistics(j);
    EXPECT_EQ(s.missing, 0u) << j;
    EXPECT_EQ(s.malformed, 0u) << j;
    EXPECT_EQ(s.replies, static_cast<std::uint64_t>(ticks - 1)) << j;
  }
  expectZeroTorqueAndDisabled(config, waitForExits(backend->emulator(), 2));
}

TEST(EmulatedBus, StartUpRefusesAMissingMotor) {
  const CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.absent = {3};
  auto backend = test::emulatedTestArm(config, faults);
  try {
    backend->configure({});
    backend->activate();
    FAIL() << "started without fr3_joint4's motor";
  } catch (const CanError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no reply from fr3_joint4 (AK80-64, motor id 0x04 on can1, replies "
                           "expected on id 0x00)"),
              std::string::npos)
        << message;
    EXPECT_EQ(message.find("fr3_joint1"), std::string::npos) << message;
  }
  for (const EmulatedMotorRecord& r : backend->emulator().records()) {
    EXPECT_EQ(r.enter, 0u);
    EXPECT_FALSE(r.enabled);
  }
}

TEST(EmulatedBus, StartUpRefusesAMotorInErrorUnlessCleared) {
  CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.error = parseMotorError("fr3_joint1:0x9", config);
  {
    auto backend = test::emulatedTestArm(config, faults);
    try {
      backend->configure({});
      backend->activate();
      FAIL() << "started with a motor in under-voltage";
    } catch (const CanError& e) {
      EXPECT_NE(std::string(e.what()).find("fr3_joint1 (motor 0x01 on can0) reports under-voltage "
                                           "(Damiao state 0x9) before start-up"),
                std::string::npos)
          << e.what();
    }
  }
  config.options.clear_errors = true;
  auto backend = test::emulatedTestArm(config, faults);
  backend->configure({});
  backend->activate();
  EXPECT_EQ(backend->emulator().records()[0].clear, 1u);
  EXPECT_TRUE(backend->emulator().records()[0].enabled);
}

struct FaultCase {
  const char* name;
  FaultInjection faults;
  int faults_from_tick;  // the first tick whose replies the fault removes
};

void expectTripWithinTheMisses(const FaultCase& c) {
  const CanConfig config = test::testArmConfig(0.02, 5);
  auto backend = test::emulatedTestArm(config, c.faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const RunResult run = runLoop(*backend, law, c.faults_from_tick + 50);
  ASSERT_GT(run.fault_tick, 0) << c.name << ": no fault";
  EXPECT_EQ(run.status, loop::BackendStatus::kSilent) << c.name;
  // The replies to tick k's commands are read at tick k + 1: N misses end at tick k + N.
  const int misses = config.options.max_consecutive_misses;
  EXPECT_GE(run.fault_tick, c.faults_from_tick + misses - 1) << c.name;
  EXPECT_LE(run.fault_tick, c.faults_from_tick + misses + 1) << c.name;
  EXPECT_EQ(backend->can().fault(), CanFault::kMissedReplies);
  const std::string message = backend->lastError();
  EXPECT_NE(message.find("fr3_joint1 (motor 0x01 on can0): no usable reply for 5 ticks in a row"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("commanded zero torque and left motor mode"), std::string::npos);
  // Before stop(): the backend's own safe state reached every motor (probe + fault = 2 exits).
  expectZeroTorqueAndDisabled(config, waitForExits(backend->emulator(), 2));
  expectZeroTorqueAndDisabled(config, stopAndWaitForExits(*backend));
}

TEST(EmulatedBus, HundredPercentDropTripsWithinTheConfiguredMisses) {
  FaultCase c{"drop 1.0", {}, 201};
  c.faults.drop = 1.0;
  c.faults.after = 0.2;
  expectTripWithinTheMisses(c);
}

TEST(EmulatedBus, SilenceTripsWithinTheConfiguredMisses) {
  FaultCase c{"silence after 0.3 s", {}, 301};
  c.faults.silence_after = 0.3;
  expectTripWithinTheMisses(c);
}

// Past 4096 ticks (the eight motors' 65536 frames) and past 4681 (the joints' seven): the
// emulator once recorded every frame by default into a vector reserved for 65536, and its
// reallocation, in the emulator's thread under its lock, held the whole bus up for more than
// the five 1 ms deadlines in a row that fault (crisp run --can-emulate at tick 4098). The
// cause is checked directly (nothing recorded unless asked); the run at the 1 ms deadline
// tolerates 50 misses in a row, since on a shared machine the emulator's thread (no real-time
// priority) may wait several milliseconds for a core now and then (CI: 5 in a row at tick
// 4248 beside the other tests, 14 missing of 4248).
TEST(EmulatedBus, SixThousandTicksAtTheTickDeadlineMissNoReply) {
  constexpr int kMisses = 50;
  const CanConfig config = test::testArmConfig(0.001, kMisses);
  ASSERT_TRUE(config.gripper.has_value());
  auto backend = test::emulatedTestArm(config);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const int ticks = 6000;
  const RunResult run = runLoop(*backend, law, ticks);
  ASSERT_EQ(run.fault_tick, -1) << backend->lastError();
  for (int j = 0; j < config.motorCount(); ++j) {
    const MotorStatistics s = backend->can().statistics(j);
    EXPECT_LT(s.max_consecutive_misses, static_cast<std::uint64_t>(kMisses))
        << config.motor(j).joint;
    EXPECT_EQ(s.missing + s.replies + s.malformed, static_cast<std::uint64_t>(ticks - 1));
  }
  EXPECT_TRUE(backend->emulator().frames().empty());  // nothing recorded unless asked
  backend->stop();
}

TEST(EmulatedBus, RecordsFramesWhenAskedUpToTheCapacity) {
  const CanConfig config = test::testArmConfig();
  auto backend = test::emulatedTestArm(config);
  backend->emulator().recordFrames(100);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  ASSERT_EQ(runLoop(*backend, law, 50).fault_tick, -1) << backend->lastError();
  backend->stop();
  const std::vector<RecordedFrame> frames = backend->emulator().frames();
  ASSERT_EQ(frames.size(), 100u);  // the start-up alone is more than 100 frames
  EXPECT_TRUE(frames.front().to_motors);
}

TEST(EmulatedBus, TenPercentDropKeepsRunningAndCounts) {
  // A dropped reply costs the whole deadline here (read() follows write() at once), so the
  // deadline is short; max_consecutive_misses 10 keeps a busy machine's late replies from
  // adding up to a fault. (With random 10 % loss and the default 5, a run of 5 losses has
  // probability 1e-5 per motor and tick: about one fault per 14 s on 7 motors at 1 kHz.)
  const CanConfig config = test::testArmConfig(0.005, 10);
  FaultInjection faults;
  faults.drop = 0.1;
  faults.seed = 7;
  auto backend = test::emulatedTestArm(config, faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const int ticks = 1000;
  const RunResult run = runLoop(*backend, law, ticks);
  ASSERT_EQ(run.fault_tick, -1) << backend->lastError();
  const std::vector<EmulatedMotorRecord> records = backend->emulator().records();
  std::printf("%s", backend->can().statisticsReport().c_str());
  for (int j = 0; j < 7; ++j) {
    const MotorStatistics s = backend->can().statistics(j);
    // Binomial(999, 0.1): mean 99.9, sd 9.5.
    EXPECT_NEAR(static_cast<double>(records[j].dropped), 99.9, 5 * 9.5) << j;
    EXPECT_GE(s.missing, records[j].dropped) << j;
    EXPECT_LE(s.missing, records[j].dropped + s.late + 2) << j;
    EXPECT_EQ(s.missing + s.replies + s.malformed, static_cast<std::uint64_t>(ticks - 1)) << j;
    EXPECT_LT(s.max_consecutive_misses, 10u) << j;
  }
  // Still tracking.
  const std::vector<VectorX> reference = referenceRun(law, ticks, true);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(run.q.back()[j], reference.back()[j], 0.02) << j;
  backend->stop();
}

void expectMotorErrorFault(const char* spec, const char* expected) {
  const CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.error = parseMotorError(spec, config);
  auto backend = test::emulatedTestArm(config, faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const RunResult run = runLoop(*backend, law, 400);
  ASSERT_GT(run.fault_tick, 0) << spec;
  EXPECT_EQ(run.status, loop::BackendStatus::kError) << spec;
  // Active after step 100; the reply to tick 101's command carries it; read at tick 102.
  EXPECT_GE(run.fault_tick, 100) << spec;
  EXPECT_LE(run.fault_tick, 103) << spec;
  EXPECT_EQ(backend->can().fault(), CanFault::kMotorError);
  EXPECT_NE(backend->lastError().find(expected), std::string::npos) << backend->lastError();
  expectZeroTorqueAndDisabled(config, stopAndWaitForExits(*backend));
}

TEST(EmulatedBus, DamiaoErrorCodeFaultsWithItsReason) {
  expectMotorErrorFault("fr3_joint1:0xB@0.1",
                        "fr3_joint1 (motor 0x01 on can0): the motor reports MOS over-temperature "
                        "(Damiao state 0xB)");
}

TEST(EmulatedBus, CubeMarsErrorCodeFaultsWithItsReason) {
  expectMotorErrorFault("3:2@0.1",
                        "fr3_joint3 (motor 0x03 on can0): the motor reports over-current (AK "
                        "error code 2)");
}

// MIT replies carry no sequence number: once delayed replies flow, each looks fresh. A delay
// shows as the run of misses before the first delayed reply arrives: longer than
// max_consecutive_misses ticks, it trips; within the deadline it is harmless.
TEST(EmulatedBus, DelayWithinTheDeadlineIsHarmless) {
  const CanConfig config = test::testArmConfig();
  FaultInjection faults;
  faults.delay = 0.001;
  auto backend = test::emulatedTestArm(config, faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const RunResult run = runLoop(*backend, law, 200);
  EXPECT_EQ(run.fault_tick, -1) << backend->lastError();
  EXPECT_EQ(backend->can().statistics(0).missing, 0u);
  EXPECT_GT(backend->emulator().records()[0].delayed, 190u);
  backend->stop();
}

TEST(EmulatedBus, DelayBeyondTheMissesTrips) {
  const CanConfig config = test::testArmConfig(0.002, 5);
  FaultInjection faults;
  faults.delay = 0.05;  // 50 ms: 5 ticks of 2 ms deadlines pass first
  faults.after = 0.05;
  auto backend = test::emulatedTestArm(config, faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const RunResult run = runLoop(*backend, law, 200);
  ASSERT_GT(run.fault_tick, 0);
  EXPECT_EQ(run.status, loop::BackendStatus::kSilent);
  // Before any held-back reply could arrive (50 ms of at least 2 ms ticks); a slow machine
  // may let a few replies of the ticks just before 51 arrive late and count as fresh.
  EXPECT_LE(run.fault_tick, 51 + config.options.max_consecutive_misses + 5);
  EXPECT_GT(backend->emulator().records()[0].delayed, 0u);
  expectZeroTorqueAndDisabled(config, stopAndWaitForExits(*backend));
}

TEST(EmulatedBus, CorruptedRepliesAreCaughtOrFault) {
  const CanConfig config = test::testArmConfig(0.02, 5);
  FaultInjection faults;
  faults.corrupt = 0.05;
  faults.seed = 3;
  auto backend = test::emulatedTestArm(config, faults);
  const PdLaw law(test::testArmPlant(), config);
  backend->configure({});
  backend->activate();
  const RunResult run = runLoop(*backend, law, 1000);
  std::uint64_t corrupted = 0, caught = backend->can().unknownFrames();
  for (int j = 0; j < config.motorCount(); ++j) {  // the gripper's motor's replies too
    corrupted += backend->emulator().records()[j].corrupted;
    caught += backend->can().statistics(j).malformed;
  }
  EXPECT_GT(corrupted, 0u);
  // A flipped bit in an id, a status or a high position bit is caught; one in a low bit of
  // a value is not (CAN's own CRC catches those on a real bus).
  std::printf("corrupted %llu replies, caught %llu; %s\n",
              static_cast<unsigned long long>(corrupted), static_cast<unsigned long long>(caught),
              run.fault_tick > 0 ? backend->lastError().c_str() : "no fault");
  EXPECT_TRUE(caught > 0 || run.fault_tick > 0);
  if (run.fault_tick > 0) {  // names the motor, a joint's or the gripper's
    const std::string error = backend->lastError();
    EXPECT_TRUE(error.find("fr3_joint") != std::string::npos ||
                error.find("gripper motor 0x08 on can2") != std::string::npos)
        << error;
  }
  expectZeroTorqueAndDisabled(config, stopAndWaitForExits(*backend));
}

// The emulator speaks the protocol to anyone: set zero, then a position-hold command.
TEST(EmulatedBus, MotorsHonourSetZeroAndTheirOwnPdLaw) {
  const CanConfig config = test::testArmConfig();
  std::vector<CanSocket> host, motors;
  for (const std::string& name : config.interfaces()) {
    auto [h, m] = CanSocket::pair(name);
    host.push_back(std::move(h));
    motors.push_back(std::move(m));
  }
  FaultInjection none;
  MotorEmulator emulator(config, std::move(motors),
                         std::make_unique<test::DampedInertiaPlant>(test::testArmPlant()), none);
  emulator.start({});
  const CanJoint& j2 = config.joints[1];  // fr3_joint2 on can0, at q = -pi/4
  const auto exchange = [&](const FrameData& data) {
    host[0].send(makeFrame(j2.motor_id, data.data(), 8));
    can_frame frame{};
    for (int i = 0; i < 1000; ++i) {
      if (host[0].receive(frame) == ReceiveResult::kFrame) break;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return decodeReply(FrameData{frame.data[0], frame.data[1], frame.data[2], frame.data[3],
                                 frame.data[4], frame.data[5], frame.data[6], frame.data[7]},
                       j2.family, j2.limits);
  };
  // Motor position of a reversed joint at -pi/4: +pi/4.
  EXPECT_NEAR(exchange(encodeSpecial(SpecialFrame::kExitMotorMode)).p, 0.7853981633974483, 4e-4);
  EXPECT_NEAR(exchange(encodeSpecial(SpecialFrame::kSetZero)).p, 0.0, 4e-4);
  const MitReply enabled = exchange(encodeSpecial(SpecialFrame::kEnterMotorMode));
  EXPECT_EQ(enabled.status, kDamiaoEnabled);
  // Its own PD law: kp 20 towards p = 0.1 rad (motor frame, from the new zero). Sent as
  // kp count 163 (19.90) and p count 33029 (0.09976 rad), t_ff count 2047: t = 1.937 Nm.
  exchange(encodeCommand({0.1, 0.0, 20.0, 0.0, 0.0}, j2.limits));
  EXPECT_EQ(emulator.steps(), 0u);  // a step needs a command for every motor (the gripper's too)
  for (int j = 0; j < config.motorCount(); ++j) {
    if (j == 1) continue;
    const CanJoint& joint = config.motor(j);
    const int bus = joint.interface == "can0" ? 0 : joint.interface == "can1" ? 1 : 2;
    const FrameData zero = encodeCommand(MitCommand{}, joint.limits);
    host[bus].send(makeFrame(joint.motor_id, zero.data(), 8));
  }
  for (int i = 0; i < 1000 && emulator.steps() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  EXPECT_EQ(emulator.steps(), 1u);
  const EmulatedMotorRecord record = emulator.records()[1];
  EXPECT_EQ(record.commands, 1u);
  EXPECT_EQ(record.zero, 1u);
  const double kp = 163 * 500.0 / 4095.0;
  const double p = -12.5 + 33029 * 25.0 / 65535.0;
  const double t_ff = -200.0 / 4095.0;  // "0 Nm" feed-forward: count 2047 of a DM10010
  EXPECT_NEAR(record.last_torque, kp * p + t_ff, 1e-9);
  EXPECT_EQ(emulator.records()[0].last_torque, 0.0);  // not in motor mode
  emulator.stop();
}

// configure() tells the Damiao motors to time out on their own; when the host then stops
// talking (a stopped or hung process) they go limp by themselves and say so when it comes
// back. The AK motors have no such setting and hold their last command.
TEST(EmulatedBus, DamiaoMotorsGoLimpByThemselvesWhenTheHostStopsTalking) {
  CanConfig config = test::testArmConfig();
  config.options.command_timeout = 0.05;
  auto backend = test::emulatedTestArm(config);
  backend->configure({});
  std::vector<EmulatedMotorRecord> records = backend->emulator().records();
  for (int j = 0; j < config.motorCount(); ++j) {
    const bool damiao = config.motor(j).family == MotorFamily::kDamiao;
    EXPECT_NEAR(records[j].command_timeout, damiao ? 0.05 : 0.0, 1e-9) << config.motor(j).joint;
  }
  backend->activate();
  const PdLaw law(test::testArmPlant(), config);
  const RunResult talking = runLoop(*backend, law, 200);
  EXPECT_EQ(talking.fault_tick, -1);
  // The host falls silent: wait (bounded) until every Damiao motor has timed out.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    records = backend->emulator().records();
    bool all = true;
    for (int j = 0; j < config.motorCount(); ++j)
      if (config.motor(j).family == MotorFamily::kDamiao) all = all && records[j].timeouts > 0;
    if (all || std::chrono::steady_clock::now() > give_up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  for (int j = 0; j < config.motorCount(); ++j) {
    const bool damiao = config.motor(j).family == MotorFamily::kDamiao;
    EXPECT_EQ(records[j].enabled, !damiao) << config.motor(j).joint;
    EXPECT_EQ(records[j].communication_lost, damiao) << config.motor(j).joint;
  }
  // Back again: the first replies report it, and the bus stops naming the motor.
  const RunResult back = runLoop(*backend, law, 10);
  EXPECT_GT(back.fault_tick, 0);
  EXPECT_EQ(back.status, loop::BackendStatus::kError);
  EXPECT_NE(backend->lastError().find("communication lost"), std::string::npos)
      << backend->lastError();
}

TEST(EmulatedBus, ParsesFaultSpecs) {
  const CanConfig config = test::testArmConfig();
  const MotorErrorInjection e = parseMotorError("fr3_joint7:0xE@1.5", config);
  EXPECT_EQ(e.joint, 6);
  EXPECT_EQ(e.code, 0xE);
  EXPECT_DOUBLE_EQ(e.after, 1.5);
  EXPECT_EQ(parseMotorError("4:7", config).code, 7);
  EXPECT_THROW(parseMotorError("fr3_joint1:0x3", config), CanError);  // not a Damiao fault code
  EXPECT_THROW(parseMotorError("fr3_joint9:0xA", config), CanError);
  EXPECT_THROW(parseMotorError("0xA", config), CanError);
  EXPECT_EQ(parseJointSelector("2", config), 1);
  EXPECT_THROW(parseJointSelector("8", config), CanError);
  // The gripper's motor by name: the motor after the joints'.
  EXPECT_EQ(parseJointSelector("gripper", config), 7);
  const MotorErrorInjection g = parseMotorError("gripper:0xA@0.2", config);
  EXPECT_EQ(g.joint, 7);
  EXPECT_EQ(g.code, 0xA);
  EXPECT_THROW(parseMotorError("gripper:0x2", config), CanError);  // a DM4310: Damiao codes
}

}  // namespace
}  // namespace crisp::can
