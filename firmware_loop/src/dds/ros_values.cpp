#include "crisp/dds/ros_values.hpp"

#include <time.h>

#include <cmath>

namespace crisp::dds {
namespace {

Stamp toStamp(const builtin_interfaces_msg_dds__Time_& time) { return {time.sec, time.nanosec}; }

void fillHeader(std_msgs_msg_dds__Header_& header, const Stamp& stamp,
                const std::string& frame_id) {
  header.stamp.sec = stamp.sec;
  header.stamp.nanosec = stamp.nanosec;
  header.frame_id = const_cast<char*>(frame_id.c_str());  // read only by dds_write
}

std::string frameOf(const std_msgs_msg_dds__Header_& header) {
  return header.frame_id != nullptr ? std::string(header.frame_id) : std::string();
}

std::vector<double> toVector(const dds_sequence_double& sequence) {
  if (sequence._buffer == nullptr) return {};
  return std::vector<double>(sequence._buffer, sequence._buffer + sequence._length);
}

dds_sequence_double viewOf(const std::vector<double>& values) {
  dds_sequence_double sequence{};
  sequence._maximum = sequence._length = static_cast<std::uint32_t>(values.size());
  sequence._buffer = const_cast<double*>(values.data());
  sequence._release = false;
  return sequence;
}

}  // namespace

Stamp stampFromNanoseconds(std::int64_t ns) noexcept {
  return {static_cast<std::int32_t>(ns / 1'000'000'000),
          static_cast<std::uint32_t>(ns % 1'000'000'000)};
}

Stamp stampNow() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return {static_cast<std::int32_t>(ts.tv_sec), static_cast<std::uint32_t>(ts.tv_nsec)};
}

std::int64_t stampNanoseconds(const Stamp& stamp) noexcept {
  return static_cast<std::int64_t>(stamp.sec) * 1'000'000'000 + stamp.nanosec;
}

PoseValue toValue(const PoseStampedMsg& m) {
  const auto& p = m.pose.position;
  const auto& q = m.pose.orientation;
  return {toStamp(m.header.stamp), frameOf(m.header), {p.x, p.y, p.z}, {q.x, q.y, q.z, q.w}};
}

TwistValue toValue(const TwistStampedMsg& m) {
  const auto& l = m.twist.linear;
  const auto& a = m.twist.angular;
  return {toStamp(m.header.stamp), frameOf(m.header), {l.x, l.y, l.z}, {a.x, a.y, a.z}};
}

WrenchValue toValue(const WrenchStampedMsg& m) {
  const auto& f = m.wrench.force;
  const auto& t = m.wrench.torque;
  return {toStamp(m.header.stamp), frameOf(m.header), {f.x, f.y, f.z}, {t.x, t.y, t.z}};
}

JointStateValue toValue(const JointStateMsg& m) {
  JointStateValue value;
  value.stamp = toStamp(m.header.stamp);
  for (std::uint32_t i = 0; m.name._buffer != nullptr && i < m.name._length; ++i)
    value.name.emplace_back(m.name._buffer[i] != nullptr ? m.name._buffer[i] : "");
  value.position = toVector(m.position);
  value.velocity = toVector(m.velocity);
  value.effort = toVector(m.effort);
  return value;
}

ArrayValue toValue(const Float64MultiArrayMsg& m) { return {toVector(m.data)}; }

std::string toValue(const StringMsg& m) { return m.data != nullptr ? m.data : ""; }

JointTrajectoryValue toValue(const JointTrajectoryMsg& m) {
  JointTrajectoryValue value;
  value.stamp = toStamp(m.header.stamp);
  value.frame_id = frameOf(m.header);
  for (std::uint32_t i = 0; m.joint_names._buffer != nullptr && i < m.joint_names._length; ++i)
    value.joint_names.emplace_back(m.joint_names._buffer[i] != nullptr ? m.joint_names._buffer[i]
                                                                       : "");
  for (std::uint32_t i = 0; m.points._buffer != nullptr && i < m.points._length; ++i) {
    const trajectory_msgs_msg_dds__JointTrajectoryPoint_& p = m.points._buffer[i];
    value.points.push_back({toVector(p.positions), toVector(p.velocities),
                            p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec});
  }
  return value;
}

PathValue toValue(const PathMsg& m) {
  PathValue value;
  value.stamp = toStamp(m.header.stamp);
  value.frame_id = frameOf(m.header);
  for (std::uint32_t i = 0; m.poses._buffer != nullptr && i < m.poses._length; ++i)
    value.poses.push_back(toValue(m.poses._buffer[i]));
  return value;
}

bool write(Writer<PoseStampedMsg>& writer, const PoseValue& v) {
  PoseStampedMsg m{};
  fillHeader(m.header, v.stamp, v.frame_id);
  m.pose.position = {v.position[0], v.position[1], v.position[2]};
  m.pose.orientation = {v.quaternion[0], v.quaternion[1], v.quaternion[2], v.quaternion[3]};
  return writer.write(m);
}

bool write(Writer<TwistStampedMsg>& writer, const TwistValue& v) {
  TwistStampedMsg m{};
  fillHeader(m.header, v.stamp, v.frame_id);
  m.twist.linear = {v.linear[0], v.linear[1], v.linear[2]};
  m.twist.angular = {v.angular[0], v.angular[1], v.angular[2]};
  return writer.write(m);
}

bool write(Writer<WrenchStampedMsg>& writer, const WrenchValue& v) {
  WrenchStampedMsg m{};
  fillHeader(m.header, v.stamp, v.frame_id);
  m.wrench.force = {v.force[0], v.force[1], v.force[2]};
  m.wrench.torque = {v.torque[0], v.torque[1], v.torque[2]};
  return writer.write(m);
}

bool write(Writer<JointStateMsg>& writer, const JointStateValue& v) {
  static const std::string kNoFrame;
  JointStateMsg m{};
  fillHeader(m.header, v.stamp, kNoFrame);
  std::vector<char*> names;
  names.reserve(v.name.size());
  for (const std::string& n : v.name) names.push_back(const_cast<char*>(n.c_str()));
  m.name._maximum = m.name._length = static_cast<std::uint32_t>(names.size());
  m.name._buffer = names.data();
  m.name._release = false;
  m.position = viewOf(v.position);
  m.velocity = viewOf(v.velocity);
  m.effort = viewOf(v.effort);
  return writer.write(m);
}

bool write(Writer<Float64MultiArrayMsg>& writer, const ArrayValue& v) {
  static char kLabel[] = "";
  std_msgs_msg_dds__MultiArrayDimension_ dimension{
      kLabel, static_cast<std::uint32_t>(v.data.size()), static_cast<std::uint32_t>(v.data.size())};
  Float64MultiArrayMsg m{};
  m.layout.dim._maximum = m.layout.dim._length = 1;
  m.layout.dim._buffer = &dimension;
  m.layout.dim._release = false;
  m.layout.data_offset = 0;
  m.data = viewOf(v.data);
  return writer.write(m);
}

bool write(Writer<StringMsg>& writer, const std::string& data) {
  StringMsg m{};
  m.data = const_cast<char*>(data.c_str());
  return writer.write(m);
}

bool write(Writer<JointTrajectoryMsg>& writer, const JointTrajectoryValue& v) {
  static const std::vector<double> kNone;
  JointTrajectoryMsg m{};
  fillHeader(m.header, v.stamp, v.frame_id);
  std::vector<char*> names;
  names.reserve(v.joint_names.size());
  for (const std::string& n : v.joint_names) names.push_back(const_cast<char*>(n.c_str()));
  m.joint_names._maximum = m.joint_names._length = static_cast<std::uint32_t>(names.size());
  m.joint_names._buffer = names.data();
  m.joint_names._release = false;
  std::vector<trajectory_msgs_msg_dds__JointTrajectoryPoint_> points(v.points.size());
  for (std::size_t i = 0; i < v.points.size(); ++i) {
    const JointTrajectoryPointValue& p = v.points[i];
    points[i].positions = viewOf(p.positions);
    points[i].velocities = viewOf(p.velocities);
    points[i].accelerations = viewOf(kNone);
    points[i].effort = viewOf(kNone);
    const std::int64_t ns = static_cast<std::int64_t>(std::llround(p.time_from_start_s * 1e9));
    points[i].time_from_start.sec = static_cast<std::int32_t>(ns / 1'000'000'000);
    points[i].time_from_start.nanosec = static_cast<std::uint32_t>(ns % 1'000'000'000);
  }
  m.points._maximum = m.points._length = static_cast<std::uint32_t>(points.size());
  m.points._buffer = points.data();
  m.points._release = false;
  return writer.write(m);
}

bool write(Writer<PathMsg>& writer, const PathValue& v) {
  PathMsg m{};
  fillHeader(m.header, v.stamp, v.frame_id);
  std::vector<PoseStampedMsg> poses(v.poses.size());
  for (std::size_t i = 0; i < v.poses.size(); ++i) {
    const PoseValue& p = v.poses[i];
    fillHeader(poses[i].header, p.stamp, p.frame_id);
    poses[i].pose.position = {p.position[0], p.position[1], p.position[2]};
    poses[i].pose.orientation = {p.quaternion[0], p.quaternion[1], p.quaternion[2],
                                 p.quaternion[3]};
  }
  m.poses._maximum = m.poses._length = static_cast<std::uint32_t>(poses.size());
  m.poses._buffer = poses.data();
  m.poses._release = false;
  return writer.write(m);
}

}  // namespace crisp::dds
