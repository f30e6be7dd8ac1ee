#pragma once
// Exponential filters of the controller (the original's filter.* parameters): on the target
// pose (position EMA, orientation slerp) so that jumps of a 10 Hz policy become smooth
// motions, and on q, qd and the output torque. Factor alpha in (0, 1]: state += alpha
// (input - state); 1 passes the input through.
#include <Eigen/Geometry>

#include "crisp/model/types.hpp"

namespace crisp::control {

inline void exponentialFilter(const VectorX& input, double alpha, VectorX& state) {
  state += alpha * (input - state);
}

// Target pose filter: position p += alpha (p_t - p); orientation slerp(q, q_t, alpha)
// along the shortest arc. The orientation is kept as a unit quaternion, normalized every
// step, so it stays on SO(3) however long it runs.
class PoseFilter {
 public:
  void reset(const Transform& pose);
  const Transform& update(const Transform& target, double alpha);
  const Transform& pose() const { return pose_; }

 private:
  Vector3d position_ = Vector3d::Zero();
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Transform pose_;
};

}  // namespace crisp::control
