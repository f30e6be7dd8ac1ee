#include "variable_stiffness.hpp"

namespace crisp::control {

bool variableStiffnessGains(const Vector6& target, const TaskParameters& task,
                            const VariableStiffnessParameters& cap, TaskGains& goal) {
  bool capped = false;
  goal.stiffness.setZero();
  for (int i = 0; i < 6; ++i) {
    const double limit = i < 3 ? cap.max_translational : cap.max_rotational;
    double k = std::max(target[i], 0.0);
    if (k > limit) {
      k = limit;
      capped = true;
    }
    goal.stiffness(i, i) = k;
    goal.damping[i] = resolveDamping(task.damping[i], k);
  }
  return capped;
}

}  // namespace crisp::control
