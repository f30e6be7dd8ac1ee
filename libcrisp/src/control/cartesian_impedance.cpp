#include "cartesian_impedance.hpp"

namespace crisp::control {

void cartesianImpedanceTorque(const Matrix6X& jacobian, const Vector6& wrench, VectorX& tau) {
  tau.noalias() = jacobian.transpose() * wrench;
}

}  // namespace crisp::control
