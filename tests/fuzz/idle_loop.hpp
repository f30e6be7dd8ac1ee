#pragma once
// A control loop that is never started, for feeding its mailboxes: a backend and a control
// law that do nothing, for the FR3's 7 joints, with or without a gripper.
#include <optional>
#include <string>

#include "crisp/control/controller.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/control_loop.hpp"

namespace crisp::fuzz {

class IdleBackend final : public loop::Backend {
 public:
  explicit IdleBackend(bool gripper = false) : gripper_(gripper) {}
  std::string name() const override { return "idle"; }
  bool hasGripper() const override { return gripper_; }
  int dof() const override { return 7; }
  void configure(const loop::BackendState&) override {}
  loop::BackendStatus read(loop::BackendState&) noexcept override {
    return loop::BackendStatus::kOk;
  }
  loop::BackendStatus write(const VectorX&) noexcept override { return loop::BackendStatus::kOk; }
  void stop() noexcept override {}

 private:
  bool gripper_;
};

class IdleLaw final : public loop::ControlLaw {
 public:
  void reset(const control::RobotState&) override {}
  bool setParameters(const control::ControllerParameters&) noexcept override { return true; }
  double maxDeltaTau() const noexcept override { return 0.0; }
  const control::ControllerOutput& update(const control::RobotState&, const control::Targets&,
                                          double) noexcept override {
    return output_;
  }

 private:
  control::ControllerOutput output_;
};

inline loop::LoopConfig idleConfig(const std::optional<control::GripperParameters>& gripper) {
  loop::LoopConfig config;
  config.gripper = gripper;
  return config;
}

struct IdleLoop {
  explicit IdleLoop(const Model& model,
                    const std::optional<control::GripperParameters>& gripper = std::nullopt)
      : backend(gripper.has_value()),
        config(idleConfig(gripper)),
        loop(model, backend, law, config) {}
  IdleBackend backend;
  IdleLaw law;
  loop::LoopConfig config;
  loop::ControlLoop loop;
};

}  // namespace crisp::fuzz
