#include "crisp/dds/target_validation.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "crisp/control/controller.hpp"

namespace crisp::dds {
namespace {

template <class Range>
bool allFinite(const Range& values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

const char* invalidReasonName(InvalidReason reason) {
  switch (reason) {
    case InvalidReason::kNone:
      return "none";
    case InvalidReason::kNotFinite:
      return "not_finite";
    case InvalidReason::kBadQuaternion:
      return "bad_quaternion";
    case InvalidReason::kWrongSize:
      return "wrong_size";
    case InvalidReason::kUnknownJoint:
      return "unknown_joint";
    case InvalidReason::kNegativeStiffness:
      return "negative_stiffness";
    case InvalidReason::kWrenchTooLarge:
      return "wrench_too_large";
    case InvalidReason::kJointVelocityTooLarge:
      return "joint_velocity_too_large";
    case InvalidReason::kAsymmetricStiffness:
      return "asymmetric_stiffness";
    case InvalidReason::kGripperOutOfRange:
      return "gripper_out_of_range";
    case InvalidReason::kBadTrajectory:
      return "bad_trajectory";
  }
  return "none";
}

InvalidReason poseTarget(const PoseValue& value, Transform& out) {
  if (!allFinite(value.position) || !allFinite(value.quaternion)) return InvalidReason::kNotFinite;
  const Eigen::Quaterniond q(value.quaternion[3], value.quaternion[0], value.quaternion[1],
                             value.quaternion[2]);
  // Policies send slightly unnormalized quaternions; far from unit it is not a rotation.
  if (std::abs(q.norm() - 1.0) > 0.1) return InvalidReason::kBadQuaternion;
  out.rotation = q.normalized().toRotationMatrix();
  out.translation = Vector3d(value.position[0], value.position[1], value.position[2]);
  return InvalidReason::kNone;
}

InvalidReason jointTarget(const JointStateValue& value, const Model& model, loop::JointTarget& out,
                          const loop::HardLimits& hard) {
  const int n = model.dof();
  const std::size_t size = static_cast<std::size_t>(n);
  if (value.position.size() != size) return InvalidReason::kWrongSize;
  if (!value.velocity.empty() && value.velocity.size() != size) return InvalidReason::kWrongSize;
  if (!value.name.empty() && value.name.size() != size) return InvalidReason::kUnknownJoint;
  if (!allFinite(value.position) || !allFinite(value.velocity)) return InvalidReason::kNotFinite;
  out.q = VectorX::Zero(n);
  out.qd = value.velocity.empty() ? VectorX() : VectorX::Zero(n);
  std::array<bool, kMaxDof> given{};
  for (int i = 0; i < n; ++i) {
    int joint = i;
    if (!value.name.empty()) {
      joint = -1;
      for (int j = 0; j < n; ++j)
        if (model.joints[j].name == value.name[i]) joint = j;
      if (joint < 0 || given[joint]) return InvalidReason::kUnknownJoint;
    }
    given[joint] = true;
    out.q[joint] = value.position[i];
    if (!value.velocity.empty()) out.qd[joint] = value.velocity[i];
  }
  if (!loop::jointVelocityTargetProblem(out.qd, hard, model).empty())
    return InvalidReason::kJointVelocityTooLarge;
  return InvalidReason::kNone;
}

InvalidReason wrenchTarget(const WrenchValue& value, Vector6& out, const loop::HardLimits& hard) {
  if (!allFinite(value.force) || !allFinite(value.torque)) return InvalidReason::kNotFinite;
  out << value.force[0], value.force[1], value.force[2], value.torque[0], value.torque[1],
      value.torque[2];
  if (!loop::wrenchTargetProblem(out, hard).empty()) return InvalidReason::kWrenchTooLarge;
  return InvalidReason::kNone;
}

InvalidReason stiffnessTarget(const ArrayValue& value, Matrix6& out) {
  const std::size_t n = value.data.size();
  if (n != 6 && n != 36) return InvalidReason::kWrongSize;
  if (!allFinite(value.data)) return InvalidReason::kNotFinite;
  Matrix6 stiffness;
  control::stiffnessFromValues(value.data.data(), static_cast<int>(n), stiffness);
  for (int i = 0; i < 6; ++i)
    if (stiffness(i, i) < 0.0) return InvalidReason::kNegativeStiffness;
  if (!control::stiffnessTargetAccepted(stiffness)) return InvalidReason::kAsymmetricStiffness;
  out = stiffness;
  return InvalidReason::kNone;
}

}  // namespace crisp::dds
