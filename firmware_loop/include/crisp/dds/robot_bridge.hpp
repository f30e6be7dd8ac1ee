#pragma once
// The network bridge of `crisp run --dds`: a non-real-time thread that feeds the loop's
// target mailboxes from ROS 2 topics and publishes its state. It never blocks the loop: the
// mailboxes are lock-free and the state is read from the seqlock.
//
//   in:  <ns>/target_pose (PoseStamped), target_joint (JointState), target_wrench
//        (WrenchStamped), target_stiffness (Float64MultiArray, 6 or 36 values), under the
//        names of the running preset (topics.*, variable_stiffness.topic: BridgeConfig::topics)
//        action chunks (loop::TargetTrajectory, the trajectory mailbox):
//        <ns>/target_joint_trajectory (trajectory_msgs/JointTrajectory) and target_pose_path
//        (nav_msgs/Path), header stamps on CLOCK_REALTIME mapped to loop time (zero: from
//        arrival), refused with loop::trajectoryProblem's reason (trajectory_wire.hpp)
//   out: <ns>/current_pose (PoseStamped), current_twist (TwistStamped), external_wrench
//        (WrenchStamped) at pose_rate_hz; joint_states (JointState) at joint_rate_hz, each
//        stamped with its tick's own time (its deadline) on CLOCK_REALTIME: a chunk computed
//        from a state carries that stamp back
//   the gripper, when the loop runs one (ControlLoop::gripper()), in crisp_py's convention
//        (gripper_wire.hpp): in <ns>/gripper/gripper_position_controller/commands
//        (Float64MultiArray; refused beyond the gripper's range, speed or force, counted with
//        the reason); out <ns>/gripper/joint_states (JointState) and gripper/status (String,
//        JSON: the grasp verdict) at gripper_rate_hz
//   parameters (std_msgs/String, when BridgeConfig::parameter_requests has the function):
//        in <ns>/load_parameters (a file's path, or JSON {"path", "controller", "joint_prefix",
//        "id"}), <ns>/switch_preset (a preset's name, or JSON {"name", "id"}),
//        <ns>/set_parameters (JSON: {"key": value, ...}, or {"parameters": {...}, "id"});
//        out <ns>/parameter_result, one JSON object per request: {"id", "request",
//        "accepted", "reason", "running"} ("id" is the request's, null without one).
//        Requests are handled on the bridge's thread (files are read there, never on the
//        loop's); a refused one keeps the running parameters, is answered with its reason
//        and counted (statistics().parameter_requests).
//
// A target topic with more than one matched publisher is ignored while that lasts, so that
// two clients cannot fight over the arm; a publisher whose QoS cannot match the target
// readers (best effort against their reliable QoS, as the original controllers') is never
// heard from, and is counted and reported. One robot per domain and namespace: a bridge
// that finds another robot's joint_states there refuses to start, naming it. Within the process,
// the bridge is the writer of the target mailboxes whose topics it subscribes to
// (BridgeConfig::targets): it claims them as "DDS topics" when it is made, so that no other writer
// (stdin, a script) can feed them too.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/dds/bridge_statistics.hpp"
#include "crisp/dds/dds_config.hpp"
#include "crisp/dds/participant.hpp"
#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/target_topic_names.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/parameter_requests.hpp"
#include "crisp/loop/target_kinds.hpp"
#include "crisp/sanitizer_build.hpp"

namespace crisp::dds {

struct BridgeConfig {
  DdsConfig dds;
  double pose_rate_hz = 500.0;     // current_pose, current_twist, external_wrench; 0: off
  double joint_rate_hz = 1000.0;   // joint_states; 0: off
  double gripper_rate_hz = 100.0;  // gripper/joint_states and gripper/status; 0: off
  // The gripper's finger joints as gripper/joint_states names them (the robot preset's
  // gripper.joints); empty: "finger_joint1", "finger_joint2".
  std::vector<std::string> gripper_joints;
  bool report_to_stderr = true;  // one-publisher rule and invalid messages, as they happen
  // The target topics subscribed to, and so the loop's target mailboxes claimed: a run whose
  // script writes the pose leaves target_pose out and still takes the other kinds.
  loop::TargetKinds targets = loop::TargetKinds::all();
  TargetTopicNames topics;
  // Run-time parameter requests: each kind with a function is subscribed (see above).
  loop::ParameterRequests parameter_requests;
  // How long to look for another robot on the domain and namespace before publishing (s).
  // Longer under ThreadSanitizer, whose clang-14 runtime parks threads for seconds now and
  // then (kSimStallLimit, crisp/session/rig.hpp): with 0.5 s a second robot once missed the
  // first and ran beside it in CI's parallel suite (bench faults, second_instance).
  double other_robot_wait_s = CRISP_THREAD_SANITIZER ? 5.0 : 0.5;
};

// Throws std::invalid_argument for rates out of range or a bad DdsConfig.
void validateBridgeConfig(const BridgeConfig& config);

class RobotBridge {
 public:
  // Creates the participant and endpoints (throws std::runtime_error if DDS refuses or
  // another robot publishes joint_states on the domain and namespace, naming it) and
  // claims config.targets' mailboxes (throws loop::ClaimError if another writer holds one);
  // the loop must outlive the bridge.
  RobotBridge(loop::ControlLoop& loop, const BridgeConfig& config);
  ~RobotBridge();  // stops
  RobotBridge(const RobotBridge&) = delete;
  RobotBridge& operator=(const RobotBridge&) = delete;

  void start();  // after loop.start()
  void stop();   // before loop.join(); statistics() are final after it
  const BridgeStatistics& statistics() const noexcept;

  // The participant the bridge's endpoints live on: more writers of the same robot (its
  // cameras, crisp/session/camera_broadcast.hpp) go on it, from any thread.
  const Participant& participant() const noexcept;
  // The stamp the state topics give tick `tick` (the robot's clock on the wire: CLOCK_REALTIME
  // of tick 0's deadline, fixed at the first tick the bridge saw, plus tick periods); nullopt
  // until the bridge has seen a tick. Any thread.
  std::optional<Stamp> tickStamp(std::uint64_t tick) const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::dds
