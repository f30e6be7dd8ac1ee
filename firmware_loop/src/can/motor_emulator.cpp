#include "crisp/can/motor_emulator.hpp"

#include <poll.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "crisp/can/can_error.hpp"
#include "crisp/can/damiao_registers.hpp"

namespace crisp::can {
namespace {

constexpr int kMosTemperature = 31;  // deg C, what the emulated motors report
constexpr int kRotorTemperature = 29;

}  // namespace

// ---------------------------------------------------------------------------------------

BackendPlant::BackendPlant(std::unique_ptr<loop::Backend> backend) : backend_(std::move(backend)) {
  if (!backend_) throw CanError("BackendPlant needs a backend");
}

void BackendPlant::configure(const loop::BackendState& initial) {
  backend_->configure(initial);
  backend_->activate();
  if (backend_->read(state_) != loop::BackendStatus::kOk)
    throw CanError("the emulated bus's plant (" + backend_->name() +
                   ") did not give its initial state: " + backend_->lastError());
}

void BackendPlant::state(VectorX& q, VectorX& qd) {
  q = state_.q;
  qd = state_.qd;
}

void BackendPlant::step(const VectorX& tau) {
  backend_->write(tau);
  backend_->read(state_);
}

void BackendPlant::gripperState(double& opening, double& speed) {
  opening = state_.gripper.opening;
  speed = state_.gripper.speed;
}

void EmulatedFingers::step(double closing_force, double dt) {
  constexpr int kSubsteps = 10;
  const double h = dt / kSubsteps;
  for (int i = 0; i < kSubsteps; ++i) {
    speed += h * (-closing_force - damping * speed) / mass;
    opening += h * speed;
    if (opening < opening_min) opening = opening_min, speed = std::max(speed, 0.0);
    if (opening > opening_max) opening = opening_max, speed = std::min(speed, 0.0);
  }
}

// ---------------------------------------------------------------------------------------

bool FaultInjection::any() const {
  return drop > 0.0 || delay > 0.0 || corrupt > 0.0 || silence_after >= 0.0 || error.joint >= 0 ||
         !absent.empty();
}

int parseJointSelector(const std::string& text, const CanConfig& config) {
  for (int j = 0; j < config.dof(); ++j) {
    if (config.joints[j].joint == text) return j;
  }
  if (config.gripper && text == "gripper") return config.dof();
  std::size_t used = 0;
  int index = 0;
  try {
    index = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == text.size() && used > 0 && index >= 1 && index <= config.dof()) return index - 1;
  std::string names;
  for (const CanJoint& joint : config.joints) names += (names.empty() ? "" : ", ") + joint.joint;
  throw CanError("'" + text + "' is not a joint: give a name (" + names + ") or an index 1.." +
                 std::to_string(config.dof()) +
                 (config.gripper ? std::string(", or gripper for the gripper's motor") : ""));
}

MotorErrorInjection parseMotorError(const std::string& spec, const CanConfig& config) {
  const std::string usage = "'" + spec + "': expected JOINT:CODE or JOINT:CODE@SECONDS";
  const std::size_t colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0) throw CanError(usage);
  MotorErrorInjection error;
  error.joint = parseJointSelector(spec.substr(0, colon), config);
  std::string code = spec.substr(colon + 1);
  const std::size_t at = code.find('@');
  if (at != std::string::npos) {
    try {
      std::size_t used = 0;
      error.after = std::stod(code.substr(at + 1), &used);
      if (used != code.size() - at - 1 || !(error.after >= 0.0)) throw CanError(usage);
    } catch (const std::exception&) {
      throw CanError(usage + " (SECONDS a number >= 0)");
    }
    code = code.substr(0, at);
  }
  unsigned long value = 0;
  try {
    std::size_t used = 0;
    value = std::stoul(code, &used, 0);
    if (used != code.size()) throw CanError(usage);
  } catch (const std::exception&) {
    throw CanError(usage + " (CODE a number such as 0xA or 2)");
  }
  const CanJoint& joint = config.motor(error.joint);
  if (joint.family == MotorFamily::kDamiao ? (value < 0x8 || value > 0xF)
                                           : (value < 1 || value > 255))
    throw CanError(usage + ": " + joint.joint + " is a " + familyName(joint.family) +
                   " motor, whose error codes are " +
                   (joint.family == MotorFamily::kDamiao ? "0x8..0xE" : "1..255 (1..7 defined)"));
  error.code = static_cast<std::uint8_t>(value);
  return error;
}

// ---------------------------------------------------------------------------------------

