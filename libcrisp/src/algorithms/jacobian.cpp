#include "crisp/algorithms/algorithms.hpp"
#include "kinematics_pass.hpp"

namespace crisp {

const Matrix6X& frameJacobian(const Model& model, Data& data, ConstVectorRef q, int frame,
                              ReferenceFrame reference) {
  const int n = model.dof();
  const Frame& f = model.frames[frame];
  // Only joints up to the frame's joint move it (serial chain).
  const int last = f.joint;
  detail::jointPoses(model, data, q, last + 1);
  data.frame_pose = last < 0 ? f.placement : data.joint_pose[last] * f.placement;
  data.jacobian.setZero(6, n);
  const Vector3d& origin = data.frame_pose.translation;
  const Matrix3d& rotation = data.frame_pose.rotation;
  for (int i = 0; i <= last; ++i) {
    Vector6 s;
    detail::motionSubspace(model.joints[i], data.joint_pose[i], s);
    if (reference != ReferenceFrame::kWorld) {
      // Velocity of the frame origin instead of the point at the base origin.
      s.head<3>() += s.tail<3>().cross(origin);
      if (reference == ReferenceFrame::kLocal) {
        s.head<3>() = rotation.transpose() * s.head<3>().eval();
        s.tail<3>() = rotation.transpose() * s.tail<3>().eval();
      }
    }
    data.jacobian.col(i) = s;
  }
  return data.jacobian;
}

}  // namespace crisp
