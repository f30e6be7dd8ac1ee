#include "task_error.hpp"

#include "crisp/algorithms/lie.hpp"

namespace crisp::control {

Vector6 taskError(const Transform& current, const Transform& target, TaskFrame frame) {
  Vector6 e;
  const Vector3d delta = target.translation - current.translation;
  if (frame == TaskFrame::kBase) {
    e.head<3>() = delta;
    e.tail<3>() = so3Log(target.rotation * current.rotation.transpose());
  } else {
    e.head<3>() = current.rotation.transpose() * delta;
    e.tail<3>() = so3Log(current.rotation.transpose() * target.rotation);
  }
  return e;
}

}  // namespace crisp::control
