#pragma once
// The CAN backend: torque-controlled MIT-protocol actuators on SocketCAN.
//
// start(): every motor must answer (a disable frame is the probe), then enter motor mode,
// then every motor must confirm. Each tick write() sends one torque command per motor
// (kp = kd = 0, the joint torque as feed-forward) and read() collects the replies until
// the deadline (CanOptions::reply_timeout after the send, or the read() call if later).
// Replies are filtered by CAN id and id byte in user space. A motor with
// max_consecutive_misses ticks in a row without a usable reply, or reporting an error,
// is a fault: every motor is commanded zero torque and then leaves motor mode, and
// read()/write() return the fault's status from then on; lastError() says which motor and
// what. stop() does the same zero torque, exit motor mode sequence.
//
// A gripper's motor (CanConfig::gripper) is one more motor on its bus, treated as the
// joints' in all of this (enabled and disabled with them, one torque command per tick, the
// same miss counting and error handling; a fault of it stops every motor): its command is
// the finger force of commandGripper() as feed-forward torque (kp = kd = 0), its reply gives
// state.gripper. Motor indices: the joints 0 .. dof() - 1, the gripper's motor dof().
//
// A fault that is not the gripper's (an arm motor silent or in error, a non-finite joint
// torque, another bus failing) stops the arm's motors only: the gripper's motor stays in
// motor mode and write() goes on sending it the force the loop's safe state gives it (the
// robot preset's gripper: safe_state; by default the force it had, so a held object stays
// held). Its replies are still awaited and checked as before, and a miss run or an error of
// it then stops it too. stop() stops every motor.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crisp/can/can_config.hpp"
#include "crisp/can/can_socket.hpp"
#include "crisp/can/mit_codec.hpp"
#include "crisp/loop/backend.hpp"

namespace crisp::can {

// Per motor; safe to read from another thread while the loop runs.
struct MotorStatistics {
  std::uint64_t replies = 0;        // usable replies
  std::uint64_t missing = 0;        // ticks whose reply was not in by the deadline
  std::uint64_t late = 0;           // replies that came after their deadline (also counted missing)
  std::uint64_t malformed = 0;      // replies that came but were unusable (size, id byte, jump)
  std::uint64_t send_failures = 0;  // commands the transmit queue refused
  std::uint64_t consecutive_misses = 0;      // current run of ticks without a usable reply
  std::uint64_t max_consecutive_misses = 0;  // longest such run
  std::uint8_t status = 0;                   // last reported status (AK error code, Damiao state)
  int temperature = 0;                       // deg C, last reported (AK motor, Damiao MOS)
  int rotor_temperature = 0;                 // deg C (Damiao only)
};

enum class CanFault : std::uint8_t {
  kNone,
  kMissedReplies,   // max_consecutive_misses in a row
  kMotorError,      // the motor reported an error code
  kMotorDisabled,   // a Damiao motor reported "disabled" while running
  kInvalidCommand,  // a non-finite torque, or a torque vector of the wrong size
  kBusFailed,       // the interface went down or the emulator's end closed
};

class CanBackend final : public loop::Backend {
 public:
  // Opens one raw SocketCAN socket per interface of the map (throws CanError).
  explicit CanBackend(const CanConfig& config);
  // Uses the given bus ends, one per config.interfaces() entry in that order.
  CanBackend(const CanConfig& config, std::vector<CanSocket> buses);
  ~CanBackend() override;

  std::string name() const override { return "can"; }
  int dof() const override { return config_.dof(); }
  // configure(): every motor answers and reports no error (still disabled), and the Damiao
  // motors' command timeout is set; activate(): motor mode, confirmed by every motor.
  void configure(const loop::BackendState& initial) override;
  void activate() override;
  loop::BackendStatus read(loop::BackendState& state) noexcept override;
  loop::BackendStatus write(const VectorX& tau) noexcept override;
  bool hasGripper() const override { return config_.gripper.has_value(); }
  // The finger force (N, + closing) the next write() sends to the gripper's motor: a motor
  // torque of CanGripper::motorTorque(force), within the motor's range (a non-finite force is
  // an invalid command, a fault).
  void commandGripper(double force) noexcept override { gripper_force_ = force; }
  void stop() noexcept override;
  std::string lastError() const override;

  const CanConfig& config() const { return config_; }
  // Per joint (Nm): the motors' torque ranges at the joints; the controller's torque limit
  // should be the smaller of this and the model's effort limit.
  VectorX jointTorqueLimits() const { return config_.jointTorqueLimits(); }
  // Per motor: a joint's (0 .. dof() - 1) or the gripper's (dof()).
  int motorCount() const { return config_.motorCount(); }
  MotorStatistics statistics(int motor) const;
  std::uint64_t unknownFrames() const { return unknown_frames_.load(std::memory_order_relaxed); }
  std::uint64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  bool running() const { return running_; }
  CanFault fault() const { return fault_.load(std::memory_order_acquire); }
  // The motor that faulted (a joint's index, dof() for the gripper's motor), or -1.
  int faultJoint() const { return fault_joint_; }
  // After a fault that was not the gripper's: its motor is still commanded (false once it
  // missed its replies or reported an error too, and when there is no gripper or no fault).
  bool gripperHeldAfterFault() const { return gripper_held_.load(std::memory_order_acquire); }
  // Counts of all motors as text: "fr3_joint1: 1000 replies, 3 missing, ...", one per line
  // (the gripper's motor last).
  std::string statisticsReport() const;

