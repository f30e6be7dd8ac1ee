#pragma once
// Operational space control (seed paper, "Operational Space Controller"):
// tau_task = J^T Lambda (Kp e - Kd J qd), with the task-space inertia Lambda from M.
// Gravity and Coriolis are compensated in joint space by their own terms.
#include "crisp/model/types.hpp"

namespace crisp::control {

using MatrixX6 = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxDof, 6>;

// What the mass matrix gives the task law and the dynamic nullspace projector; computed
// once per tick, in fixed-capacity storage.
struct TaskSpaceInertia {
  MatrixX mass_cholesky;  // L of M = L L^T (lower triangle)
  MatrixX6 linv_jt;       // L^-1 J^T, so that J M^-1 J^T = (L^-1 J^T)^T (L^-1 J^T)
  Matrix6 lambda;         // (J M^-1 J^T + reg I)^-1
};

// Lambda = (J M^-1 J^T + reg I)^-1: Tikhonov regularization of the inverse task inertia.
// It is exact for reg = 0, bounds Lambda's eigenvalues by 1/reg near singularities (where
// J M^-1 J^T loses rank) and costs one 6x6 Cholesky factorization instead of an SVD.
// reg adds to both the translational (1/kg) and rotational (1/(kg m^2)) blocks.
// Returns false when M or J M^-1 J^T + reg I is not positive definite (reg = 0 at a
// singularity, or a broken model).
bool computeTaskSpaceInertia(const MatrixX& mass_matrix, const Matrix6X& jacobian,
                             double regularization, TaskSpaceInertia& out);

// tau = J^T Lambda wrench.
void operationalSpaceTorque(const Matrix6X& jacobian, const Matrix6& lambda, const Vector6& wrench,
                            VectorX& tau);

}  // namespace crisp::control
