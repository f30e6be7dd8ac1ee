#include "filters.hpp"

namespace crisp::control {

void PoseFilter::reset(const Transform& pose) {
  position_ = pose.translation;
  orientation_ = Eigen::Quaterniond(pose.rotation).normalized();
  pose_ = {orientation_.toRotationMatrix(), position_};
}

const Transform& PoseFilter::update(const Transform& target, double alpha) {
  position_ += alpha * (target.translation - position_);
  // The target's rotation may carry rounding from its sender: its nearest unit quaternion.
  const Eigen::Quaterniond goal = Eigen::Quaterniond(target.rotation).normalized();
  orientation_ = orientation_.slerp(alpha, goal).normalized();
  pose_.translation = position_;
  pose_.rotation = orientation_.toRotationMatrix();
  return pose_;
}

}  // namespace crisp::control
