#pragma once
// MuJoCo 2.2 loaded from a robot's simulator model (MJCF): a second independent
// reference for the dynamics, and the kinematics of the simulator's bodies and sites.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "crisp/model/model.hpp"

struct mjModel_;
struct mjData_;

namespace crisp::sim {

class MujocoReference {
 public:
  // Maps the model's joints to the MJCF's by name and checks masses and inertias
  // agree; throws std::runtime_error naming the file and the mismatch.
  MujocoReference(const std::string& mjcf_path, const Model& model);
  ~MujocoReference();
  MujocoReference(const MujocoReference&) = delete;
  MujocoReference& operator=(const MujocoReference&) = delete;

  Eigen::VectorXd inverseDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd);
  Eigen::VectorXd gravity(const Eigen::VectorXd& q);
  Eigen::VectorXd coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q);
  Eigen::VectorXd forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& tau);
  // Pose (base frame) and 6 x n Jacobian (linear; angular, base axes, at the frame
  // origin) of a body or site with this name.
  Transform framePose(const Eigen::VectorXd& q, const std::string& frame);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(const Eigen::VectorXd& q,
                                                    const std::string& frame);
  bool hasFrame(const std::string& frame) const;

  // Raw access for benchmarks of MuJoCo's own kernels.
  mjModel_* mjModel() const;
  mjData_* mjData() const;
  // Writes q (and qd) into qpos/qvel in MuJoCo's joint order.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
