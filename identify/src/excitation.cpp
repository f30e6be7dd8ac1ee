#include "crisp/identify/excitation.hpp"

#include <fmt/core.h>
#include <algorithm>

namespace crisp::identify {

ExcitationCheck checkExcitation(const double* qd, std::size_t count,
                                const ExcitationCriteria& criteria) {
  ExcitationCheck check;
  if (count == 0) {
    check.reason = "no samples";
    return check;
  }
  const double v = criteria.velocity;
  check.velocity_min = check.velocity_max = qd[0];
  std::size_t positive = 0, negative = 0;
  int side = 0;  // last side beyond the band: +1, -1, or 0 before the first
  for (std::size_t k = 0; k < count; ++k) {
    check.velocity_min = std::min(check.velocity_min, qd[k]);
    check.velocity_max = std::max(check.velocity_max, qd[k]);
    // Hysteresis band [-v, v]: noise around zero does not count as a reversal.
    const int now = qd[k] > v ? 1 : qd[k] < -v ? -1 : 0;
    if (now > 0) ++positive;
    if (now < 0) ++negative;
    if (now != 0 && side != 0 && now != side) ++check.reversals;
    if (now != 0) side = now;
  }
  check.share_positive = static_cast<double>(positive) / count;
  check.share_negative = static_cast<double>(negative) / count;
  if (check.velocity_max <= v || check.velocity_min >= -v) {
    check.reason =
        fmt::format("velocity range [{:.3f}, {:.3f}] rad/s does not reach beyond -{} and +{} rad/s",
                    check.velocity_min, check.velocity_max, v, v);
  } else if (check.reversals < criteria.reversals) {
    check.reason =
        fmt::format("{} direction change{} beyond +-{} rad/s, at least {} needed", check.reversals,
                    check.reversals == 1 ? "" : "s", v, criteria.reversals);
  } else if (std::min(check.share_positive, check.share_negative) < criteria.share) {
    check.reason = fmt::format(
        "only {:.1f} % of samples beyond +{} rad/s and {:.1f} % beyond -{} rad/s, at least "
        "{:.1f} % each needed",
        100 * check.share_positive, v, 100 * check.share_negative, v, 100 * criteria.share);
  } else {
    check.excited = true;
  }
  return check;
}

}  // namespace crisp::identify
