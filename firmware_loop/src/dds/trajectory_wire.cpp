#include "crisp/dds/trajectory_wire.hpp"

#include <fmt/core.h>

#include <array>
#include <cmath>

namespace crisp::dds {
namespace {

bool allFinite(const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// Room for the points, checked before they are copied into the fixed array.
bool fits(std::size_t points, const char* field, std::string& problem) {
  if (points <= static_cast<std::size_t>(loop::kMaxTrajectoryPoints)) return true;
  problem = fmt::format("{}: {} points, at most {} (send the rest as the next chunk)", field,
                        points, loop::kMaxTrajectoryPoints);
  return false;
}

void setStamp(std::optional<double> stamp, loop::TargetTrajectory& out) {
  out.has_stamp = stamp.has_value();
  out.stamp = stamp.value_or(0.0);
}

// The loop's own check; its messages name TargetTrajectory's fields (points[i].t, .q, .pose),
// which follow the message's points or poses one to one.
InvalidReason checked(const loop::TargetTrajectory& out, const Model& model, double now,
                      std::string& problem) {
  problem = loop::trajectoryProblem(out, model, nullptr, now);
  return problem.empty() ? InvalidReason::kNone : InvalidReason::kBadTrajectory;
}

}  // namespace

InvalidReason jointTrajectoryTarget(const JointTrajectoryValue& value, const Model& model,
                                    std::optional<double> stamp, double now,
                                    loop::TargetTrajectory& out, std::string& problem) {
  const int n = model.dof();
  const std::size_t size = static_cast<std::size_t>(n);
  if (!fits(value.points.size(), "points", problem)) return InvalidReason::kBadTrajectory;
  // Where each message column goes in the model's order.
  std::array<int, kMaxDof> column_joint{};
  if (value.joint_names.empty()) {
    for (int i = 0; i < n; ++i) column_joint[static_cast<std::size_t>(i)] = i;
  } else {
    if (value.joint_names.size() != size) {
      problem = fmt::format("joint_names: {} names, the robot has {} joints",
                            value.joint_names.size(), n);
      return InvalidReason::kUnknownJoint;
    }
    std::array<bool, kMaxDof> given{};
    for (int i = 0; i < n; ++i) {
      int joint = -1;
      for (int j = 0; j < n; ++j)
        if (model.joints[static_cast<std::size_t>(j)].name == value.joint_names[i]) joint = j;
      if (joint < 0 || given[static_cast<std::size_t>(joint)]) {
        problem = fmt::format("joint_names[{}]: \"{}\" is {} of the robot's joints", i,
                              value.joint_names[i], joint < 0 ? "none" : "repeated: one");
        return InvalidReason::kUnknownJoint;
      }
      given[static_cast<std::size_t>(joint)] = true;
      column_joint[static_cast<std::size_t>(i)] = joint;
    }
  }
  out.space = loop::TrajectorySpace::kJoint;
  setStamp(stamp, out);
  out.size = static_cast<int>(value.points.size());
  for (std::size_t p = 0; p < value.points.size(); ++p) {
    const JointTrajectoryPointValue& in = value.points[p];
    if (in.positions.size() != size || (!in.velocities.empty() && in.velocities.size() != size)) {
      problem = fmt::format("points[{}]: {} positions and {} velocities, the robot has {} joints",
                            p, in.positions.size(), in.velocities.size(), n);
      return InvalidReason::kWrongSize;
    }
    if (!allFinite(in.positions) || !allFinite(in.velocities)) {
      problem = fmt::format("points[{}]: a position or velocity is not finite", p);
      return InvalidReason::kNotFinite;
    }
    loop::TrajectoryPoint& point = out.points[p];
    point = loop::TrajectoryPoint{};
    point.t = in.time_from_start_s;
    point.q = VectorX::Zero(n);
    point.has_velocity = !in.velocities.empty();
    if (point.has_velocity) point.qd = VectorX::Zero(n);
    for (std::size_t i = 0; i < size; ++i) {
      const int joint = column_joint[i];
      point.q[joint] = in.positions[i];
      if (point.has_velocity) point.qd[joint] = in.velocities[i];
    }
  }
  return checked(out, model, now, problem);
}

InvalidReason pathTarget(const PathValue& value, const Model& model, std::optional<double> stamp,
                         double now, loop::TargetTrajectory& out, std::string& problem) {
  if (!fits(value.poses.size(), "poses", problem)) return InvalidReason::kBadTrajectory;
  bool any_stamped = false;
  for (const PoseValue& pose : value.poses)
    any_stamped = any_stamped || pose.stamp.sec != 0 || pose.stamp.nanosec != 0;
  out.space = loop::TrajectorySpace::kPose;
  setStamp(stamp, out);
  out.size = static_cast<int>(value.poses.size());
  const std::int64_t path_ns = stampNanoseconds(value.stamp);
  for (std::size_t p = 0; p < value.poses.size(); ++p) {
    loop::TrajectoryPoint& point = out.points[p];
    point = loop::TrajectoryPoint{};
    const InvalidReason reason = poseTarget(value.poses[p], point.pose);
    if (reason != InvalidReason::kNone) {
      problem = fmt::format("poses[{}].pose: {}", p,
                            reason == InvalidReason::kNotFinite
                                ? "not finite"
                                : "its quaternion is not of unit length (not a rotation)");
      return reason;
    }
    point.t = any_stamped
                  ? 1e-9 * static_cast<double>(stampNanoseconds(value.poses[p].stamp) - path_ns)
                  : static_cast<double>(p + 1) * kPathPointSpacingS;
  }
  return checked(out, model, now, problem);
}

}  // namespace crisp::dds
