#pragma once
// An exciting trajectory as identification practice makes them (Swevers et al.): per
// joint a band-limited Fourier series in velocity,
//   qd_j(t) = sum_k a_jk cos(k w t) + b_jk sin(k w t),   k = 1..harmonics, w = 2 pi f0,
// periodic with period 1/f0, with random coefficients (seeded) scaled so that position,
// velocity and acceleration stay within the given limits over the whole period. The
// coefficients are constrained so that it starts at rest (qd(0) = qdd(0) = 0).
#include <Eigen/Core>
#include <vector>

#include "crisp/model/model.hpp"

namespace crisp::identify {

struct FourierTrajectoryOptions {
  double base_frequency = 0.1;  // Hz: the period is 1 / base_frequency
  int harmonics = 5;
  double velocity_fraction = 0.5;  // of each joint's velocity limit (2 rad/s when not given)
  double acceleration = 5.0;       // rad/s^2, per joint
  double position_margin = 0.1;    // rad kept free inside each position limit
  unsigned seed = 1;
};

class FourierTrajectory {
 public:
  // centre: the joint positions the motion is centred on (e.g. the middle of the limits).
  FourierTrajectory(const Model& model, const Eigen::VectorXd& centre,
                    const FourierTrajectoryOptions& options);

  // q, qd, qdd: dof() values each (any may be null).
  void evaluate(double t, double* q, double* qd, double* qdd) const;
  int dof() const { return static_cast<int>(centre_.size()); }
  double period() const;
  // Largest |qd|, |qdd| and range of q - centre over a period, per joint (after scaling).
  const Eigen::VectorXd& peakVelocity() const { return peak_velocity_; }
  const Eigen::VectorXd& peakAcceleration() const { return peak_acceleration_; }
  const Eigen::VectorXd& peakExcursion() const { return peak_excursion_; }

 private:
  void measurePeaks();

  double omega_;
  Eigen::VectorXd centre_;
  Eigen::MatrixXd a_, b_;  // dof x harmonics
  Eigen::VectorXd peak_velocity_, peak_acceleration_, peak_excursion_;
};

// Middle of each joint's position limits (0 for continuous joints).
Eigen::VectorXd limitCentre(const Model& model);

}  // namespace crisp::identify
