#include "crisp/teleop/coupled_backend.hpp"

namespace crisp::teleop {

CoupledBackend::CoupledBackend(loop::Backend& inner, TickHook* hook, Lockstep* lockstep,
                               int participant)
    : inner_(inner), hook_(hook), lockstep_(lockstep), participant_(participant) {}

loop::BackendStatus CoupledBackend::read(loop::BackendState& state) noexcept {
  // The loop's first read is start()'s, on the caller's thread; each one after it begins a
  // tick, and the tick before it is wholly done by then (its state published).
  if (lockstep_ != nullptr && reads_ > 0) lockstep_->takeTurn(participant_, reads_ - 1);
  ++reads_;
  const loop::BackendStatus status = inner_.read(state);
  if (hook_ != nullptr) hook_->afterRead(state, status);
  return status;
}

loop::BackendStatus CoupledBackend::write(const VectorX& tau) noexcept {
  if (hook_ != nullptr) hook_->beforeWrite(tau);
  return inner_.write(tau);
}

void CoupledBackend::stop() noexcept {
  inner_.stop();
  if (hook_ != nullptr) hook_->stopped();
  // The other loop must not wait for ticks this one will never make.
  if (lockstep_ != nullptr) lockstep_->leave(participant_);
}

}  // namespace crisp::teleop