MotorEmulator::MotorEmulator(const CanConfig& config, std::vector<CanSocket> motor_ends,
                             std::unique_ptr<EmulatedPlant> plant, const FaultInjection& faults)
    : config_(config),
      ends_(std::move(motor_ends)),
      plant_(std::move(plant)),
      faults_(faults),
      rng_(faults.seed),
      gripper_rng_(faults.seed + 0x9E3779B9u) {
  config_.validate();
  const int n = config_.motorCount();
  if (ends_.size() != config_.interfaces().size())
    throw CanError("the motor emulator needs one bus end per interface");
  if (!plant_) throw CanError("the motor emulator needs a plant");
  plant_gripper_ = config_.gripper.has_value() && plant_->hasGripper();
  const std::vector<std::string> interfaces = config_.interfaces();
  for (int m = 0; m < n; ++m) {
    bus_of_.push_back(static_cast<int>(
        std::find(interfaces.begin(), interfaces.end(), config_.motor(m).interface) -
        interfaces.begin()));
  }
  absent_.assign(n, false);
  for (const int j : faults_.absent) {
    if (j < 0 || j >= n) throw CanError("absent motor index out of range");
    absent_[j] = true;
  }
  records_.resize(n);
  active_.resize(n);
  commanded_.assign(n, false);
  zero_offset_.assign(n, 0.0);
  torque_.assign(n, 0.0);
  last_frame_.assign(n, 0.0);
  q_ = VectorX::Zero(config_.dof());
  qd_ = VectorX::Zero(config_.dof());
  tau_ = VectorX::Zero(config_.dof());
  pending_.reserve(256);
}

MotorEmulator::~MotorEmulator() { stop(); }

double MotorEmulator::wallTime() const {
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  return std::chrono::duration<double>(now).count() - start_wall_;
}

