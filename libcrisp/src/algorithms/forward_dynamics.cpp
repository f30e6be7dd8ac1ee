#include <Eigen/Cholesky>

#include "crisp/algorithms/algorithms.hpp"

namespace crisp {

const VectorX& forwardDynamics(const Model& model, Data& data, ConstVectorRef q, ConstVectorRef qd,
                               ConstVectorRef tau) {
  const int n = model.dof();
  // Bias torques first: rnea with zero acceleration gives C qd + g.
  VectorX zero = VectorX::Zero(n);
  VectorX rhs = tau - rnea(model, data, q, qd, zero);
  crba(model, data, q);
  Eigen::LLT<MatrixX> cholesky(data.mass_matrix);
  data.tau = cholesky.solve(rhs);
  return data.tau;
}

}  // namespace crisp
