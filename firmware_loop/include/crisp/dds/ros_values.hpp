#pragma once
// The ROS 2 messages as plain C++ values (owning their strings and arrays), and their
// conversion to and from the generated C types. The client API speaks these, so that a
// Python binding can wrap them without touching Cyclone's types.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/dds/endpoint.hpp"

namespace crisp::dds {

struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
Stamp stampNow() noexcept;  // CLOCK_REALTIME, as ROS 2 stamps messages
Stamp stampFromNanoseconds(std::int64_t ns) noexcept;
std::int64_t stampNanoseconds(const Stamp& stamp) noexcept;

struct PoseValue {
  Stamp stamp;
  std::string frame_id;
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{0, 0, 0, 1};  // x y z w
};

struct TwistValue {
  Stamp stamp;
  std::string frame_id;
  std::array<double, 3> linear{};
  std::array<double, 3> angular{};
};

struct WrenchValue {
  Stamp stamp;
  std::string frame_id;
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};

struct JointStateValue {
  Stamp stamp;
  std::vector<std::string> name;  // empty: the robot's joint order
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
};

// trajectory_msgs/JointTrajectory: a joint chunk. Accelerations and efforts are not read.
struct JointTrajectoryPointValue {
  std::vector<double> positions;
  std::vector<double> velocities;  // empty: none
  double time_from_start_s = 0.0;  // builtin_interfaces/Duration in seconds
};
struct JointTrajectoryValue {
  Stamp stamp;
  std::string frame_id;
  std::vector<std::string> joint_names;  // empty: the robot's joint order
  std::vector<JointTrajectoryPointValue> points;
};

// nav_msgs/Path: a pose chunk (each pose's own stamp its time).
struct PathValue {
  Stamp stamp;
  std::string frame_id;
  std::vector<PoseValue> poses;
};

// std_msgs/Float64MultiArray's data; the layout is written as one dimension.
struct ArrayValue {
  std::vector<double> data;
};

PoseValue toValue(const PoseStampedMsg& message);
TwistValue toValue(const TwistStampedMsg& message);
WrenchValue toValue(const WrenchStampedMsg& message);
JointStateValue toValue(const JointStateMsg& message);
ArrayValue toValue(const Float64MultiArrayMsg& message);
std::string toValue(const StringMsg& message);  // std_msgs/String's data
JointTrajectoryValue toValue(const JointTrajectoryMsg& message);
PathValue toValue(const PathMsg& message);

// Each write fills the C type with pointers into the value (valid during the call) and
// returns false if DDS refused it.
bool write(Writer<PoseStampedMsg>& writer, const PoseValue& value);
bool write(Writer<TwistStampedMsg>& writer, const TwistValue& value);
bool write(Writer<WrenchStampedMsg>& writer, const WrenchValue& value);
bool write(Writer<JointStateMsg>& writer, const JointStateValue& value);
bool write(Writer<Float64MultiArrayMsg>& writer, const ArrayValue& value);
bool write(Writer<StringMsg>& writer, const std::string& data);
bool write(Writer<JointTrajectoryMsg>& writer, const JointTrajectoryValue& value);
bool write(Writer<PathMsg>& writer, const PathValue& value);

}  // namespace crisp::dds
