#pragma once
// The friction models that are fitted, written once for doubles and Ceres' Jets.
//
//   sigmoid:          tau_f = phi1 (s(phi2 (qd + phi3)) - s(phi2 phi3)),  s(u) = 1/(1+e^-u)
//   sigmoid+viscous:  the same + viscous qd + offset
//
// The sigmoid model is the seed paper's (Gaz et al. 2019); the offset of the second one
// absorbs a torque sensor's bias, which the sigmoid alone can only mimic through phi3.
#include <cmath>
#include <string>

namespace crisp::identify {

enum class FrictionModel { kSigmoid, kSigmoidViscous };

// Parameters of one joint.
struct JointFriction {
  double phi1 = 0.0;     // Nm, > 0 (friction.fp1)
  double phi2 = 0.0;     // s/rad, > 0 (friction.fp2)
  double phi3 = 0.0;     // rad/s (friction.fp3)
  double viscous = 0.0;  // Nm s/rad (friction.viscous)
  double offset = 0.0;   // Nm (friction.offset)

  double torque(double qd) const;
};

inline constexpr int parameterCount(FrictionModel model) {
  return model == FrictionModel::kSigmoid ? 3 : 5;
}
std::string modelName(FrictionModel model);
// "sigmoid" or "sigmoid+viscous"; throws std::invalid_argument otherwise.
FrictionModel parseModelName(const std::string& name);

// Logistic function that neither overflows nor loses its derivative for large |u|.
template <typename T>
T logistic(const T& u) {
  using std::exp;
  if (u >= T(0.0)) return T(1.0) / (T(1.0) + exp(-u));
  const T e = exp(u);
  return e / (T(1.0) + e);
}

// p: phi1, phi2, phi3 (and viscous, offset for kSigmoidViscous).
template <typename T>
T frictionTorque(const T* p, const T& qd, FrictionModel model) {
  T tau = p[0] * (logistic(p[1] * (qd + p[2])) - logistic(p[1] * p[2]));
  if (model == FrictionModel::kSigmoidViscous) tau += p[3] * qd + p[4];
  return tau;
}

inline double JointFriction::torque(double qd) const {
  const double p[5] = {phi1, phi2, phi3, viscous, offset};
  return frictionTorque(p, qd, FrictionModel::kSigmoidViscous);
}

}  // namespace crisp::identify