 private:
  struct Counters {
    std::atomic<std::uint64_t> replies{0}, missing{0}, late{0}, malformed{0}, send_failures{0};
    std::atomic<std::uint64_t> consecutive{0}, max_consecutive{0};
    std::atomic<std::uint8_t> status{0};
    std::atomic<int> temperature{0}, rotor_temperature{0};
  };
  struct Motor {
    int bus = 0;
    bool awaiting = false;             // a command went out and its reply is not in yet
    bool has_sample = false;           // a reply was decoded since start
    double p = 0.0, v = 0.0, t = 0.0;  // motor side, last usable reply
    double sample_time = 0.0;          // when it came (s, monotonic)
    std::uint64_t sample_tick = 0;     // the tick it answered (0: the start-up reply)
  };
  struct Bus {
    CanSocket socket;
    std::vector<int> joints;  // motors on this bus (sized once)
  };

  // The joint a frame on `bus` is a reply of, or -1; id_byte_ok false when only its CAN id
  // matched (a damaged reply of that joint).
  int findJoint(int bus, const can_frame& frame, bool& id_byte_ok) const noexcept;
  void handleFrame(int bus, const can_frame& frame, double now) noexcept;
  void drain() noexcept;
  bool anyAwaiting() const noexcept;
  // Zero torque, then exit motor mode: to every motor, or to the arm's alone.
  void enterSafeState(bool keep_gripper = false) noexcept;
  void raiseFault(CanFault fault, int joint, std::uint8_t status, int error) noexcept;
  // The gripper's motor past an arm fault: whether a fault leaves it commanded, its tick
  // (replies awaited, then its force sent), and its own stop when it fails in turn.
  bool faultSparesGripper(CanFault fault, int joint) const noexcept;
  void awaitHeldGripper() noexcept;
  void drainHeldGripperBus() noexcept;
  void commandHeldGripper() noexcept;
  void releaseGripper(CanFault fault, std::uint8_t status) noexcept;
  std::string grippersSafeState() const;  // lastError()'s words on it
  loop::BackendStatus faultStatus() const noexcept;
  void fillState(loop::BackendState& state) const noexcept;
  void countMiss(int joint) noexcept;

  // Start-up helpers: send a special frame to the motors in `pending` and wait for their
  // replies; accept() decides whether a reply counts.
  template <typename Accept>
  void exchange(SpecialFrame frame, std::vector<bool>& pending, std::vector<MitReply>& replies,
                Accept accept);
  std::string listMotors(const std::vector<bool>& which) const;
  // Damiao motors: the command timeout (CanOptions::command_timeout) written and echoed.
  void writeCommandTimeouts();

  CanConfig config_;
  std::vector<Bus> buses_;
  static constexpr int kMaxMotors = kMaxDof + 1;  // the joints and a gripper
  std::array<Motor, kMaxMotors> motors_{};
  std::array<Counters, kMaxMotors> counters_;
  double gripper_force_ = 0.0;  // N, + closing: commandGripper()'s, sent by write()
  std::atomic<std::uint64_t> unknown_frames_{0};
  std::atomic<std::uint64_t> ticks_{0};
  double sent_time_ = 0.0;
  double start_time_ = 0.0;
  bool running_ = false;
  bool configured_ = false;  // configure() succeeded; activate() may follow
  bool motors_enabled_ = false;
  // Answers still to come for the frames of each safe-state entry (a fault's, stop()'s) and
  // the commands awaiting theirs then: after a fault nothing reads them, so stop() waits for
  // them all, not only for as many as its own frames.
  int unanswered_frames_ = 0;
  std::atomic<CanFault> fault_{CanFault::kNone};
  int fault_joint_ = -1;
  std::uint8_t fault_status_ = 0;
  int fault_errno_ = 0;
  std::uint64_t fault_tick_ = 0;
  bool gripper_spared_ = false;            // the fault left the gripper's motor commanded
  std::atomic<bool> gripper_held_{false};  // see gripperHeldAfterFault()
  // The gripper's own failure after it was spared (kNone: none), for lastError().
  std::atomic<CanFault> gripper_release_{CanFault::kNone};
  std::uint8_t gripper_release_status_ = 0;
};

// The backend on real SocketCAN interfaces.
std::unique_ptr<CanBackend> makeCanBackend(const CanConfig& config);

}  // namespace crisp::can
