#pragma once
// The client side of `crisp run --dds`: publishes targets on the robot's target topics and
// keeps the newest state it publishes. Plain C++ values in and out, thread safe, no
// callbacks: the shape a Python binding wraps directly.
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "crisp/dds/dds_config.hpp"
#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/target_topic_names.hpp"

namespace crisp::dds {

struct ClientOptions {
  // KEEP_ALL on the state readers (a reader that counts every message, e.g. to measure
  // loss); default: depth 1 as the original.
  bool keep_all_states = false;
  // The robot's target topic names (its preset's topics.*): where the targets are published.
  TargetTopicNames topics;
};

// The robot's answer to a parameter request (its parameter_result topic).
struct ParameterResult {
  std::string request;  // load_parameters, switch_preset, set_parameters
  bool accepted = false;
  std::string reason;   // why it was refused (the running parameters kept); empty if accepted
  std::string running;  // what runs after it: a preset's name or a file's path
};

struct ClientCounts {
  std::uint64_t current_pose = 0, current_twist = 0, external_wrench = 0, joint_states = 0;
  std::uint64_t gripper_joint_states = 0, gripper_status = 0;
};

// The robot's gripper as its bridge publishes it (gripper_wire.hpp): gripper/joint_states
// (positions and velocities per finger, half the opening's; effort the grasp force) and the
// JSON of gripper/status (the grasp verdict, the target, the gripper's figures).
struct GripperStateValue {
  JointStateValue joints;
  std::string status;  // gripper/status' JSON text; empty until one has arrived
  // Seconds since a poll last took a new gripper/joint_states message (a robot publishing
  // at 100 Hz: about the time since the last poll).
  double age_s = 0.0;
};

class RobotClient {
 public:
  // Throws std::invalid_argument for a bad config, std::runtime_error if DDS refuses.
  explicit RobotClient(const DdsConfig& config, const ClientOptions& options = {});
  ~RobotClient();
  RobotClient(const RobotClient&) = delete;
  RobotClient& operator=(const RobotClient&) = delete;

  // Targets. A zero stamp is replaced by now (CLOCK_REALTIME). False if DDS refused.
  bool setTargetPose(PoseValue pose);
  bool setTargetJoint(JointStateValue joints);
  bool setTargetWrench(WrenchValue wrench);
  // The original's target_stiffness: the diagonal (x y z rx ry rz), or a 6x6 matrix row-major
  // (the robot refuses one that is not symmetric within 1e-6 or has a negative diagonal).
  bool setTargetStiffness(const std::array<double, 6>& stiffness);
  bool setTargetStiffness(const std::array<double, 36>& row_major);
  // Any values, unchecked: for tests of the robot's validation.
  bool sendStiffnessArray(const ArrayValue& values);
  // The gripper's command (gripper/gripper_position_controller/commands): data[0] the target
  // finger position (m, half the opening), optionally the finger speed (m/s) and the force
  // limit (N), unchecked here (the robot refuses what is beyond its gripper, counted).
  bool setGripper(const ArrayValue& data);
  // Action chunks (crisp-topics(1)): target_joint_trajectory and target_pose_path, sent as
  // given (a zero header stamp means relative to arrival, so it is not replaced by now). The
  // robot checks them as the loop does and refuses a bad one (counted, named in its report).
  bool setJointTrajectory(const JointTrajectoryValue& trajectory);
  bool setPosePath(const PathValue& path);

  // Parameter requests (crisp-run(1), DDS): a parameter file applied on top of the running
  // parameters (the path as the robot's process sees it; controller and joint_prefix as
  // --controller and --joint-prefix, empty: none), one of the robot's shipped presets by name,
  // or keys with values as JSON text. Each waits for the robot's answer up to timeout_s;
  // nullopt when none came (no robot takes parameter requests on the namespace, or it did not
  // answer in time).
  std::optional<ParameterResult> loadParameters(const std::string& path,
                                                const std::string& controller,
                                                const std::string& joint_prefix, double timeout_s);
  std::optional<ParameterResult> switchPreset(const std::string& name, double timeout_s);
  std::optional<ParameterResult> setParameters(
      const std::vector<std::pair<std::string, std::string>>& json_values, double timeout_s);

  // The newest state received so far (each call first takes what has arrived). These, counts()
  // and waitForRobot() throw std::runtime_error when more than one robot publishes
  // joint_states on the namespace and domain.
  std::optional<PoseValue> currentPose();
  std::optional<TwistValue> currentTwist();
  std::optional<WrenchValue> externalWrench();
  std::optional<JointStateValue> jointStates();
  // gripper/joint_states and gripper/status; nullopt before gripper/joint_states arrived.
  std::optional<GripperStateValue> gripperState();
  ClientCounts counts();  // messages received per state topic

  // Until a robot's bridge reads every target topic and its pose and joint states have
  // arrived; false on timeout.
  bool waitForRobot(double timeout_s);
  // Matched robots (bridge readers) of target_pose; publishers the robot sees of it are its
  // own business (the one-publisher rule).
  int targetPoseReaders();
  // Matched robot readers of the chunk topics (0: the robot does not take chunks, or has not
  // matched yet: a chunk sent then is lost, it is not repeated).
  int jointTrajectoryReaders();
  int posePathReaders();
  // Matched robot writers of joint_states (0 once the robot has gone).
  int jointStatesWriters();
  // Matched robot writers of gripper/joint_states: a robot with a gripper. Its bridge makes
  // them before its arm's endpoints, so once waitForRobot() returned true this says whether
  // the robot has one.
  int gripperStateWriters();
  // Matched robot readers of the gripper's command topic (0: nothing takes gripper commands).
  int gripperCommandReaders();

 private:
  void pollLocked();
  std::optional<ParameterResult> request(int topic, const std::string& json_text, std::uint64_t id,
                                         double timeout_s);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::mutex mutex_;
};

}  // namespace crisp::dds
