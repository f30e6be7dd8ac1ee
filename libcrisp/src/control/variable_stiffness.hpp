#pragma once
// Variable stiffness (the original's target_stiffness topic): a stiffness target (x y z
// rx ry rz) replaces the configured task stiffness at run time, capped by
// variable_max_stiffness. Axes whose configured damping is critical (negative) get
// 2 sqrt(k) of the new stiffness; the others keep their configured damping.
#include "crisp/control/parameters.hpp"
#include "gains.hpp"

namespace crisp::control {

// Returns true when the target exceeded the cap on some axis.
bool variableStiffnessGains(const Vector6& target, const TaskParameters& task,
                            const VariableStiffnessParameters& cap, TaskGains& goal);

}  // namespace crisp::control
