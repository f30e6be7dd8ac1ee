#pragma once
// Exponential and logarithm maps of SO(3) and SE(3).
#include "crisp/model/types.hpp"

namespace crisp {

Matrix3d so3Exp(const Vector3d& rotation_vector);
// Rotation vector of R, |result| in [0, pi].
Vector3d so3Log(const Matrix3d& rotation);
// Twist (linear, angular) to transform.
Transform se3Exp(const Vector6& twist);
Vector6 se3Log(const Transform& transform);
Matrix3d skew(const Vector3d& v);

}  // namespace crisp
