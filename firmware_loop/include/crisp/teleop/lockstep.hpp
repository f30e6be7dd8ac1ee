#pragma once
// Runs two free-running loops (simulators run as fast as possible) tick by tick in turn:
// participant 0's tick k, then participant 1's tick k, then participant 0's tick k + 1, and
// so on. The leader's stream then reaches the follower at the simulated rate and not at
// whatever rate the two threads happen to run, and each side sees what the other published
// in its last whole tick (state, contact, targets), never half of a tick in progress: a
// --fast teleoperation is the same run every time. Not used in real time: the clock paces
// both there.
//
// A participant calls takeTurn(tick) at the start of each tick; it says that the
// participant's ticks before `tick` are wholly done (their state published) and returns
// when the participant's turn for `tick` has come. A participant that leaves (its loop
// ended) is no longer waited for. Waiting yields the CPU (no lock, no allocation).
#include <array>
#include <atomic>
#include <cstdint>

namespace crisp::teleop {

class Lockstep {
 public:
  static constexpr int kParticipants = 2;
  Lockstep();
  void takeTurn(int participant, std::uint64_t tick) noexcept;
  void leave(int participant) noexcept;

 private:
  std::array<std::atomic<std::uint64_t>, kParticipants> ticks_done_{};
  std::array<std::atomic<bool>, kParticipants> present_{};
};

}  // namespace crisp::teleop
