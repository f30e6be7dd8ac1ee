#pragma once
// Joint-limit barrier (seed paper, "Joint Barrier"): a repulsive torque inside a safe
// range next to each position limit. The paper's law steps at the edge of the range; this
// one ramps up quadratically from zero (with zero slope) at the edge to max_torque at the
// limit, so entering the range causes no torque step.
#include "crisp/control/parameters.hpp"
#include "crisp/model/model.hpp"

namespace crisp::control {

// Barrier torque of one joint with limits [lower, upper]:
//   upper side, d = q - (upper - range) > 0: -max_torque min(d / range, 1)^2
//   lower side, d = (lower + range) - q > 0: +max_torque min(d / range, 1)^2
// zero elsewhere; constant max_torque beyond a limit. Both sides add when the range
// covers more than half the joint's travel.
double barrierTorque(double q, double lower, double upper, double safe_range, double max_torque);

// Every joint of the model (continuous joints have none). Returns true when a joint is
// inside its safe range.
bool jointLimitBarrier(const Model& model, const JointLimitParameters& parameters, const VectorX& q,
                       VectorX& tau);

}  // namespace crisp::control
