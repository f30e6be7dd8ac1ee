#pragma once
// The loop's deadline grid over a whole run, seen from another thread: TickClock's origin kept
// for each stretch of ticks between skipped deadlines (the loop moves its grid when it overruns),
// so that a tick long past still maps to the instant it was due, and an instant to the loop
// time of the stretch it fell in. What a reader that pairs ticks with other clocks' stamps needs
// when it looks at the ticks later than they happened (the recorder, behind the loop).
#include <cstdint>
#include <deque>

#include "crisp/dds/tick_clock.hpp"

namespace crisp::dds {

class TickGrid {
 public:
  explicit TickGrid(double period_s);

  // As TickClock::observe.
  void observe(std::uint64_t tick, double wakeup_us, double compute_us,
               std::int64_t observed_ns) noexcept;
  bool calibrated() const noexcept { return !stretches_.empty(); }
  // CLOCK_MONOTONIC instant tick `tick` was due (on the grid of its stretch).
  std::int64_t deadline(std::uint64_t tick) const noexcept;
  // The loop time (tick * period) of a CLOCK_MONOTONIC instant: on the grid of the stretch it
  // fell in, at most the next stretch's first tick's (the time the loop skipped maps to the
  // tick after it), so the map never goes back.
  double loopTime(std::int64_t monotonic_ns) const noexcept;

 private:
  struct Stretch {
    std::uint64_t first_tick = 0;
    std::int64_t origin_ns = 0;  // tick 0's deadline on this stretch's grid
  };
  // The stretches kept (older ones go): hours of a loop that overruns ten times a second.
  static constexpr std::size_t kMaxStretches = 1u << 16;

  TickClock clock_;
  std::int64_t period_ns_;
  std::deque<Stretch> stretches_;
};

}  // namespace crisp::dds
