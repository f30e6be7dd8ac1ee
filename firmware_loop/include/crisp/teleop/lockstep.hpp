#pragma once
// Keeps two free-running loops (simulators run as fast as possible) at the same simulated
// tick, so that the leader's stream reaches the follower at the simulated rate and not at
// whatever rate the two threads happen to run. Not used in real time: the clock paces both.
//
// Each participant calls arrive() once per tick; it returns when every participant still
// present has finished that tick. A participant that leaves (its loop ended) is no longer
// waited for. Waiting yields the CPU (no lock, no allocation).
#include <array>
#include <atomic>
#include <cstdint>

namespace crisp::teleop {

class Lockstep {
 public:
  static constexpr int kParticipants = 2;
  Lockstep();
  void arrive(int participant) noexcept;
  void leave(int participant) noexcept;

 private:
  std::array<std::atomic<std::uint64_t>, kParticipants> ticks_done_{};
  std::array<std::atomic<bool>, kParticipants> present_{};
};

}  // namespace crisp::teleop
