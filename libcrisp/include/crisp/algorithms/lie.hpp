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
// Left Jacobian of SO(3): d/dt Exp(phi) = skew(J_l(phi) phi') Exp(phi), so a rotation
// R0 Exp(phi(t)) turns at R0 J_l(phi) phi' (base axes). And its inverse.
Matrix3d so3LeftJacobian(const Vector3d& rotation_vector);
Matrix3d so3LeftJacobianInverse(const Vector3d& rotation_vector);

}  // namespace crisp