void MotorEmulator::start(const loop::BackendState& initial) {
  if (thread_.joinable()) throw CanError("the motor emulator is already running");
  plant_->configure(initial);
  plant_->state(q_, qd_);
  if (q_.size() != config_.dof() || qd_.size() != config_.dof())
    throw CanError("the emulated bus's plant has " + std::to_string(q_.size()) +
                   " joints; the CAN joint map has " + std::to_string(config_.dof()));
  if (const std::optional<CanGripper>& gripper = config_.gripper) {
    if (plant_gripper_) {
      plant_->gripperState(opening_, speed_);
    } else {
      // Fingers of its own, where the run starts them (else open).
      fingers_.opening_min = gripper->opening_min;
      fingers_.opening_max = gripper->opening_max;
      fingers_.opening =
          initial.gripper.present
              ? std::clamp(initial.gripper.opening, gripper->opening_min, gripper->opening_max)
              : gripper->opening_max;
      fingers_.speed = 0.0;
      opening_ = fingers_.opening;
      speed_ = 0.0;
    }
    gripper_force_ = 0.0;
  }
  if (faults_.error.joint >= config_.motorCount())
    throw CanError("the injected motor error names a motor index out of range");
  if (faults_.error.joint >= 0 && faults_.error.after <= 0.0)
    records_[faults_.error.joint].error_active = true;
  start_wall_ = 0.0;
  start_wall_ = wallTime();
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void MotorEmulator::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::vector<EmulatedMotorRecord> MotorEmulator::records() const {
  std::lock_guard lock(mutex_);
  return records_;
}

std::vector<RecordedFrame> MotorEmulator::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

void MotorEmulator::recordFrames(std::size_t capacity) {
  std::lock_guard lock(mutex_);
  frames_.clear();
  frames_.shrink_to_fit();
  frames_.reserve(capacity);  // here, not in the emulator's thread
  record_capacity_ = capacity;
}

void MotorEmulator::plantState(VectorX& q, VectorX& qd) const {
  std::lock_guard lock(mutex_);
  q = q_;
  qd = qd_;
}

void MotorEmulator::gripperState(double& opening, double& speed, double& force) const {
  std::lock_guard lock(mutex_);
  opening = opening_;
  speed = speed_;
  force = gripper_force_;
}

std::string MotorEmulator::gripperPlant() const {
  if (!config_.gripper) return {};
  return plant_gripper_ ? "the plant's gripper" : "analytic fingers";
}

void MotorEmulator::motorState(int m, double& p, double& v) const {
  if (m < config_.dof()) {
    const CanJoint& joint = config_.joints[m];
    const double scale = joint.direction * joint.gear_ratio;
    p = scale * (q_[m] - joint.position_offset);
    v = scale * qd_[m];
  } else {
    p = config_.gripper->motorPosition(opening_);
    v = config_.gripper->motorVelocity(speed_);
  }
}

bool MotorEmulator::affected(int joint) const {
  return faults_.joint < 0 || faults_.joint == joint;
}

bool MotorEmulator::silent(int joint) const {
  return faults_.silence_after >= 0.0 && affected(joint) && time() >= faults_.silence_after;
}

void MotorEmulator::run() {
  std::vector<pollfd> fds;
  for (const CanSocket& end : ends_) fds.push_back({end.fd(), POLLIN, 0});
  for (;;) {
    // Every frame the host sent before stop() is in the sockets already: one last pass after
    // the request answers it, as motors on a real bus would (the host's exit frames above all).
    const bool stopping = stop_.load();
    double timeout = stopping ? 0.0 : 0.002;  // wakes up to see stop_
    {
      std::lock_guard lock(mutex_);
      for (const PendingReply& reply : pending_)
        timeout = std::min(timeout, reply.release - wallTime());
    }
    timeout = std::max(timeout, 0.0);
    timespec wait;
    wait.tv_sec = 0;
    wait.tv_nsec = static_cast<long>(timeout * 1e9);
    ::ppoll(fds.data(), fds.size(), &wait, nullptr);
    for (int b = 0; b < static_cast<int>(ends_.size()); ++b) {
      can_frame frame;
      for (;;) {
        const ReceiveResult result = ends_[b].receive(frame);
        if (result == ReceiveResult::kFrame) {
          handle(b, frame, wallTime());
        } else if (result == ReceiveResult::kMalformed) {
          continue;  // a motor ignores what it cannot parse
        } else {
          if (result != ReceiveResult::kEmpty) fds[b].fd = -1;  // the host closed its end
          break;
        }
      }
    }
    std::lock_guard lock(mutex_);
    const double now = wallTime();
    checkCommandTimeouts(now);
    for (std::size_t i = 0; i < pending_.size();) {
      if (pending_[i].release <= now) {
        send(pending_[i].bus, pending_[i].frame, now);
        pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
    if (stopping) return;
  }
}

void MotorEmulator::send(int bus, const can_frame& frame, double now) {
  ends_[bus].send(frame);  // a full buffer loses the frame, as a busy bus would
  record(now, bus, false, frame);
}

void MotorEmulator::record(double now, int bus, bool to_motors, const can_frame& frame) {
  // Within the capacity reserved by recordFrames(): never a reallocation in this thread, which
  // would hold the bus up for as long as the copy takes.
  if (frames_.size() < record_capacity_) frames_.push_back({now, bus, to_motors, frame});
}

void MotorEmulator::handle(int bus, const can_frame& frame, double now) {
  std::lock_guard lock(mutex_);
  record(now, bus, true, frame);
  if ((frame.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0 || frame.len != 8) return;
  const std::uint32_t id = frame.can_id & CAN_SFF_MASK;
  if (id == kDamiaoRegisterCanId) {
    handleRegisterWrite(bus, frameData(frame), now);
    return;
  }
  int j = -1;
  for (int k = 0; k < config_.motorCount(); ++k) {
    if (!absent_[k] && bus_of_[k] == bus && config_.motor(k).motor_id == id) j = k;
  }
  if (j < 0) return;
  EmulatedMotorRecord& record = records_[j];
  last_frame_[j] = now;
  const FrameData data = frameData(frame);
  if (const std::optional<SpecialFrame> special = decodeSpecial(data)) {
    const CanJoint& joint = config_.motor(j);
    switch (*special) {
      case SpecialFrame::kEnterMotorMode:
        ++record.enter;
        if (!record.error_active && !record.communication_lost) record.enabled = true;
        break;
      case SpecialFrame::kExitMotorMode:
        ++record.exit;
        record.enabled = false;
        record.last_command_before_exit_valid = record.commands > 0;
        record.last_command_before_exit = record.last_command;
        active_[j] = MitCommand{};
        break;
      case SpecialFrame::kSetZero:
        ++record.zero;
        {  // The raw encoder position becomes the new zero.
          double v = 0.0;
          motorState(j, zero_offset_[j], v);
        }
        break;
      case SpecialFrame::kClearError:
        ++record.clear;
        if (joint.family == MotorFamily::kDamiao) {
          record.error_active = false;
          record.communication_lost = false;
        }
        break;
    }
    reply(j, false, now);
    return;
  }
  const MitCommand command = decodeCommand(data, config_.motor(j).limits);
  ++record.commands;
  record.last_command = command;
  active_[j] = command;
  commanded_[j] = true;
  reply(j, true, now);
  // One step per tick: once every motor has its command, except those their host took out of
  // motor mode after running them (an arm fault's stop: the host then commands only the
  // gripper's motor, and the world goes on moving with it).
  for (int k = 0; k < config_.motorCount(); ++k) {
    if (absent_[k] || commanded_[k]) continue;
    const bool stopped_by_host = !records_[k].enabled && records_[k].last_command_before_exit_valid;
    if (!stopped_by_host) return;
  }
  stepPlant();
  std::fill(commanded_.begin(), commanded_.end(), false);
}

void MotorEmulator::handleRegisterWrite(int bus, const FrameData& data, double now) {
  const std::optional<DamiaoRegisterWrite> write = decodeDamiaoRegisterWrite(data);
  if (!write) return;
  for (int j = 0; j < config_.motorCount(); ++j) {
    const CanJoint& joint = config_.motor(j);
    if (absent_[j] || bus_of_[j] != bus || joint.motor_id != write->motor_id ||
        joint.family != MotorFamily::kDamiao)
      continue;
    last_frame_[j] = now;
    if (write->reg == kDamiaoTimeoutRegister)
      records_[j].command_timeout = damiaoTimeoutSeconds(write->value);
    if (silent(j)) return;
    send(bus, makeFrame(joint.reply_id, data.data(), 8), now);  // the echo confirms it
    return;
  }
}

void MotorEmulator::checkCommandTimeouts(double now) {
  for (int j = 0; j < config_.motorCount(); ++j) {
    EmulatedMotorRecord& record = records_[j];
    if (!record.enabled || !(record.command_timeout > 0.0) ||
        now - last_frame_[j] <= record.command_timeout)
      continue;
    record.enabled = false;
    record.communication_lost = true;
    ++record.timeouts;
    active_[j] = MitCommand{};
    torque_[j] = 0.0;
  }
}

void MotorEmulator::reply(int j, bool to_command, double now) {
  if (silent(j)) return;
  const CanJoint& joint = config_.motor(j);
  EmulatedMotorRecord& record = records_[j];
  MitReply state;
  state.id = static_cast<std::uint8_t>(
      joint.family == MotorFamily::kDamiao ? joint.motor_id & 0x0F : joint.motor_id & 0xFF);
  motorState(j, state.p, state.v);
  state.p -= zero_offset_[j];
  state.t = torque_[j];
  if (joint.family == MotorFamily::kDamiao) {
    state.status = record.error_active         ? faults_.error.code
                   : record.communication_lost ? kDamiaoCommunicationLost
                   : record.enabled            ? kDamiaoEnabled
                                               : kDamiaoDisabled;
    state.rotor_temperature = kRotorTemperature;
  } else {
    state.status = record.error_active ? faults_.error.code : 0;
  }
  state.temperature = kMosTemperature;
  const FrameData data = encodeReply(state, joint.family, joint.limits);
  can_frame frame = makeFrame(joint.reply_id, data.data(), 8);
  const int bus = bus_of_[j];
  if (to_command && affected(j) && time() >= faults_.after) {
    std::mt19937& rng = j < config_.dof() ? rng_ : gripper_rng_;
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (faults_.drop > 0.0 && uniform(rng) < faults_.drop) {
      ++record.dropped;
      return;
    }
    if (faults_.corrupt > 0.0 && uniform(rng) < faults_.corrupt) {
      const int byte = std::uniform_int_distribution<int>(0, 7)(rng);
      const int bit = std::uniform_int_distribution<int>(0, 7)(rng);
      frame.data[byte] ^= static_cast<std::uint8_t>(1u << bit);
      ++record.corrupted;
    }
    if (faults_.delay > 0.0) {
      ++record.delayed;
      pending_.push_back({now + faults_.delay, bus, frame});
      return;
    }
  }
  ++record.replies;
  send(bus, frame, now);
}

void MotorEmulator::stepPlant() {
  for (int j = 0; j < config_.motorCount(); ++j) {
    const CanJoint& joint = config_.motor(j);
    EmulatedMotorRecord& record = records_[j];
    double t = 0.0;
    if (!absent_[j] && record.enabled && !record.error_active) {
      double p = 0.0, v = 0.0;
      motorState(j, p, v);
      p -= zero_offset_[j];
      const MitCommand& c = active_[j];
      t = c.kp * (c.p - p) + c.kd * (c.v - v) + c.t;
      t = std::clamp(t, -joint.limits.t_max, joint.limits.t_max);
    }
    torque_[j] = t;
    record.last_torque = t;
    if (j < config_.dof()) {
      tau_[j] = joint.direction * joint.gear_ratio * t;
    } else {
      gripper_force_ = config_.gripper->force(t);
    }
  }
  if (config_.gripper && plant_gripper_) plant_->commandGripper(gripper_force_);
  plant_->step(tau_);
  plant_->state(q_, qd_);
  if (config_.gripper) {
    if (plant_gripper_) {
      plant_->gripperState(opening_, speed_);
    } else {
      fingers_.step(gripper_force_, config_.options.period);
      opening_ = fingers_.opening;
      speed_ = fingers_.speed;
    }
  }
  steps_.store(steps_.load() + 1);
  const MotorErrorInjection& error = faults_.error;
  if (error.joint >= 0 && error.after > 0.0 && !records_[error.joint].error_active &&
      records_[error.joint].clear == 0 && time() >= error.after) {
    records_[error.joint].error_active = true;
  }
}

}  // namespace crisp::can
