#pragma once
// The target topic names a robot's bridge subscribes to and a client publishes on, below the
// namespace (a name starting with '/' is absolute): the newest original's defaults, renamed
// by a preset's topics.* and variable_stiffness.topic keys. The gripper's topics follow
// crisp_py's Gripper (its Franka Hand configuration: namespace gripper). The chunk topics are
// crisp's own (not renamed by a preset).
#include <string>

namespace crisp::dds {

struct TargetTopicNames {
  std::string pose = "target_pose";
  std::string joint = "target_joint";
  std::string wrench = "target_wrench";
  std::string stiffness = "target_stiffness";
  // std_msgs/Float64MultiArray, data[0] the target finger position (gripper_wire.hpp).
  std::string gripper = "gripper/gripper_position_controller/commands";
  // Action chunks (crisp's, beside the original's single targets): trajectory_msgs/
  // JointTrajectory and nav_msgs/Path, both into the loop's trajectory mailbox.
  std::string joint_trajectory = "target_joint_trajectory";
  std::string pose_path = "target_pose_path";
};

// The gripper's state, published when the robot has one (crisp-topics(1)).
inline constexpr const char* kGripperStateTopic = "gripper/joint_states";  // sensor_msgs/JointState
inline constexpr const char* kGripperStatusTopic = "gripper/status";       // std_msgs/String, JSON

}  // namespace crisp::dds
