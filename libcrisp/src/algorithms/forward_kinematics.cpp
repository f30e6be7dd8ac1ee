#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp {

void forwardKinematics(const Model& model, Data& data, ConstVectorRef q) {
  detail::jointPoses(model, data, q, model.dof());
}

Transform framePose(const Model& model, const Data& data, int frame) {
  const Frame& f = model.frames[frame];
  if (f.joint < 0) return f.placement;
  return data.joint_pose[f.joint] * f.placement;
}

const Transform& framePose(const Model& model, Data& data, ConstVectorRef q, int frame) {
  forwardKinematics(model, data, q);
  data.frame_pose = framePose(model, static_cast<const Data&>(data), frame);
  return data.frame_pose;
}

}  // namespace crisp
