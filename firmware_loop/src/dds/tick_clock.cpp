#include "crisp/dds/tick_clock.hpp"

namespace crisp::dds {

void TickClock::observe(std::uint64_t tick, double wakeup_us, double compute_us,
                        std::int64_t observed_ns) noexcept {
  const std::int64_t bound = observed_ns -
                             static_cast<std::int64_t>((wakeup_us + compute_us) * 1e3) -
                             static_cast<std::int64_t>(tick) * period_ns_;
  if (!calibrated_ || bound < origin_ns_ || bound > origin_ns_ + period_ns_ / 2) origin_ns_ = bound;
  calibrated_ = true;
}

std::int64_t TickClock::wakeTime(std::uint64_t tick, double wakeup_us) const noexcept {
  return origin_ns_ + static_cast<std::int64_t>(tick) * period_ns_ +
         static_cast<std::int64_t>(wakeup_us * 1e3);
}

}  // namespace crisp::dds
