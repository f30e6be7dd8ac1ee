#include "feedforward.hpp"

namespace crisp::control {

TaskReferenceMotion taskReferenceMotion(TaskFrame frame, const Matrix3d& end_effector_rotation,
                                        const Vector6& twist, const Vector6& acceleration) {
  TaskReferenceMotion motion{twist, acceleration};
  if (frame == TaskFrame::kEndEffector) {
    const Matrix3d rt = end_effector_rotation.transpose();
    motion.twist << rt * twist.head<3>(), rt * twist.tail<3>();
    motion.acceleration << rt * acceleration.head<3>(), rt * acceleration.tail<3>();
  }
  return motion;
}

}  // namespace crisp::control
