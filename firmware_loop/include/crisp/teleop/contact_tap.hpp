#pragma once
// The follower's side of force feedback: after every read, what the environment exerts on
// the follower (its F/T wrench and external joint torque estimate, with the joint positions
// they were measured at) goes to a latest-value mailbox the teleop bridge reads on the
// leader's thread.
#include <cstdint>

#include "crisp/loop/seqlock.hpp"
#include "crisp/teleop/coupled_backend.hpp"

namespace crisp::teleop {

struct ContactSample {
  std::int32_t dof = 0;
  bool has_wrench = false;
  bool has_external_torque = false;
  double q[kMaxDof] = {};
  double wrench[6] = {};  // environment on the end effector: base axes, about its origin
  double tau_external[kMaxDof] = {};  // environment on the joints (Nm), zero if unknown
};

class ContactTap final : public TickHook {
 public:
  void afterRead(const loop::BackendState& state, loop::BackendStatus status) noexcept override;
  void beforeWrite(const VectorX&) noexcept override {}
  void latest(ContactSample& out) const noexcept { mailbox_.load(out); }

 private:
  ContactSample sample_;
  loop::Seqlock<ContactSample> mailbox_;
};

}  // namespace crisp::teleop
