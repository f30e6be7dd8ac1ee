#pragma once
// Bullet btMultiBody (Featherstone, double precision) built from a crisp Model: an
// independent implementation of the same rigid-body dynamics, for cross-validation.
#include <Eigen/Core>
#include <memory>

#include "crisp/model/model.hpp"

namespace crisp::sim {

class BulletReference {
 public:
  explicit BulletReference(const Model& model);
  ~BulletReference();
  BulletReference(const BulletReference&) = delete;
  BulletReference& operator=(const BulletReference&) = delete;

  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q);
  Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& tau);
  // Derived from the two above: M qdd + (C qd + g).
  Eigen::VectorXd inverseDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd);
  Eigen::VectorXd gravity(const Eigen::VectorXd& q);
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
