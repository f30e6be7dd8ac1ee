#pragma once
// Cholesky factorization and solves for the controller's small symmetric positive-definite
// matrices (n <= kMaxDof, and 6 x 6). Plain loops over fixed-capacity storage: at these
// sizes they beat Eigen's blocked triangular solvers, which pack their operands each call.
#include <cmath>

#include <Eigen/Core>

namespace crisp::control {

// A = L L^T, L written over the lower triangle of `a` (the upper one is left as is).
// Returns false when A is not (numerically) positive definite.
template <typename Matrix>
bool choleskyFactor(Matrix& a) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= a(j, k) * a(j, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    a(j, j) = d;
    const double inverse = 1.0 / d;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= a(i, k) * a(j, k);
      a(i, j) = s * inverse;
    }
  }
  return true;
}

// B <- L^-1 B (forward substitution), all columns at once: the row updates of the
// columns are independent, which keeps the pipeline full.
template <typename Factor, typename Rhs>
void forwardSubstituteInPlace(const Factor& l, Rhs& b) {
  const Eigen::Index n = l.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < i; ++k) b.row(i) -= l(i, k) * b.row(k);
    b.row(i) *= 1.0 / l(i, i);
  }
}

// B <- L^-T B (back substitution).
template <typename Factor, typename Rhs>
void backSubstituteInPlace(const Factor& l, Rhs& b) {
  const Eigen::Index n = l.rows();
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    for (Eigen::Index k = i + 1; k < n; ++k) b.row(i) -= l(k, i) * b.row(k);
    b.row(i) *= 1.0 / l(i, i);
  }
}

// Solves L L^T X = B in place of B, with L from choleskyFactor.
template <typename Factor, typename Rhs>
void choleskySolveInPlace(const Factor& l, Rhs& b) {
  forwardSubstituteInPlace(l, b);
  backSubstituteInPlace(l, b);
}

}  // namespace crisp::control
