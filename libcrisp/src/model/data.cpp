#include "crisp/model/data.hpp"

#include <stdexcept>

namespace crisp {

Data::Data(const Model& model) {
  const int n = model.dof();
  if (n > kMaxDof) {
    throw std::invalid_argument("model '" + model.name + "' has " + std::to_string(n) +
                                " joints; crisp supports at most " + std::to_string(kMaxDof));
  }
  for (auto& pose : joint_pose) pose = Transform::identity();
  for (auto& pose : joint_placement) pose = Transform::identity();
  for (auto* group : {&motion_subspace, &velocity, &acceleration, &force, &subspace_rate}) {
    for (auto& v : *group) v.setZero();
  }
  mass.fill(0.0);
  composite_mass.fill(0.0);
  for (auto& v : first_moment) v.setZero();
  for (auto& v : composite_first_moment) v.setZero();
  for (auto& m : rotational_inertia) m.setZero();
  for (auto& m : composite_rotational_inertia) m.setZero();
  for (auto& m : composite_coriolis) m.setZero();
  tau = VectorX::Zero(n);
  mass_matrix = MatrixX::Zero(n, n);
  coriolis_matrix = MatrixX::Zero(n, n);
  jacobian = Matrix6X::Zero(6, n);
}

}  // namespace crisp
