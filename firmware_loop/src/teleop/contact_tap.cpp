#include "crisp/teleop/contact_tap.hpp"

namespace crisp::teleop {

void ContactTap::afterRead(const loop::BackendState& state, loop::BackendStatus status) noexcept {
  if (status != loop::BackendStatus::kOk) return;  // keep the last good sample
  const int n = static_cast<int>(state.q.size());
  sample_.dof = n;
  sample_.has_wrench = state.has_wrench;
  sample_.has_external_torque = state.tau_external.size() == n;
  for (int i = 0; i < n && i < kMaxDof; ++i) sample_.q[i] = state.q[i];
  for (int i = 0; i < 6; ++i) sample_.wrench[i] = state.has_wrench ? state.wrench[i] : 0.0;
  for (int i = 0; i < n && i < kMaxDof; ++i)
    sample_.tau_external[i] = i < state.tau_external.size() ? state.tau_external[i] : 0.0;
  mailbox_.store(sample_);
}

}  // namespace crisp::teleop
