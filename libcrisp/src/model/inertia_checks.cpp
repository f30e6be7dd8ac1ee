#include "inertia_checks.hpp"

#include <Eigen/Eigenvalues>
#include <sstream>

namespace crisp::detail {

std::string inertiaViolation(const Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> solver(inertia);
  const Vector3d moments = solver.eigenvalues();  // ascending
  std::ostringstream out;
  out.precision(6);
  if (!(moments.minCoeff() > 0.0)) {
    out << "inertia tensor is not positive definite (principal moments " << moments[0] << ", "
        << moments[1] << ", " << moments[2] << ")";
    return out.str();
  }
  // Relative slack so a tensor exactly on the boundary (a thin rod) is not refused
  // over round-off.
  const double slack = 1e-12 * moments.sum();
  if (moments[0] + moments[1] < moments[2] - slack) {
    out << "inertia tensor violates the triangle inequality: principal moments " << moments[0]
        << " + " << moments[1] << " < " << moments[2];
    return out.str();
  }
  return {};
}

}  // namespace crisp::detail
