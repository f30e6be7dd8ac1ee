#pragma once
// A backend seen through teleoperation: the robot's own backend, with a hook that runs on
// the loop thread after every read and before every write (the virtual operator, the
// leader-to-follower stream, the follower's contact tap), and optionally a lockstep that
// runs two free-running simulations tick by tick in turn.
#include <cstdint>
#include <string>

#include "crisp/loop/backend.hpp"
#include "crisp/teleop/lockstep.hpp"

namespace crisp::teleop {

class TickHook {
 public:
  virtual ~TickHook() = default;
  // On the loop thread (and once from start(), before the loop thread runs). No heap, no throw.
  virtual void afterRead(const loop::BackendState& state, loop::BackendStatus status) noexcept = 0;
  virtual void beforeWrite(const VectorX& tau) noexcept = 0;
  // On the loop thread once its ticks are over (from the loop's backend stop).
  virtual void stopped() noexcept {}
};

class CoupledBackend final : public loop::Backend {
 public:
  // inner, hook and lockstep (either may be null) must outlive this backend.
  CoupledBackend(loop::Backend& inner, TickHook* hook, Lockstep* lockstep, int participant);

  std::string name() const override { return inner_.name(); }
  int dof() const override { return inner_.dof(); }
  void configure(const loop::BackendState& initial) override { inner_.configure(initial); }
  void activate() override { inner_.activate(); }
  loop::BackendStatus read(loop::BackendState& state) noexcept override;
  loop::BackendStatus write(const VectorX& tau) noexcept override;
  void stop() noexcept override;
  bool freeRunning() const override { return inner_.freeRunning(); }
  std::string lastError() const override { return inner_.lastError(); }
  bool hasGripper() const override { return inner_.hasGripper(); }
  void commandGripper(double force) noexcept override { inner_.commandGripper(force); }

 private:
  loop::Backend& inner_;
  TickHook* hook_;
  Lockstep* lockstep_;
  int participant_;
  std::uint64_t reads_ = 0;
};

}  // namespace crisp::teleop
