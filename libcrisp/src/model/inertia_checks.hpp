#pragma once
// Physical-consistency checks of a rigid body's inertia (private header).
#include <string>

#include "crisp/model/types.hpp"

namespace crisp::detail {

// Empty when the tensor is physically valid, else the rule it breaks:
// symmetric positive definite, principal moments satisfying A + B >= C.
std::string inertiaViolation(const Matrix3d& inertia);

}  // namespace crisp::detail
