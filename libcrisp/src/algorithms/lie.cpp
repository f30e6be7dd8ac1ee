#include "crisp/algorithms/lie.hpp"

#include <cmath>

namespace crisp {

Matrix3d skew(const Vector3d& v) {
  Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Matrix3d so3Exp(const Vector3d& rotation_vector) {
  const double theta2 = rotation_vector.squaredNorm();
  const double theta = std::sqrt(theta2);
  // Taylor series below 1e-4 rad keep full precision where sin/theta cancels.
  double a, b;
  if (theta < 1e-4) {
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  const Matrix3d k = skew(rotation_vector);
  return Matrix3d::Identity() + a * k + b * k * k;
}

Vector3d so3Log(const Matrix3d& rotation) {
  const double cos_theta = std::clamp((rotation.trace() - 1.0) * 0.5, -1.0, 1.0);
  const double theta = std::acos(cos_theta);
  const Vector3d axis_sin(rotation(2, 1) - rotation(1, 2), rotation(0, 2) - rotation(2, 0),
                          rotation(1, 0) - rotation(0, 1));  // 2 sin(theta) * axis
  if (theta < 1e-4) {
    return (0.5 + theta * theta / 12.0) * axis_sin;
  }
  if (theta < M_PI - 1e-4) {
    return theta / (2.0 * std::sin(theta)) * axis_sin;
  }
  // Near pi the antisymmetric part vanishes: take the axis from R + I = 2 a a^T
  // (largest diagonal for conditioning), with its sign from the small antisymmetric part.
  const Matrix3d outer = (rotation + Matrix3d::Identity()) * 0.5;
  int k = 0;
  outer.diagonal().maxCoeff(&k);
  Vector3d axis = outer.col(k) / std::sqrt(std::max(outer(k, k), 1e-300));
  if (axis.dot(axis_sin) < 0.0) axis = -axis;
  return theta * axis.normalized();
}

// Left Jacobian of SO(3) and its inverse (the translation part of SE(3), a turning reference).
Matrix3d so3LeftJacobian(const Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double b, c;
  if (theta < 1e-4) {
    b = 0.5 - theta2 / 24.0;
    c = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    b = (1.0 - std::cos(theta)) / theta2;
    c = (theta - std::sin(theta)) / (theta2 * theta);
  }
  const Matrix3d k = skew(w);
  return Matrix3d::Identity() + b * k + c * k * k;
}

Matrix3d so3LeftJacobianInverse(const Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const double theta = std::sqrt(theta2);
  double d;
  if (theta < 1e-4) {
    d = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    d = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / theta2;
  }
  const Matrix3d k = skew(w);
  return Matrix3d::Identity() - 0.5 * k + d * k * k;
}

Transform se3Exp(const Vector6& twist) {
  const Vector3d v = twist.head<3>();
  const Vector3d w = twist.tail<3>();
  return {so3Exp(w), so3LeftJacobian(w) * v};
}

Vector6 se3Log(const Transform& transform) {
  const Vector3d w = so3Log(transform.rotation);
  Vector6 twist;
  twist.head<3>() = so3LeftJacobianInverse(w) * transform.translation;
  twist.tail<3>() = w;
  return twist;
}

}  // namespace crisp
