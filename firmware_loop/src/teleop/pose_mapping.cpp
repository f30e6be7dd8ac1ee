#include "crisp/teleop/pose_mapping.hpp"

#include <algorithm>

namespace crisp::teleop {

PoseMapping::PoseMapping(const PoseMappingConfig& config, const Transform& leader_start,
                         const Transform& follower_start)
    : config_(config), leader_start_(leader_start), follower_start_(follower_start) {}

Transform PoseMapping::followerTarget(const Transform& leader_pose) const noexcept {
  Transform target;
  Vector3d offset = config_.scale * (leader_pose.translation - leader_start_.translation);
  for (int i = 0; i < 3; ++i) {
    const double half = config_.box_half_size[i];
    if (half >= 0.0) offset[i] = std::clamp(offset[i], -half, half);
  }
  target.translation = follower_start_.translation + offset;
  // The leader's rotation since its start, in base axes, applied to the follower's start.
  target.rotation =
      leader_pose.rotation * leader_start_.rotation.transpose() * follower_start_.rotation;
  return target;
}

}  // namespace crisp::teleop
