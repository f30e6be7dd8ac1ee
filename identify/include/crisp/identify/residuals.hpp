#pragma once
// What friction must explain: r = tau - RNEA(q, qd, qdd), the measured torque minus the
// rigid-body model's (libcrisp), with qdd from the differentiator.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "crisp/identify/joint_log.hpp"
#include "crisp/model/model.hpp"

namespace crisp::identify {

struct Residuals {
  std::vector<double> t;  // time of each kept sample (s)
  Eigen::MatrixXd qd;     // samples x dof: column j holds joint j's velocities
  Eigen::MatrixXd r;      // samples x dof: measured minus model torque (Nm)
  Eigen::MatrixXd gravity;  // samples x dof: the model's gravity torque g(q), or empty
  std::size_t edge_dropped = 0;  // log samples without a two-sided differentiator window

  std::size_t samples() const { return t.size(); }
};

// window: total width of the differentiator's time window (s); with_gravity: also keep
// g(q) (for the fit's gravity nuisance term).
Residuals inverseDynamicsResiduals(const Model& model, const JointLog& log, double window,
                                   bool with_gravity = true,
                                   const ProgressCallback& progress = {});

}  // namespace crisp::identify
