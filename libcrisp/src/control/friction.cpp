#include "friction.hpp"

#include <cmath>

namespace crisp::control {
namespace {
double sigmoid(double u) { return 1.0 / (1.0 + std::exp(-u)); }
}  // namespace

void frictionTorque(const FrictionParameters& parameters, const VectorX& qd, VectorX& tau) {
  const int n = static_cast<int>(qd.size());
  tau.resize(n);
  for (int i = 0; i < n; ++i) {
    const double fp1 = parameters.fp1[i], fp2 = parameters.fp2[i], fp3 = parameters.fp3[i];
    tau[i] = fp1 * (sigmoid(fp2 * (qd[i] + fp3)) - sigmoid(fp2 * fp3));
  }
  if (parameters.viscous.size() == n) tau += parameters.viscous.cwiseProduct(qd);
  if (parameters.offset.size() == n) tau += parameters.offset;
}

}  // namespace crisp::control
