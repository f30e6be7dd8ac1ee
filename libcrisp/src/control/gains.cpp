#include "gains.hpp"

namespace crisp::control {

TaskGains taskGains(const TaskParameters& task) {
  TaskGains gains;
  if (task.use_full_stiffness) {
    gains.stiffness = task.full_stiffness;
  } else {
    gains.stiffness = task.stiffness.asDiagonal();
  }
  for (int i = 0; i < 6; ++i) {
    gains.damping[i] = resolveDamping(task.damping[i], gains.stiffness(i, i));
  }
  return gains;
}

NullspaceGains nullspaceGains(const NullspaceParameters& nullspace) {
  NullspaceGains gains{nullspace.stiffness, nullspace.damping};
  for (Eigen::Index i = 0; i < gains.damping.size(); ++i) {
    gains.damping[i] = resolveDamping(nullspace.damping[i], nullspace.stiffness[i]);
  }
  return gains;
}

void blendGains(const TaskGains& goal, double alpha, TaskGains& current) {
  current.stiffness += alpha * (goal.stiffness - current.stiffness);
  current.damping += alpha * (goal.damping - current.damping);
}

void blendGains(const NullspaceGains& goal, double alpha, NullspaceGains& current) {
  current.stiffness += alpha * (goal.stiffness - current.stiffness);
  current.damping += alpha * (goal.damping - current.damping);
}

}  // namespace crisp::control
