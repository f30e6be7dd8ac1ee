#pragma once
// Friction compensation (seed paper, "Friction Compensation"; Gaz et al. 2019):
//   tau_f = fp1 (sigmoid(fp2 (qd + fp3)) - sigmoid(fp2 fp3)) + viscous qd + offset,
// sigmoid(u) = 1 / (1 + exp(-u)). The sigmoid instead of a sign function keeps the
// torque smooth through zero velocity. Added to the command, so it acts with the motion.
#include "crisp/control/parameters.hpp"

namespace crisp::control {

// Empty viscous / offset vectors count as zero; fp1..fp3 must have one value per joint.
void frictionTorque(const FrictionParameters& parameters, const VectorX& qd, VectorX& tau);

}  // namespace crisp::control
