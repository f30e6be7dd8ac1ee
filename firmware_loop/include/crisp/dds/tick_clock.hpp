#pragma once
// When a loop tick woke, seen from another thread: the loop ticks on a fixed grid of
// CLOCK_MONOTONIC deadlines, so each observed TickRecord bounds the grid's origin from
// above (it was stored after the tick woke and computed). The smallest bound is the origin;
// a bound a half period later means the loop skipped deadlines (an overrun) and the grid
// moved.
#include <cstdint>

namespace crisp::dds {

class TickClock {
 public:
  explicit TickClock(double period_s) : period_ns_(static_cast<std::int64_t>(period_s * 1e9)) {}

  // A record of tick `tick` (woken wakeup_us late, compute_us to write) read at observed_ns.
  void observe(std::uint64_t tick, double wakeup_us, double compute_us,
               std::int64_t observed_ns) noexcept;
  bool calibrated() const noexcept { return calibrated_; }
  // CLOCK_MONOTONIC time at which tick `tick` woke (its deadline plus its wake-up latency).
  std::int64_t wakeTime(std::uint64_t tick, double wakeup_us) const noexcept;
  // The loop time (TickRecord::t, tick * period) of a CLOCK_MONOTONIC instant: wakeTime's inverse.
  double loopTime(std::int64_t monotonic_ns) const noexcept {
    return 1e-9 * static_cast<double>(monotonic_ns - origin_ns_);
  }

 private:
  std::int64_t period_ns_;
  std::int64_t origin_ns_ = 0;  // deadline of tick 0
  bool calibrated_ = false;
};

}  // namespace crisp::dds
