#include "crisp/teleop/lockstep.hpp"

#include <thread>

namespace crisp::teleop {

Lockstep::Lockstep() {
  for (auto& present : present_) present.store(true);
}

void Lockstep::arrive(int participant) noexcept {
  const std::uint64_t mine = ticks_done_[participant].fetch_add(1, std::memory_order_acq_rel) + 1;
  for (int other = 0; other < kParticipants; ++other) {
    if (other == participant) continue;
    while (present_[other].load(std::memory_order_acquire) &&
           ticks_done_[other].load(std::memory_order_acquire) < mine)
      std::this_thread::yield();  // free-running simulation only: no deadline to miss
  }
}

void Lockstep::leave(int participant) noexcept {
  present_[participant].store(false, std::memory_order_release);
}

}  // namespace crisp::teleop
