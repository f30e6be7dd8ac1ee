#pragma once
// Newline-delimited JSON targets (`crisp run --targets -`), read from a file descriptor
// on a thread of their own (crisp-targets, not real-time) into the loop's mailboxes.
// One object per line, any of:
//   {"pose": [x, y, z, qx, qy, qz, qw]}   end-effector target, base frame, unit quaternion
//   {"q": [q1, ..., qn], "qd": [...]}     joint target (qd optional); without "pose" in the
//                                         same line the pose target follows as FK(q)
//   {"wrench": [fx, fy, fz, tx, ty, tz]}  target wrench (task frame)
//   {"stiffness": [kx, ky, kz, krx, kry, krz]}   the diagonal, or 36 values: a row-major 6x6
//                                         matrix, symmetric within 1e-6 (diagonal >= 0)
//   {"gripper": 0.0}                      the gripper: normalized, 0 closed, 1 open (crisp_py's
//                                         value); or {"opening": 0.05, "speed": 0.1,
//                                         "force": 40} (m, m/s, N; or "value" for "opening")
//   {"parameters": {"task.k_pos_x": 800, ...}}  controller parameters by preset key
//   {"load_parameters": "file.yaml"}      a parameter file on top of the running parameters;
//   {"load_parameters": {"path": "file.yaml", "controller": "name", "joint_prefix": "left_"}}
//   {"switch_preset": "joint_control"}    one of the robot's shipped presets instead
//   {"trajectory": {"stamp": T, "dt": 0.1, "points": [{"t": 0.0, "pose": [...]}, ...]}}
//                                         a target trajectory (an action chunk, at most 64
//                                         points): each point a "pose" or a "q" (one kind per
//                                         trajectory), optional "twist" [vx vy vz wx wy wz] or
//                                         "qd", optional "gripper" (normalized); "t" per point
//                                         or "dt" for all (s after the stamp); "stamp" the
//                                         robot-clock time (s, the log's t) of the observation
//                                         the points come from, else they count from arrival
// At most one of parameters, load_parameters and switch_preset per line.
// The first invalid line (not JSON, NaN/Inf, wrong sizes, unknown keys, a joint beyond
// its limits, a joint velocity beyond the robot's velocity limits, a wrench beyond the hard
// layer's bounds) stops the reader and puts the loop into its safe state
// (ControlLoop::requestFault); error() then says what and where.
// A refused parameter change is not an invalid line: the running parameters stay, the reason
// is kept (refusals(), and a line on stderr from the reader thread) and counted, and the run
// goes on. The whole "parameters" object (the whole file, the whole preset) is applied or
// refused as one. Files are read here, on the reader's thread, never on the loop's.
// Any line may carry any kind, so the stream claims all six target mailboxes under its
// source name when it is made (parameters go through the setter, which holds their claim).
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/parameter_requests.hpp"
#include "crisp/model/data.hpp"

namespace crisp::loop {

class TargetStream {
 public:
  // Parameters by dotted preset key, each value as YAML/JSON text, in the line's order.
  using ParameterChanges = ParameterRequests::Changes;
  // Applies a line's parameters as one change and publishes the result; returns why it was
  // refused (nothing applied), empty when applied. Runs on the reader thread.
  using ParameterSetter = std::function<std::string(const ParameterChanges& changes)>;

  // Claims the loop's target mailboxes as source: throws ClaimError if another writer holds
  // one of them.
  TargetStream(int fd, std::string source, ControlLoop& loop, ParameterSetter set_parameter = {});
  // With every kind of parameter request (a missing one: lines asking for it are invalid).
  TargetStream(int fd, std::string source, ControlLoop& loop, ParameterRequests requests);
  ~TargetStream();
  TargetStream(const TargetStream&) = delete;
  TargetStream& operator=(const TargetStream&) = delete;

  void start();
  void stop();  // returns after the thread has ended

  // Handles one line now, on the caller's thread (what the reader does per line); returns
  // the error message, empty when the line was fine. Used by tests and by the thread.
  std::string handleLine(const std::string& line, int line_number);

  std::uint64_t lines() const noexcept { return lines_.load(std::memory_order_relaxed); }
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  bool endOfInput() const noexcept { return eof_.load(std::memory_order_acquire); }
  // The first error ("stdin:12: ..."); valid once failed() is true.
  std::string error() const;
  // Parameter changes refused so far, and why ("stdin:3: parameters refused: ..."; the first
  // kMaxRefusalsKept). refusals() only once the reader has stopped (or from the thread that
  // calls handleLine).
  std::uint64_t parameterRefusals() const noexcept {
    return refusal_count_.load(std::memory_order_relaxed);
  }
  const std::vector<std::string>& refusals() const noexcept { return refusals_; }
  static constexpr std::size_t kMaxRefusalsKept = 64;

 private:
  void run();

  int fd_;
  std::string source_;
  ControlLoop& loop_;
  TargetPublisher targets_;
  ParameterRequests requests_;
  Data data_;
  std::unique_ptr<TargetTrajectory> trajectory_;  // a line's chunk, checked before it goes
  std::string error_;
  std::vector<std::string> refusals_;
  std::string last_refusal_;
  std::atomic<std::uint64_t> refusal_count_{0};
  std::atomic<std::uint64_t> lines_{0};
  std::atomic<bool> failed_{false};
  std::atomic<bool> eof_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::loop
