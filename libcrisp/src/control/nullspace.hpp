#pragma once
// Nullspace control (seed paper, "Null Space Control"): a secondary joint impedance
// projected so that it does not disturb the task.
#include "crisp/control/parameters.hpp"
#include "operational_space.hpp"

namespace crisp::control {

// tau = K (q_t - q) + D (qd_t - qd), per joint (D already resolved, no negative entries).
void secondaryTorque(const VectorX& stiffness, const VectorX& damping, const VectorX& q_target,
                     const VectorX& q, const VectorX& qd_target, const VectorX& qd, VectorX& tau);

// tau <- N tau, without forming N:
//   kinematic: N = I - J^T pinv(J)^T, with the damped pseudo-inverse
//              pinv(J) = J^T (J J^T + reg I)^-1 (reg = nullspace.regularization);
//   dynamic:   N = I - J^T Jbar^T, Jbar = M^-1 J^T Lambda (Lambda of `inertia`, so with
//              operational_space_regularization);
//   none:      N = I.
// `inertia` is needed for the dynamic projector only. Returns false when J J^T + reg I is
// not positive definite (reg = 0 at a singularity).
bool projectNullspace(NullspaceProjector projector, const Matrix6X& jacobian,
                      const TaskSpaceInertia* inertia, double regularization, VectorX& tau);

// Scales tau uniformly so that no joint exceeds max_tau. Unlike clipping each joint, a
// scaled torque stays in the range of N, so the limit does not leak into the task.
void limitNullspaceTorque(double max_tau, VectorX& tau);

}  // namespace crisp::control
