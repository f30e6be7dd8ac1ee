#include "crisp/teleop/lockstep.hpp"

#include <thread>

namespace crisp::teleop {

Lockstep::Lockstep() {
  for (auto& present : present_) present.store(true);
}

void Lockstep::takeTurn(int participant, std::uint64_t tick) noexcept {
  ticks_done_[participant].store(tick, std::memory_order_release);
  for (int other = 0; other < kParticipants; ++other) {
    if (other == participant) continue;
    // Those before this one in the turn order go first in every tick; those after it have
    // had their turn of the tick before.
    const std::uint64_t needed = other < participant ? tick + 1 : tick;
    while (present_[other].load(std::memory_order_acquire) &&
           ticks_done_[other].load(std::memory_order_acquire) < needed)
      std::this_thread::yield();  // free-running simulation only: no deadline to miss
  }
}

void Lockstep::leave(int participant) noexcept {
  present_[participant].store(false, std::memory_order_release);
}

}  // namespace crisp::teleop
