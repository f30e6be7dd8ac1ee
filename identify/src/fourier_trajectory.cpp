#include "crisp/identify/fourier_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace crisp::identify {
namespace {
constexpr int kPeakSamples = 4000;  // per period: peaks of a 5-harmonic series to ~1e-5
}

Eigen::VectorXd limitCentre(const Model& model) {
  Eigen::VectorXd centre(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    const JointLimits& l = model.joints[j].limits;
    centre[j] = l.continuous ? 0.0 : 0.5 * (l.lower + l.upper);
  }
  return centre;
}

FourierTrajectory::FourierTrajectory(const Model& model, const Eigen::VectorXd& centre,
                                     const FourierTrajectoryOptions& options)
    : omega_(2.0 * M_PI * options.base_frequency), centre_(centre) {
  const int n = model.dof();
  const int h = options.harmonics;
  if (centre.size() != n) throw std::invalid_argument("FourierTrajectory: centre needs dof values");
  if (!(options.base_frequency > 0.0) || h < 2)
    throw std::invalid_argument("FourierTrajectory: base frequency > 0 and >= 2 harmonics needed");
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  a_.resize(n, h);
  b_.resize(n, h);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < h; ++k) {
      a_(j, k) = unit(rng);
      b_(j, k) = unit(rng);
    }
    // At rest at t = 0: sum_k a_k = 0 (velocity) and sum_k k b_k = 0 (acceleration).
    a_(j, 0) = -a_.row(j).tail(h - 1).sum();
    double weighted = 0.0;
    for (int k = 1; k < h; ++k) weighted += (k + 1) * b_(j, k);
    b_(j, 0) = -weighted;
  }
  measurePeaks();
  for (int j = 0; j < n; ++j) {
    const JointLimits& l = model.joints[j].limits;
    const double velocity = options.velocity_fraction * (l.velocity > 0.0 ? l.velocity : 2.0);
    double scale =
        std::min(velocity / peak_velocity_[j], options.acceleration / peak_acceleration_[j]);
    if (!l.continuous) {
      const double room =
          std::min(centre[j] - l.lower, l.upper - centre[j]) - options.position_margin;
      if (room <= 0.0) {
        throw std::invalid_argument("FourierTrajectory: the centre of joint " +
                                    std::to_string(j + 1) + " is not inside its limits");
      }
      scale = std::min(scale, room / peak_excursion_[j]);
    }
    a_.row(j) *= scale;
    b_.row(j) *= scale;
  }
  measurePeaks();
}

void FourierTrajectory::evaluate(double t, double* q, double* qd, double* qdd) const {
  const int n = dof();
  for (int j = 0; j < n; ++j) {
    double position = centre_[j], velocity = 0.0, acceleration = 0.0;
    for (int k = 0; k < a_.cols(); ++k) {
      const double w = (k + 1) * omega_;
      const double c = std::cos(w * t), s = std::sin(w * t);
      position += (a_(j, k) * s - b_(j, k) * c) / w;
      velocity += a_(j, k) * c + b_(j, k) * s;
      acceleration += w * (b_(j, k) * c - a_(j, k) * s);
    }
    if (q != nullptr) q[j] = position;
    if (qd != nullptr) qd[j] = velocity;
    if (qdd != nullptr) qdd[j] = acceleration;
  }
}

double FourierTrajectory::period() const { return 2.0 * M_PI / omega_; }

void FourierTrajectory::measurePeaks() {
  const int n = dof();
  peak_velocity_ = peak_acceleration_ = peak_excursion_ = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int i = 0; i < kPeakSamples; ++i) {
    evaluate(period() * i / kPeakSamples, q.data(), qd.data(), qdd.data());
    peak_velocity_ = peak_velocity_.cwiseMax(qd.cwiseAbs());
    peak_acceleration_ = peak_acceleration_.cwiseMax(qdd.cwiseAbs());
    peak_excursion_ = peak_excursion_.cwiseMax((q - centre_).cwiseAbs());
  }
}

}  // namespace crisp::identify
