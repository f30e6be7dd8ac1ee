#include "target_wrench.hpp"

namespace crisp::control {

void targetWrenchTorque(const Matrix6X& jacobian, const Vector6& wrench, VectorX& tau) {
  tau.noalias() = jacobian.transpose() * wrench;
}

}  // namespace crisp::control
