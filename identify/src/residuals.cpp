#include "crisp/identify/residuals.hpp"

#include <stdexcept>
#include <string>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/identify/differentiator.hpp"
#include "crisp/model/data.hpp"

namespace crisp::identify {

Residuals inverseDynamicsResiduals(const Model& model, const JointLog& log,
                                   const ResidualOptions& options) {
  const bool with_gravity = options.with_gravity;
  const ProgressCallback& progress = options.progress;
  const int n = model.dof();
  if (log.dof != n) {
    throw std::invalid_argument("inverseDynamicsResiduals: the log has " + std::to_string(log.dof) +
                                " joints, the model " + std::to_string(n));
  }
  const LocalQuadraticDifferentiator differentiator(log.t, options.window);
  const std::size_t total = log.samples();
  const auto lag = static_cast<std::ptrdiff_t>(options.torque_lag);
  // Sample i is used when it has an acceleration estimate and a torque sample i + lag.
  auto usable = [&](std::size_t i) {
    const auto paired = static_cast<std::ptrdiff_t>(i) + lag;
    return differentiator.valid(i) && paired >= 0 && paired < static_cast<std::ptrdiff_t>(total);
  };
  std::size_t kept = 0;
  for (std::size_t i = 0; i < total; ++i) kept += usable(i) ? 1 : 0;

  Residuals out;
  out.edge_dropped = total - kept;
  out.t.reserve(kept);
  out.qd.resize(static_cast<Eigen::Index>(kept), n);
  out.r.resize(static_cast<Eigen::Index>(kept), n);
  if (with_gravity) out.gravity.resize(static_cast<Eigen::Index>(kept), n);
  const auto q = log.q(), qd = log.qd(), tau = log.tau();
  Data data(model);
  VectorX qdd(n);
  std::size_t row = 0;
  for (std::size_t i = 0; i < total; ++i) {
    if (progress && (i & 0x3FFF) == 0) progress("inverse dynamics", static_cast<double>(i) / total);
    if (!usable(i)) continue;
    differentiator.derivative(i, qd, qdd.data());
    const auto k = static_cast<Eigen::Index>(i);
    const VectorX& model_tau = rnea(model, data, q.col(k), qd.col(k), qdd);
    const auto r_row = static_cast<Eigen::Index>(row);
    for (int j = 0; j < n; ++j) {
      out.qd(r_row, j) = qd(j, k);
      out.r(r_row, j) = tau(j, k + lag) - model_tau[j];
    }
    if (with_gravity) {
      const VectorX& g = gravity(model, data, q.col(k));  // reuses data.tau: after the copy
      for (int j = 0; j < n; ++j) out.gravity(r_row, j) = g[j];
    }
    out.t.push_back(log.t[i]);
    ++row;
  }
  if (progress) progress("inverse dynamics", 1.0);
  return out;
}

}  // namespace crisp::identify
