#include "crisp/loop/target_trajectory.hpp"

#include <cmath>
#include <sstream>

#include "crisp/control/gripper.hpp"

namespace crisp::loop {
namespace {

enum class Problem {
  kNone,
  kEmpty,
  kTooMany,
  kStampNotFinite,
  kStampAhead,
  kTimeNotFinite,
  kTimeNegative,
  kTimeBeyondHorizon,
  kTimeNotIncreasing,
  kPoseNotFinite,
  kRotationNotOrthonormal,
  kJointSize,
  kJointNotFinite,
  kJointBeyondLimit,
  kVelocityNotFinite,
  kVelocitySize,
  kGripperWithoutGripper,
  kGripperRange,
};

struct Finding {
  Problem problem = Problem::kNone;
  int point = -1;
  int joint = -1;
  double value = 0.0;
};

constexpr double kRotationTolerance = 1e-6;  // |R^T R - I|, as the pose targets are checked
constexpr double kGripperSlack = 1e-9;

bool rotationOrthonormal(const Matrix3d& r) noexcept {
  return (r.transpose() * r - Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kRotationTolerance &&
         r.determinant() > 0.0;
}

Finding checkPoint(const TrajectoryPoint& point, TrajectorySpace space, const Model& model,
                   const control::GripperParameters* gripper, int index) noexcept {
  Finding f;
  f.point = index;
  const int n = model.dof();
  if (space == TrajectorySpace::kPose) {
    if (!point.pose.translation.allFinite() || !point.pose.rotation.allFinite()) {
      f.problem = Problem::kPoseNotFinite;
      return f;
    }
    if (!rotationOrthonormal(point.pose.rotation)) {
      f.problem = Problem::kRotationNotOrthonormal;
      return f;
    }
    if (point.has_velocity && !point.twist.allFinite()) {
      f.problem = Problem::kVelocityNotFinite;
      return f;
    }
  } else {
    if (point.q.size() != n) {
      f.problem = Problem::kJointSize;
      f.value = static_cast<double>(point.q.size());
      return f;
    }
    for (int j = 0; j < n; ++j) {
      const JointLimits& limits = model.joints[j].limits;
      f.joint = j;
      f.value = point.q[j];
      if (!std::isfinite(point.q[j])) {
        f.problem = Problem::kJointNotFinite;
        return f;
      }
      if (!limits.continuous && (point.q[j] < limits.lower || point.q[j] > limits.upper)) {
        f.problem = Problem::kJointBeyondLimit;
        return f;
      }
    }
    f.joint = -1;
    if (point.has_velocity) {
      if (point.qd.size() != n) {
        f.problem = Problem::kVelocitySize;
        f.value = static_cast<double>(point.qd.size());
        return f;
      }
      if (!point.qd.allFinite()) {
        f.problem = Problem::kVelocityNotFinite;
        return f;
      }
    }
  }
  if (point.has_gripper) {
    f.value = point.gripper_opening;
    if (gripper == nullptr) {
      f.problem = Problem::kGripperWithoutGripper;
      return f;
    }
    if (!std::isfinite(point.gripper_opening) ||
        point.gripper_opening < gripper->opening_min - kGripperSlack ||
        point.gripper_opening > gripper->opening_max + kGripperSlack) {
      f.problem = Problem::kGripperRange;
      return f;
    }
  }
  return {};
}

Finding findProblem(const TargetTrajectory& trajectory, const Model& model,
                    const control::GripperParameters* gripper, double now) noexcept {
  Finding f;
  if (trajectory.size <= 0) {
    f.problem = Problem::kEmpty;
    return f;
  }
  if (trajectory.size > kMaxTrajectoryPoints) {
    f.problem = Problem::kTooMany;
    f.value = trajectory.size;
    return f;
  }
  if (trajectory.has_stamp) {
    f.value = trajectory.stamp;
    if (!std::isfinite(trajectory.stamp)) {
      f.problem = Problem::kStampNotFinite;
      return f;
    }
    if (now >= 0.0 && trajectory.stamp > now + kMaxStampLeadS) {
      f.problem = Problem::kStampAhead;
      return f;
    }
  }
  for (int i = 0; i < trajectory.size; ++i) {
    const TrajectoryPoint& point = trajectory.points[static_cast<std::size_t>(i)];
    f.point = i;
    f.value = point.t;
    if (!std::isfinite(point.t)) {
      f.problem = Problem::kTimeNotFinite;
      return f;
    }
    if (point.t < 0.0) {
      f.problem = Problem::kTimeNegative;
      return f;
    }
    if (point.t > kMaxTrajectoryHorizonS) {
      f.problem = Problem::kTimeBeyondHorizon;
      return f;
    }
    if (i > 0 && !(point.t > trajectory.points[static_cast<std::size_t>(i - 1)].t)) {
      f.problem = Problem::kTimeNotIncreasing;
      return f;
    }
    const Finding point_finding = checkPoint(point, trajectory.space, model, gripper, i);
    if (point_finding.problem != Problem::kNone) return point_finding;
  }
  return {};
}

std::string describe(const Finding& f, const TargetTrajectory& trajectory, const Model& model,
                     const control::GripperParameters* gripper, double now) {
  std::ostringstream out;
  out.precision(9);
  const auto field = [&](const char* name) { out << "points[" << f.point << "]." << name << ": "; };
  const char* position = trajectory.space == TrajectorySpace::kPose ? "pose" : "q";
  switch (f.problem) {
    case Problem::kNone:
      break;
    case Problem::kEmpty:
      out << "points: a trajectory needs at least one point";
      break;
    case Problem::kTooMany:
      out << "points: " << f.value << " points, at most " << kMaxTrajectoryPoints
          << " fit a trajectory (send the rest in the next one)";
      break;
    case Problem::kStampNotFinite:
      out << "stamp: " << f.value << " is not a finite time";
      break;
    case Problem::kStampAhead:
      out << "stamp: " << f.value << " s is " << (f.value - now)
          << " s ahead of the robot's clock (now " << now << " s); at most " << kMaxStampLeadS
          << " s ahead is taken (stamp with the time of the observation, on the robot's clock)";
      break;
    case Problem::kTimeNotFinite:
      field("t");
      out << f.value << " is not a finite time";
      break;
    case Problem::kTimeNegative:
      field("t");
      out << f.value << " s is before the stamp (times count from it, >= 0)";
      break;
    case Problem::kTimeBeyondHorizon:
      field("t");
      out << f.value << " s is beyond " << kMaxTrajectoryHorizonS << " s after the stamp";
      break;
    case Problem::kTimeNotIncreasing:
      field("t");
      out << f.value << " s is not after the previous point's "
          << trajectory.points[static_cast<std::size_t>(f.point - 1)].t
          << " s (times must increase)";
      break;
    case Problem::kPoseNotFinite:
      field("pose");
      out << "not a finite pose";
      break;
    case Problem::kRotationNotOrthonormal:
      field("pose");
      out << "the orientation is not a rotation (a quaternion far from unit norm?)";
      break;
    case Problem::kJointSize:
      field(position);
      out << f.value << " values where the robot has " << model.dof() << " joints";
      break;
    case Problem::kJointNotFinite:
      field(position);
      out << "joint " << model.joints[f.joint].name << " is not a finite number";
      break;
    case Problem::kJointBeyondLimit: {
      const JointLimits& limits = model.joints[f.joint].limits;
      field(position);
      out << "joint " << model.joints[f.joint].name << " = " << f.value
          << " is outside its limits [" << limits.lower << ", " << limits.upper << "]";
      break;
    }
    case Problem::kVelocitySize:
      field("qd");
      out << f.value << " values where the robot has " << model.dof() << " joints";
      break;
    case Problem::kVelocityNotFinite:
      field(trajectory.space == TrajectorySpace::kPose ? "twist" : "qd");
      out << "not finite";
      break;
    case Problem::kGripperWithoutGripper:
      field("gripper");
      out << "the robot " << model.name << " has no gripper";
      break;
    case Problem::kGripperRange:
      field("gripper");
      out << "opening " << f.value << " m is outside the gripper's range [" << gripper->opening_min
          << ", " << gripper->opening_max << "] m";
      break;
  }
  return out.str();
}

}  // namespace

std::string trajectoryProblem(const TargetTrajectory& trajectory, const Model& model,
                              const control::GripperParameters* gripper, double now) {
  return describe(findProblem(trajectory, model, gripper, now), trajectory, model, gripper, now);
}

bool trajectoryUsable(const TargetTrajectory& trajectory, const Model& model,
                      const control::GripperParameters* gripper, double now) noexcept {
  return findProblem(trajectory, model, gripper, now).problem == Problem::kNone;
}

}  // namespace crisp::loop
