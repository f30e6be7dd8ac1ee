#pragma once
// Target watchdog: a target kind that has been received but not refreshed within its
// timeout goes stale once; the loop then holds what was measured at that moment (the
// pose, the joint position) or drops the target (wrench, stiffness) until a fresh one
// arrives. A silent gripper target is held as it is (letting go of an object because a
// policy paused would drop it). A trajectory is fresh until its last point's time; then it is
// a held target like the others. A kind never received, or with a timeout <= 0, never goes stale.
#include <array>
#include <cstdint>

namespace crisp::loop {

enum class TargetKind : std::uint8_t { kPose, kJoint, kWrench, kStiffness, kGripper, kTrajectory };
inline constexpr int kTargetKinds = 6;
// "pose", "joint", "wrench", "stiffness", "gripper", "trajectory"
const char* targetKindName(TargetKind kind) noexcept;

struct WatchdogConfig {
  // Seconds of silence per kind (indexed by TargetKind) before the hold; <= 0: never.
  std::array<double, kTargetKinds> timeout_s = {0.5, 0.5, 0.2, 0.5, 0.5, 0.5};
};

class Watchdog {
 public:
  explicit Watchdog(const WatchdogConfig& config = {}) : config_(config) {}

  // A fresh target of this kind at loop time now (s): tracking resumes.
  void fresh(TargetKind kind, double now) noexcept {
    State& s = state_[index(kind)];
    s.received = true;
    s.holding = false;
    s.last = now;
  }
  // True exactly once, at the tick the kind goes stale.
  bool goesStale(TargetKind kind, double now) noexcept {
    State& s = state_[index(kind)];
    const double timeout = config_.timeout_s[index(kind)];
    if (!s.received || s.holding || timeout <= 0.0 || now - s.last <= timeout) return false;
    s.holding = true;
    ++s.events;
    return true;
  }
  bool holding(TargetKind kind) const noexcept { return state_[index(kind)].holding; }
  bool received(TargetKind kind) const noexcept { return state_[index(kind)].received; }
  std::uint64_t events(TargetKind kind) const noexcept { return state_[index(kind)].events; }

 private:
  struct State {
    bool received = false;
    bool holding = false;
    double last = 0.0;
    std::uint64_t events = 0;
  };
  static constexpr int index(TargetKind kind) noexcept { return static_cast<int>(kind); }

  WatchdogConfig config_;
  std::array<State, kTargetKinds> state_{};
};

}  // namespace crisp::loop
