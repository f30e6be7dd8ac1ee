#pragma once
// Pose mode's map from the leader's end effector to the follower's target: the leader's
// motion since the start (translation scaled, rotation as is, both in base axes) applied to
// the follower's start pose, then kept inside an optional box around that start pose.
// The two bases are taken as aligned (same orientation), as on a teleop bench.
#include "crisp/model/types.hpp"

namespace crisp::teleop {

struct PoseMappingConfig {
  double scale = 1.0;                               // follower metres per leader metre
  Vector3d box_half_size = Vector3d::Constant(-1);  // m around the follower's start; < 0: no box
};

class PoseMapping {
 public:
  PoseMapping(const PoseMappingConfig& config, const Transform& leader_start,
              const Transform& follower_start);
  Transform followerTarget(const Transform& leader_pose) const noexcept;
  const PoseMappingConfig& config() const noexcept { return config_; }

 private:
  PoseMappingConfig config_;
  Transform leader_start_;
  Transform follower_start_;
};

}  // namespace crisp::teleop
