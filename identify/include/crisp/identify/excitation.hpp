#pragma once
// Whether a joint moved enough for its friction to be identified: a sigmoid is only
// determined by data on both sides of zero velocity, beyond its transition, and a fit to
// anything less is meaningless however small its residual.
#include <cstddef>
#include <string>

namespace crisp::identify {

struct ExcitationCriteria {
  double velocity = 0.1;  // rad/s the joint must exceed in both directions
  int reversals = 2;      // direction changes (from beyond +velocity to beyond -velocity)
  double share = 0.02;    // least share of samples beyond +velocity and beyond -velocity
};

struct ExcitationCheck {
  double velocity_min = 0.0;  // rad/s
  double velocity_max = 0.0;
  int reversals = 0;
  double share_positive = 0.0;  // of samples with qd > +velocity
  double share_negative = 0.0;  // of samples with qd < -velocity
  bool excited = false;
  std::string reason;  // why not, when not
};

ExcitationCheck checkExcitation(const double* qd, std::size_t count,
                                const ExcitationCriteria& criteria);

}  // namespace crisp::identify
