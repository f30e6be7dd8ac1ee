#pragma once
// Fixed-capacity Eigen types: sized at run time up to kMaxDof, stored inline, so
// the hot path never touches the heap.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace crisp {

inline constexpr int kMaxDof = 12;

using VectorX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
using MatrixX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Rigid transform: rotation then translation, x_parent = rotation * x_child + translation.
struct Transform {
  Matrix3d rotation = Matrix3d::Identity();
  Vector3d translation = Vector3d::Zero();

  Transform operator*(const Transform& child) const {
    return {rotation * child.rotation, translation + rotation * child.translation};
  }
  Vector3d apply(const Vector3d& point) const { return translation + rotation * point; }
  Transform inverse() const {
    Matrix3d rt = rotation.transpose();
    return {rt, -(rt * translation)};
  }
  static Transform identity() { return {}; }
};

}  // namespace crisp
