#include "crisp/can/can_backend.hpp"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "crisp/can/can_error.hpp"
#include "crisp/can/damiao_registers.hpp"

namespace crisp::can {
namespace {

double monotonicSeconds() noexcept {
  timespec now;
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

timespec toTimespec(double seconds) noexcept {
  seconds = std::max(seconds, 0.0);
  timespec t;
  t.tv_sec = static_cast<time_t>(seconds);
  t.tv_nsec = static_cast<long>((seconds - static_cast<double>(t.tv_sec)) * 1e9);
  return t;
}

bool idByteMatches(const CanJoint& joint, const can_frame& frame) noexcept {
  if (frame.len < 1) return false;
  if (joint.family == MotorFamily::kDamiao)
    return (frame.data[0] & 0x0F) == (joint.motor_id & 0x0F);
  return frame.data[0] == (joint.motor_id & 0xFF);
}

void storeMax(std::atomic<std::uint64_t>& target, std::uint64_t value) noexcept {
  if (value > target.load(std::memory_order_relaxed))
    target.store(value, std::memory_order_relaxed);
}

void increment(std::atomic<std::uint64_t>& counter) noexcept {
  counter.store(counter.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
}

std::string statusCodeText(MotorFamily family, std::uint8_t status) {
  char text[96];
  if (family == MotorFamily::kDamiao) {
    std::snprintf(text, sizeof text, "%s (Damiao state 0x%X)", statusText(family, status), status);
  } else {
    std::snprintf(text, sizeof text, "%s (AK error code %d)", statusText(family, status), status);
  }
  return text;
}

std::vector<CanSocket> openInterfaces(const CanConfig& config) {
  config.validate();  // a bad map is reported before a missing interface
  std::vector<CanSocket> sockets;
  for (const std::string& interface : config.interfaces())
    sockets.push_back(CanSocket::open(interface));
  return sockets;
}

}  // namespace

CanBackend::CanBackend(const CanConfig& config) : CanBackend(config, openInterfaces(config)) {}

CanBackend::CanBackend(const CanConfig& config, std::vector<CanSocket> buses) : config_(config) {
  config_.validate();
  const std::vector<std::string> names = config_.interfaces();
  if (buses.size() != names.size())
    throw CanError("the CAN backend needs " + std::to_string(names.size()) +
                   " bus ends (one per interface), got " + std::to_string(buses.size()));
  for (CanSocket& socket : buses) buses_.push_back(Bus{std::move(socket), {}});
  for (int m = 0; m < motorCount(); ++m) {
    motors_[m].bus = static_cast<int>(
        std::find(names.begin(), names.end(), config_.motor(m).interface) - names.begin());
    buses_[motors_[m].bus].joints.push_back(m);
  }
}

CanBackend::~CanBackend() { stop(); }

// ---------------------------------------------------------------------------------------
// The tick.

int CanBackend::findJoint(int bus, const can_frame& frame, bool& id_byte_ok) const noexcept {
  id_byte_ok = false;
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return -1;
  const std::uint32_t id = frame.can_id & CAN_SFF_MASK;
  int only_candidate = -1;
  int candidates = 0;
  for (const int j : buses_[bus].joints) {
    const CanJoint& joint = config_.motor(j);
    if (joint.reply_id != id) continue;
    if (idByteMatches(joint, frame)) {
      id_byte_ok = true;
      return j;
    }
    only_candidate = j;
    ++candidates;
  }
  return candidates == 1 ? only_candidate : -1;
}

void CanBackend::countMiss(int joint) noexcept {
  Counters& c = counters_[joint];
  const std::uint64_t run = c.consecutive.load(std::memory_order_relaxed) + 1;
  c.consecutive.store(run, std::memory_order_relaxed);
  storeMax(c.max_consecutive, run);
  if (run >= static_cast<std::uint64_t>(config_.options.max_consecutive_misses))
    raiseFault(CanFault::kMissedReplies, joint, 0, 0);
}

void CanBackend::handleFrame(int bus, const can_frame& frame, double now) noexcept {
  bool id_ok = false;
  const int j = findJoint(bus, frame, id_ok);
  if (j < 0) {
    increment(unknown_frames_);
    return;
  }
  Motor& motor = motors_[j];
  Counters& c = counters_[j];
  if (!motor.awaiting) {
    // A reply after its deadline (its tick already counted it missing), or a duplicate.
    if (ticks_.load(std::memory_order_relaxed) > 0) increment(c.late);
    return;
  }
  motor.awaiting = false;
  const CanJoint& joint = config_.motor(j);
  if (!id_ok || frame.len != 8) {
    increment(c.malformed);
    countMiss(j);
    return;
  }
  const MitReply reply = decodeReply(frameData(frame), joint.family, joint.limits);
  c.status.store(reply.status, std::memory_order_relaxed);
  c.temperature.store(reply.temperature, std::memory_order_relaxed);
  c.rotor_temperature.store(reply.rotor_temperature, std::memory_order_relaxed);
  if (isFaultStatus(joint.family, reply.status)) {
    raiseFault(CanFault::kMotorError, j, reply.status, 0);
    return;
  }
  if (joint.family == MotorFamily::kDamiao && reply.status == kDamiaoDisabled) {
    raiseFault(CanFault::kMotorDisabled, j, reply.status, 0);
    return;
  }
  if (config_.options.position_jump_check && motor.has_sample) {
    // A motor cannot outrun its velocity range: a bigger jump is a damaged frame. The time
    // since the last sample is counted in loop periods; the first reply after start() may
    // come after any wall-clock wait.
    const std::uint64_t ticks = ticks_.load(std::memory_order_relaxed) - motor.sample_tick;
    double dt = static_cast<double>(std::max<std::uint64_t>(ticks, 1)) * config_.options.period;
    if (motor.sample_tick == 0) dt = std::max(dt, now - motor.sample_time);
    const double limit = 2.0 * joint.limits.v_max * dt +
                         4.0 * quantum(-joint.limits.p_max, joint.limits.p_max, kPositionBits);
    if (std::abs(reply.p - motor.p) > limit) {
      increment(c.malformed);
      countMiss(j);
      return;
    }
  }
  motor.p = reply.p;
  motor.v = reply.v;
  motor.t = reply.t;
  motor.has_sample = true;
  motor.sample_time = now;
  motor.sample_tick = ticks_.load(std::memory_order_relaxed);
  increment(c.replies);
  c.consecutive.store(0, std::memory_order_relaxed);
}

void CanBackend::drain() noexcept {
  for (int b = 0; b < static_cast<int>(buses_.size()); ++b) {
    can_frame frame;
    for (;;) {
      if (fault() != CanFault::kNone) return;
      const ReceiveResult result = buses_[b].socket.receive(frame);
      if (result == ReceiveResult::kEmpty) break;
      if (result == ReceiveResult::kFrame) {
        handleFrame(b, frame, monotonicSeconds());
      } else if (result == ReceiveResult::kMalformed) {
        increment(unknown_frames_);
      } else {
        const int joint = buses_[b].joints.empty() ? -1 : buses_[b].joints.front();
        raiseFault(CanFault::kBusFailed, joint, 0,
                   result == ReceiveResult::kClosed ? 0 : buses_[b].socket.lastErrno());
        return;
      }
    }
  }
}

bool CanBackend::anyAwaiting() const noexcept {
  for (int j = 0; j < motorCount(); ++j) {
    if (motors_[j].awaiting) return true;
  }
  return false;
}

loop::BackendStatus CanBackend::read(loop::BackendState& state) noexcept {
  if (!running_) return loop::BackendStatus::kDisconnected;
  if (fault() == CanFault::kNone && anyAwaiting()) {
    const double deadline = sent_time_ + config_.options.reply_timeout;
    std::array<pollfd, kMaxMotors> fds{};
    const int n = static_cast<int>(buses_.size());
    for (int b = 0; b < n; ++b) fds[b] = {buses_[b].socket.fd(), POLLIN, 0};
    for (;;) {
      drain();
      if (fault() != CanFault::kNone || !anyAwaiting()) break;
      const double remaining = deadline - monotonicSeconds();
      if (remaining <= 0.0) break;
      const timespec timeout = toTimespec(remaining);
      if (::ppoll(fds.data(), static_cast<nfds_t>(n), &timeout, nullptr) == 0) {
        drain();
        break;
      }
    }
    for (int j = 0; j < motorCount() && fault() == CanFault::kNone; ++j) {
      if (!motors_[j].awaiting) continue;
      motors_[j].awaiting = false;
      increment(counters_[j].missing);
      countMiss(j);
    }
  }
  // After a fault that spared the gripper's motor (also one raised just above): its reply.
  if (gripper_held_.load(std::memory_order_relaxed)) awaitHeldGripper();
  fillState(state);
  return fault() == CanFault::kNone ? loop::BackendStatus::kOk : faultStatus();
}

loop::BackendStatus CanBackend::write(const VectorX& tau) noexcept {
  if (!running_) return loop::BackendStatus::kDisconnected;
  if (fault() != CanFault::kNone) {
    if (gripper_held_.load(std::memory_order_relaxed)) commandHeldGripper();
    return faultStatus();
  }
  // read() was skipped: those replies never made it in time.
  for (int j = 0; j < motorCount() && fault() == CanFault::kNone; ++j) {
    if (!motors_[j].awaiting) continue;
    motors_[j].awaiting = false;
    increment(counters_[j].missing);
    countMiss(j);
  }
  drain();  // leftovers are late replies
  if (fault() != CanFault::kNone) return faultStatus();
  if (tau.size() != dof()) {
    raiseFault(CanFault::kInvalidCommand, -1, 0, 0);
    return faultStatus();
  }
  for (int j = 0; j < dof(); ++j) {
    if (!std::isfinite(tau[j])) {
      raiseFault(CanFault::kInvalidCommand, j, 0, 0);
      return faultStatus();
    }
  }
  if (hasGripper() && !std::isfinite(gripper_force_)) {
    raiseFault(CanFault::kInvalidCommand, dof(), 0, 0);
    return faultStatus();
  }
  for (int j = 0; j < motorCount(); ++j) {
    const CanJoint& joint = config_.motor(j);
    MitCommand command;  // torque mode: kp = kd = 0, the torque as feed-forward
    command.t = j < dof() ? static_cast<double>(joint.direction) * tau[j] / joint.gear_ratio
                          : config_.gripper->motorTorque(gripper_force_);
    const FrameData data = encodeCommand(command, joint.limits);
    const SendResult sent =
        buses_[motors_[j].bus].socket.send(makeFrame(joint.motor_id, data.data(), 8));
    if (sent == SendResult::kFailed) {
      raiseFault(CanFault::kBusFailed, j, 0, buses_[motors_[j].bus].socket.lastErrno());
      return faultStatus();
    }
    if (sent == SendResult::kBusy) increment(counters_[j].send_failures);
    motors_[j].awaiting = true;  // a refused command shows as a missing reply
  }
  sent_time_ = monotonicSeconds();
  ticks_.store(ticks_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  return loop::BackendStatus::kOk;
}

void CanBackend::fillState(loop::BackendState& state) const noexcept {
  const int n = dof();
  state.time = monotonicSeconds() - start_time_;
  state.q.resize(n);
  state.qd.resize(n);
  state.tau_measured.resize(n);
  state.tau_external.resize(0);
  state.has_wrench = false;
  for (int j = 0; j < n; ++j) {
    const CanJoint& joint = config_.motor(j);
    const double sign = static_cast<double>(joint.direction);
    state.q[j] = sign * motors_[j].p / joint.gear_ratio + joint.position_offset;
    state.qd[j] = sign * motors_[j].v / joint.gear_ratio;
    state.tau_measured[j] = sign * motors_[j].t * joint.gear_ratio;
  }
  if (const std::optional<CanGripper>& gripper = config_.gripper) {
    const Motor& motor = motors_[n];
    state.gripper.present = true;
    state.gripper.opening = gripper->opening(motor.p);
    state.gripper.speed = gripper->speed(motor.v);
    state.gripper.force = gripper->force(motor.t);
  } else {
    state.gripper = loop::GripperReading{};
  }
}

// ---------------------------------------------------------------------------------------
// Faults and the safe state.

void CanBackend::enterSafeState(bool keep_gripper) noexcept {
  const int stopped = keep_gripper ? dof() : motorCount();  // the gripper's motor is last
  for (int j = 0; j < stopped; ++j) {
    const FrameData zero = encodeCommand(MitCommand{}, config_.motor(j).limits);
    buses_[motors_[j].bus].socket.send(makeFrame(config_.motor(j).motor_id, zero.data(), 8));
  }
  const FrameData exit = encodeSpecial(SpecialFrame::kExitMotorMode);
  for (int j = 0; j < stopped; ++j)
    buses_[motors_[j].bus].socket.send(makeFrame(config_.motor(j).motor_id, exit.data(), 8));
  motors_enabled_ = keep_gripper;
  unanswered_frames_ += 2 * stopped;
  for (int j = 0; j < stopped; ++j) {
    if (motors_[j].awaiting) ++unanswered_frames_;
    motors_[j].awaiting = false;
  }
  if (!keep_gripper) gripper_held_.store(false, std::memory_order_release);
}

bool CanBackend::faultSparesGripper(CanFault fault, int joint) const noexcept {
  if (!hasGripper() || !running_ || joint == dof()) return false;
  // A bus that failed takes the gripper's motor with it when it is the gripper's (or unknown).
  if (fault == CanFault::kBusFailed) return joint >= 0 && motors_[joint].bus != motors_[dof()].bus;
  return true;
}

void CanBackend::raiseFault(CanFault fault, int joint, std::uint8_t status, int error) noexcept {
  if (fault_.load(std::memory_order_relaxed) != CanFault::kNone) {
    // Already in the safe state: only the spared gripper's motor can fail now.
    if (gripper_held_.load(std::memory_order_relaxed) &&
        (joint == dof() || !faultSparesGripper(fault, joint)))
      releaseGripper(fault, status);
    return;
  }
  fault_joint_ = joint;
  fault_status_ = status;
  fault_errno_ = error;
  fault_tick_ = ticks_.load(std::memory_order_relaxed);
  const bool spare_gripper = faultSparesGripper(fault, joint);
  gripper_spared_ = spare_gripper;
  gripper_held_.store(spare_gripper, std::memory_order_release);
  fault_.store(fault, std::memory_order_release);
  enterSafeState(spare_gripper);
}

void CanBackend::releaseGripper(CanFault fault, std::uint8_t status) noexcept {
  gripper_release_status_ = status;
  gripper_release_.store(fault, std::memory_order_release);
  enterSafeState();  // the arm's motors again (harmless: they are off), and the gripper's
}

// The spared gripper's reply to the last command, awaited as every reply is on a tick.
void CanBackend::awaitHeldGripper() noexcept {
  const int g = dof();
  if (!motors_[g].awaiting) return;
  const double deadline = sent_time_ + config_.options.reply_timeout;
  pollfd fd{buses_[motors_[g].bus].socket.fd(), POLLIN, 0};
  for (;;) {
    drainHeldGripperBus();
    if (!gripper_held_.load(std::memory_order_relaxed) || !motors_[g].awaiting) return;
    const double remaining = deadline - monotonicSeconds();
    if (remaining <= 0.0) break;
    const timespec timeout = toTimespec(remaining);
    if (::ppoll(&fd, 1, &timeout, nullptr) == 0) {
      drainHeldGripperBus();
      break;
    }
  }
  if (!gripper_held_.load(std::memory_order_relaxed) || !motors_[g].awaiting) return;
  motors_[g].awaiting = false;
  increment(counters_[g].missing);
  countMiss(g);  // a run of them releases it (raiseFault)
}

// The gripper's bus after a fault: the gripper's replies are handled as on any tick (an error
// in them, or a damaged one, counts as it does then); any other frame answers the safe
// state's frames, which stop() then need not wait for.
void CanBackend::drainHeldGripperBus() noexcept {
  const int g = dof();
  Bus& bus = buses_[motors_[g].bus];
  can_frame frame;
  while (gripper_held_.load(std::memory_order_relaxed)) {
    const ReceiveResult result = bus.socket.receive(frame);
    if (result == ReceiveResult::kEmpty) return;
    if (result == ReceiveResult::kFrame) {
      bool id_ok = false;
      if (findJoint(motors_[g].bus, frame, id_ok) == g && motors_[g].awaiting) {
        handleFrame(motors_[g].bus, frame, monotonicSeconds());
        continue;
      }
    } else if (result != ReceiveResult::kMalformed) {
      releaseGripper(CanFault::kBusFailed, 0);
      return;
    }
    if (unanswered_frames_ > 0) --unanswered_frames_;
  }
}

void CanBackend::commandHeldGripper() noexcept {
  const int g = dof();
  drainHeldGripperBus();
  if (gripper_held_.load(std::memory_order_relaxed) && motors_[g].awaiting) {  // read() skipped
    motors_[g].awaiting = false;
    increment(counters_[g].missing);
    countMiss(g);
  }
  if (!gripper_held_.load(std::memory_order_relaxed)) return;
  if (!std::isfinite(gripper_force_)) {
    releaseGripper(CanFault::kInvalidCommand, 0);
    return;
  }
  const CanJoint& motor = config_.motor(g);
  MitCommand command;
  command.t = config_.gripper->motorTorque(gripper_force_);
  const FrameData data = encodeCommand(command, motor.limits);
  const SendResult sent =
      buses_[motors_[g].bus].socket.send(makeFrame(motor.motor_id, data.data(), 8));
  if (sent == SendResult::kFailed) {
    releaseGripper(CanFault::kBusFailed, 0);
    return;
  }
  if (sent == SendResult::kBusy) increment(counters_[g].send_failures);
  motors_[g].awaiting = true;
  sent_time_ = monotonicSeconds();
}

loop::BackendStatus CanBackend::faultStatus() const noexcept {
  switch (fault()) {
    case CanFault::kNone:
      return loop::BackendStatus::kOk;
    case CanFault::kMissedReplies:  // final: the motors are already off
      return loop::BackendStatus::kSilent;
    case CanFault::kBusFailed:
      return loop::BackendStatus::kDisconnected;
    default:
      return loop::BackendStatus::kError;
  }
}

// What happened to the gripper's motor after an arm fault spared it.
std::string CanBackend::grippersSafeState() const {
  const CanFault released = gripper_release_.load(std::memory_order_acquire);
  const std::string gripper = describeMotor(config_.motor(dof()));
  const std::string kept =
      "; the arm's motors were commanded zero torque and left motor mode; the gripper's motor (" +
      gripper + ") kept its safe state (gripper: safe_state)";
  switch (released) {
    case CanFault::kNone:
      return kept;
    case CanFault::kMissedReplies:
      return kept + ", then missed its replies and was stopped too";
    case CanFault::kMotorError:
      return kept + ", then reported " +
             statusCodeText(config_.motor(dof()).family, gripper_release_status_) +
             " and was stopped too";
    case CanFault::kMotorDisabled:
      return kept + ", then reported it is disabled and was stopped too";
    case CanFault::kInvalidCommand:
      return kept + ", then got a force that is not finite and was stopped too";
    case CanFault::kBusFailed:
      return kept + ", then its bus failed";
  }
  return kept;
}

std::string CanBackend::lastError() const {
  const CanFault kind = fault();
  const std::string safe = kind != CanFault::kNone && gripper_spared_
                               ? grippersSafeState()
                               : "; all motors were commanded zero torque and left motor mode";
  const bool has_joint = fault_joint_ >= 0 && fault_joint_ < motorCount();
  const std::string motor = has_joint ? describeMotor(config_.motor(fault_joint_)) : "";
  char tick[64];
  std::snprintf(tick, sizeof tick, " (tick %llu)", static_cast<unsigned long long>(fault_tick_));
  switch (kind) {
    case CanFault::kNone:
      return running_ ? std::string() : std::string("the CAN backend is not running");
    case CanFault::kMissedReplies: {
      const MotorStatistics s = statistics(fault_joint_);
      return motor + ": no usable reply for " + std::to_string(s.consecutive_misses) +
             " ticks in a row" + tick + " (missing " + std::to_string(s.missing) + ", late " +
             std::to_string(s.late) + ", malformed " + std::to_string(s.malformed) + " of " +
             std::to_string(ticks()) + " ticks)" + safe;
    }
    case CanFault::kMotorError:
      return motor + ": the motor reports " +
             statusCodeText(config_.motor(fault_joint_).family, fault_status_) + tick + safe;
    case CanFault::kMotorDisabled:
      return motor + ": the motor reports it is disabled (Damiao state 0x0) while running" + tick +
             "; did it lose power or time out?" + safe;
    case CanFault::kInvalidCommand:
      return (!has_joint ? std::string("the torque vector does not have one entry per joint")
              : config_.motor(fault_joint_).gripper
                  ? "the gripper's force command (" + motor + ") is not finite"
                  : "the torque command for " + config_.motor(fault_joint_).joint +
                        " is not finite") +
             tick + safe;
    case CanFault::kBusFailed: {
      const std::string bus = has_joint ? config_.motor(fault_joint_).interface : "a bus";
      return "the CAN interface " + bus + " failed: " +
             (fault_errno_ != 0 ? std::string(std::strerror(fault_errno_))
                                : std::string("the other end closed")) +
             tick + safe;
    }
  }
  return "unknown CAN fault";
}

MotorStatistics CanBackend::statistics(int joint) const {
  MotorStatistics s;
  if (joint < 0 || joint >= motorCount()) return s;
  const Counters& c = counters_[joint];
  s.replies = c.replies.load(std::memory_order_relaxed);
  s.missing = c.missing.load(std::memory_order_relaxed);
  s.late = c.late.load(std::memory_order_relaxed);
  s.malformed = c.malformed.load(std::memory_order_relaxed);
  s.send_failures = c.send_failures.load(std::memory_order_relaxed);
  s.consecutive_misses = c.consecutive.load(std::memory_order_relaxed);
  s.max_consecutive_misses = c.max_consecutive.load(std::memory_order_relaxed);
  s.status = c.status.load(std::memory_order_relaxed);
  s.temperature = c.temperature.load(std::memory_order_relaxed);
  s.rotor_temperature = c.rotor_temperature.load(std::memory_order_relaxed);
  return s;
}

std::string CanBackend::statisticsReport() const {
  std::string text;
  for (int j = 0; j < motorCount(); ++j) {
    const MotorStatistics s = statistics(j);
    const CanJoint& joint = config_.motor(j);
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s: %llu replies, %llu missing, %llu late, %llu malformed, %llu send failures, "
                  "longest miss run %llu, status %s, %d C",
                  describeMotor(joint).c_str(), static_cast<unsigned long long>(s.replies),
                  static_cast<unsigned long long>(s.missing),
                  static_cast<unsigned long long>(s.late),
                  static_cast<unsigned long long>(s.malformed),
                  static_cast<unsigned long long>(s.send_failures),
                  static_cast<unsigned long long>(s.max_consecutive_misses),
                  statusText(joint.family, s.status), s.temperature);
    text += line;
    if (joint.family == MotorFamily::kDamiao)
      text += " (rotor " + std::to_string(s.rotor_temperature) + " C)";
    text += "\n";
  }
  if (unknownFrames() > 0) text += std::to_string(unknownFrames()) + " frames from unknown ids\n";
  return text;
}

// ---------------------------------------------------------------------------------------
// Start-up and shutdown (outside the tick).

template <typename Accept>
void CanBackend::exchange(SpecialFrame special, std::vector<bool>& pending,
                          std::vector<MitReply>& replies, Accept accept) {
  const FrameData data = encodeSpecial(special);
  std::vector<pollfd> fds;
  for (const Bus& bus : buses_) fds.push_back({bus.socket.fd(), POLLIN, 0});
  for (int attempt = 0; attempt < config_.options.startup_attempts; ++attempt) {
    if (std::none_of(pending.begin(), pending.end(), [](bool p) { return p; })) return;
    for (int j = 0; j < motorCount(); ++j) {
      if (!pending[j]) continue;
      const SendResult sent =
          buses_[motors_[j].bus].socket.send(makeFrame(config_.motor(j).motor_id, data.data(), 8));
      if (sent == SendResult::kFailed)
        throw CanError("cannot send on " + config_.motor(j).interface + ": " +
                       std::strerror(buses_[motors_[j].bus].socket.lastErrno()));
    }
    const double deadline = monotonicSeconds() + config_.options.startup_timeout;
    while (std::any_of(pending.begin(), pending.end(), [](bool p) { return p; })) {
      const double remaining = deadline - monotonicSeconds();
      if (remaining <= 0.0) break;
      const timespec timeout = toTimespec(remaining);
      if (::ppoll(fds.data(), fds.size(), &timeout, nullptr) <= 0) continue;
      for (int b = 0; b < static_cast<int>(buses_.size()); ++b) {
        can_frame frame;
        for (;;) {
          const ReceiveResult result = buses_[b].socket.receive(frame);
          if (result == ReceiveResult::kEmpty) break;
          if (result == ReceiveResult::kClosed || result == ReceiveResult::kFailed)
            throw CanError("the CAN interface " + buses_[b].socket.name() +
                           " failed during start-up");
          if (result != ReceiveResult::kFrame) continue;
          bool id_ok = false;
          const int j = findJoint(b, frame, id_ok);
          if (j < 0 || !id_ok || frame.len != 8 || !pending[j]) continue;
          const CanJoint& joint = config_.motor(j);
          const MitReply reply = decodeReply(frameData(frame), joint.family, joint.limits);
          if (!accept(j, reply)) continue;
          replies[j] = reply;
          pending[j] = false;
        }
      }
    }
  }
}

std::string CanBackend::listMotors(const std::vector<bool>& which) const {
  std::string list;
  for (int j = 0; j < motorCount(); ++j) {
    if (!which[j]) continue;
    const CanJoint& joint = config_.motor(j);
    list += (list.empty() ? "" : ", ") + joint.joint + " (" + joint.model + ", motor id " +
            hexId(joint.motor_id) + " on " + joint.interface + ", replies expected on id " +
            hexId(joint.reply_id) + ")";
  }
  return list;
}

// Configure: every motor answers and reports no error, while still disabled.
void CanBackend::configure(const loop::BackendState& /*initial: the motors say where they are*/) {
  if (running_) throw CanError("the CAN backend is already running");
  configured_ = false;
  gripper_force_ = 0.0;
  for (int j = 0; j < motorCount(); ++j) {
    const int bus = motors_[j].bus;
    motors_[j] = Motor{};
    motors_[j].bus = bus;
    Counters& c = counters_[j];
    for (auto* counter : {&c.replies, &c.missing, &c.late, &c.malformed, &c.send_failures,
                          &c.consecutive, &c.max_consecutive})
      counter->store(0);
  }
  unknown_frames_.store(0);
  ticks_.store(0);
  unanswered_frames_ = 0;
  fault_.store(CanFault::kNone);
  fault_joint_ = -1;
  gripper_spared_ = false;
  gripper_held_.store(false);
  gripper_release_.store(CanFault::kNone);
  for (Bus& bus : buses_) {  // whatever was on the bus before us
    can_frame stale;
    ReceiveResult result;
    do {
      result = bus.socket.receive(stale);
    } while (result == ReceiveResult::kFrame || result == ReceiveResult::kMalformed);
  }
  const int n = motorCount();
  const std::string attempts =
      std::to_string(config_.options.startup_attempts) + " attempts of " +
      std::to_string(static_cast<int>(config_.options.startup_timeout * 1e3)) + " ms";
  const auto accept_any = [](int, const MitReply&) { return true; };

  // 1. Every motor answers. A disable frame is the probe: harmless, and every motor replies.
  std::vector<bool> pending(n, true);
  std::vector<MitReply> replies(n);
  exchange(SpecialFrame::kExitMotorMode, pending, replies, accept_any);
  if (std::any_of(pending.begin(), pending.end(), [](bool p) { return p; })) {
    throw CanError("no reply from " + listMotors(pending) + " after " + attempts +
                   ": check the motor's power and wiring, the bus bitrate (1 Mbit/s), and its "
                   "motor_id/reply_id in " +
                   config_.source);
  }
  std::vector<bool> faulty(n, false);
  for (int j = 0; j < n; ++j) faulty[j] = isFaultStatus(config_.motor(j).family, replies[j].status);
  if (config_.options.clear_errors) {
    std::vector<bool> clear(n, false);
    for (int j = 0; j < n; ++j)
      clear[j] = faulty[j] && config_.motor(j).family == MotorFamily::kDamiao;
    exchange(SpecialFrame::kClearError, clear, replies, accept_any);
    for (int j = 0; j < n; ++j)
      faulty[j] = isFaultStatus(config_.motor(j).family, replies[j].status);
  }
  for (int j = 0; j < n; ++j) {
    if (!faulty[j]) continue;
    throw CanError(describeMotor(config_.motor(j)) + " reports " +
                   statusCodeText(config_.motor(j).family, replies[j].status) +
                   " before start-up; fix the cause, then power-cycle it" +
                   (config_.motor(j).family == MotorFamily::kDamiao
                        ? " or clear it (can: clear_errors: true)"
                        : ""));
  }

  writeCommandTimeouts();
  configured_ = true;
}

void CanBackend::writeCommandTimeouts() {
  const std::uint32_t counts = damiaoTimeoutCounts(config_.options.command_timeout);
  if (counts == 0) return;
  const int n = motorCount();
  std::vector<bool> pending(n, false);
  for (int j = 0; j < n; ++j) pending[j] = config_.motor(j).family == MotorFamily::kDamiao;
  std::vector<pollfd> fds;
  for (const Bus& bus : buses_) fds.push_back({bus.socket.fd(), POLLIN, 0});
  const auto any = [&] {
    return std::any_of(pending.begin(), pending.end(), [](bool p) { return p; });
  };
  for (int attempt = 0; attempt < config_.options.startup_attempts && any(); ++attempt) {
    for (int j = 0; j < n; ++j) {
      if (!pending[j]) continue;
      const FrameData data =
          encodeDamiaoRegisterWrite({config_.motor(j).motor_id, kDamiaoTimeoutRegister, counts});
      if (buses_[motors_[j].bus].socket.send(makeFrame(kDamiaoRegisterCanId, data.data(), 8)) ==
          SendResult::kFailed)
        throw CanError("cannot send on " + config_.motor(j).interface + ": " +
                       std::strerror(buses_[motors_[j].bus].socket.lastErrno()));
    }
    const double deadline = monotonicSeconds() + config_.options.startup_timeout;
    while (any()) {
      const double remaining = deadline - monotonicSeconds();
      if (remaining <= 0.0) break;
      const timespec timeout = toTimespec(remaining);
      if (::ppoll(fds.data(), fds.size(), &timeout, nullptr) <= 0) continue;
      for (int b = 0; b < static_cast<int>(buses_.size()); ++b) {
        can_frame frame;
        ReceiveResult result;
        while ((result = buses_[b].socket.receive(frame)) != ReceiveResult::kEmpty) {
          if (result == ReceiveResult::kClosed || result == ReceiveResult::kFailed)
            throw CanError("the CAN interface " + buses_[b].socket.name() +
                           " failed during start-up");
          if (result != ReceiveResult::kFrame || frame.len != 8) continue;
          bool id_ok = false;
          const int j = findJoint(b, frame, id_ok);
          if (j < 0 || !id_ok || !pending[j]) continue;
          const std::optional<DamiaoRegisterWrite> echo =
              decodeDamiaoRegisterWrite(frameData(frame));
          if (echo && echo->motor_id == config_.motor(j).motor_id &&
              echo->reg == kDamiaoTimeoutRegister && echo->value == counts)
            pending[j] = false;
        }
      }
    }
  }
  if (any())
    throw CanError("no confirmation of the command timeout (Damiao register TIMEOUT = " +
                   std::to_string(counts) + ") from " + listMotors(pending) +
                   "; set can: command_timeout: 0 in " + config_.source +
                   " to keep the motors' own setting");
}

// Activate: 2. enable; 3. verify: a Damiao motor must report "enabled", an AK motor answer.
void CanBackend::activate() {
  if (running_) throw CanError("the CAN backend is already running");
  if (!configured_) throw CanError("the CAN backend must be configured before it is activated");
  configured_ = false;  // a new run configures again
  const int n = motorCount();
  const std::string attempts =
      std::to_string(config_.options.startup_attempts) + " attempts of " +
      std::to_string(static_cast<int>(config_.options.startup_timeout * 1e3)) + " ms";
  motors_enabled_ = true;
  std::vector<bool> pending(n, true);
  std::vector<MitReply> replies(n);
  exchange(SpecialFrame::kEnterMotorMode, pending, replies, [this](int j, const MitReply& reply) {
    return config_.motor(j).family != MotorFamily::kDamiao || reply.status != kDamiaoDisabled;
  });
  std::string problem;
  if (std::any_of(pending.begin(), pending.end(), [](bool p) { return p; })) {
    problem = "no confirmation of motor mode from " + listMotors(pending) + " after " + attempts;
  }
  for (int j = 0; j < n && problem.empty(); ++j) {
    if (isFaultStatus(config_.motor(j).family, replies[j].status))
      problem = describeMotor(config_.motor(j)) + " reports " +
                statusCodeText(config_.motor(j).family, replies[j].status) + " when enabled";
  }
  if (!problem.empty()) {
    enterSafeState();
    throw CanError(problem + "; all motors were disabled again");
  }
  const double now = monotonicSeconds();
  for (int j = 0; j < n; ++j) {
    motors_[j].p = replies[j].p;
    motors_[j].v = replies[j].v;
    motors_[j].t = replies[j].t;
    motors_[j].has_sample = true;
    motors_[j].sample_time = now;
    counters_[j].status.store(replies[j].status);
    counters_[j].temperature.store(replies[j].temperature);
    counters_[j].rotor_temperature.store(replies[j].rotor_temperature);
  }
  start_time_ = now;
  sent_time_ = now;
  running_ = true;
}

void CanBackend::stop() noexcept {
  if (!running_) return;
  // Replies to the last tick's commands, and after a fault to its safe-state frames, may
  // still be on their way; they come before the answers to the zero-torque and exit frames
  // sent now, so they count towards the wait too.
  enterSafeState();
  const int expected = unanswered_frames_;
  // Let the frames leave and the motors answer before the caller closes the sockets.
  const double deadline = monotonicSeconds() + config_.options.startup_timeout;
  std::array<pollfd, kMaxMotors> fds{};
  const int n = static_cast<int>(buses_.size());
  for (int b = 0; b < n; ++b) fds[b] = {buses_[b].socket.fd(), POLLIN, 0};
  int answers = 0;
  while (answers < expected) {
    const double remaining = deadline - monotonicSeconds();
    if (remaining <= 0.0) break;
    const timespec timeout = toTimespec(remaining);
    if (::ppoll(fds.data(), static_cast<nfds_t>(n), &timeout, nullptr) <= 0) break;
    for (int b = 0; b < n; ++b) {
      can_frame frame;
      ReceiveResult result;
      while ((result = buses_[b].socket.receive(frame)) == ReceiveResult::kFrame ||
             result == ReceiveResult::kMalformed)
        ++answers;
      if (result != ReceiveResult::kEmpty) fds[b].fd = -1;  // closed: ignore from now on
    }
  }
  running_ = false;
}

std::unique_ptr<CanBackend> makeCanBackend(const CanConfig& config) {
  return std::make_unique<CanBackend>(config);
}

}  // namespace crisp::can
