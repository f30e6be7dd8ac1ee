#include "crisp/dds/tick_grid.hpp"

#include <algorithm>

namespace crisp::dds {

TickGrid::TickGrid(double period_s)
    : clock_(period_s), period_ns_(static_cast<std::int64_t>(period_s * 1e9)) {}

void TickGrid::observe(std::uint64_t tick, double wakeup_us, double compute_us,
                       std::int64_t observed_ns) noexcept {
  clock_.observe(tick, wakeup_us, compute_us, observed_ns);
  const std::int64_t origin = clock_.wakeTime(0, 0.0);
  if (stretches_.empty() || origin > stretches_.back().origin_ns) {
    // The first tick seen, or the grid moved later (skipped deadlines): a stretch from here.
    if (stretches_.empty() || origin != stretches_.back().origin_ns) {
      if (stretches_.size() == kMaxStretches) stretches_.pop_front();
      stretches_.push_back({tick, origin});
    }
  } else {
    stretches_.back().origin_ns = origin;  // a tighter bound on this stretch's grid
  }
}

std::int64_t TickGrid::deadline(std::uint64_t tick) const noexcept {
  // The last stretch that began at or before the tick (the first one for a tick before it).
  auto it = std::upper_bound(stretches_.begin(), stretches_.end(), tick,
                             [](std::uint64_t t, const Stretch& s) { return t < s.first_tick; });
  if (it != stretches_.begin()) --it;
  return it->origin_ns + static_cast<std::int64_t>(tick) * period_ns_;
}

double TickGrid::loopTime(std::int64_t monotonic_ns) const noexcept {
  const auto begins = [this](const Stretch& s) {
    return s.origin_ns + static_cast<std::int64_t>(s.first_tick) * period_ns_;
  };
  auto it = std::upper_bound(stretches_.begin(), stretches_.end(), monotonic_ns,
                             [&](std::int64_t t, const Stretch& s) { return t < begins(s); });
  if (it != stretches_.begin()) --it;
  double t = 1e-9 * static_cast<double>(monotonic_ns - it->origin_ns);
  if (std::next(it) != stretches_.end())
    t = std::min(t, 1e-9 * static_cast<double>(
                               static_cast<std::int64_t>(std::next(it)->first_tick) * period_ns_));
  return t;
}

}  // namespace crisp::dds
