#pragma once
// The gains the task and nullspace laws use this tick. Damping left negative means
// critical damping 2 sqrt(k) (unit mass, as in the original). Gains change at run time
// (setParameters, variable stiffness): the current gains then move to the new ones with
// the target filter's factor, so a new stiffness is as smooth as a new target.
#include <algorithm>
#include <cmath>

#include "crisp/control/parameters.hpp"

namespace crisp::control {

inline double resolveDamping(double damping, double stiffness) {
  return damping < 0.0 ? 2.0 * std::sqrt(std::max(stiffness, 0.0)) : damping;
}

struct TaskGains {
  Matrix6 stiffness = Matrix6::Zero();
  Vector6 damping = Vector6::Zero();  // diagonal of Kd
};

struct NullspaceGains {
  VectorX stiffness;
  VectorX damping;
};

// The configured task gains (diagonal or full stiffness, resolved damping).
TaskGains taskGains(const TaskParameters& task);
NullspaceGains nullspaceGains(const NullspaceParameters& nullspace);

// current += alpha (goal - current), stiffness and damping alike.
void blendGains(const TaskGains& goal, double alpha, TaskGains& current);
void blendGains(const NullspaceGains& goal, double alpha, NullspaceGains& current);

}  // namespace crisp::control
