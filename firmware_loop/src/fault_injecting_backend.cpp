#include "crisp/loop/fault_injecting_backend.hpp"

#include <limits>
#include <thread>

#include "crisp/loop/control_loop.hpp"

namespace crisp::loop {

FaultInjectingBackend::FaultInjectingBackend(Backend& inner, const FaultInjectionPlan& plan)
    : inner_(inner), plan_(plan), tau_(VectorX::Zero(inner.dof())) {}

BackendStatus FaultInjectingBackend::read(BackendState& state) noexcept {
  const BackendStatus status = inner_.read(state);
  if (first_read_) {  // ControlLoop::start()'s read, before the first tick
    first_read_ = false;
    return status;
  }
  const std::uint64_t tick = current_tick_++;
  ticks_.store(current_tick_, std::memory_order_release);
  if (hold_tick_.load(std::memory_order_acquire) == tick) {
    held_tick_.store(tick, std::memory_order_release);
    while (!released_.load(std::memory_order_acquire)) std::this_thread::yield();
    released_.store(false, std::memory_order_relaxed);
    held_tick_.store(kNoHold, std::memory_order_release);
  }
  if (!active(tick) || plan_.joint < 0 || plan_.joint >= dof()) return status;
  const auto j = static_cast<Eigen::Index>(plan_.joint);
  switch (plan_.fault) {
    case InjectedFault::kNanPosition:
      if (state.q.size() > j) state.q[j] = std::numeric_limits<double>::quiet_NaN();
      break;
    case InjectedFault::kInfVelocity:
      if (state.qd.size() > j) state.qd[j] = std::numeric_limits<double>::infinity();
      break;
    case InjectedFault::kNanTorque:
      if (state.tau_measured.size() > j)
        state.tau_measured[j] = std::numeric_limits<double>::quiet_NaN();
      break;
    case InjectedFault::kNone:
    case InjectedFault::kJointTorque:
      break;
  }
  return status;
}

BackendStatus FaultInjectingBackend::write(const VectorX& tau) noexcept {
  // The tick whose read() came last; current_tick_ already counts it.
  const std::uint64_t tick = current_tick_ == 0 ? 0 : current_tick_ - 1;
  if (plan_.fault != InjectedFault::kJointTorque || !active(tick) || plan_.joint < 0 ||
      plan_.joint >= dof())
    return inner_.write(tau);
  tau_ = tau;  // same size every tick: no allocation
  tau_[plan_.joint] += plan_.value;
  return inner_.write(tau_);
}

bool FaultInjectingBackend::waitHeld(const ControlLoop& loop, std::uint64_t tick) const noexcept {
  while (held_tick_.load(std::memory_order_acquire) != tick) {
    if (!loop.running()) return false;
    std::this_thread::yield();
  }
  return true;
}

}  // namespace crisp::loop
