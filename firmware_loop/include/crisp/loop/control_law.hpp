#pragma once
// What the loop asks for torques each tick: the CRISP controller (ControllerLaw), or a
// test double. One virtual call per tick, like the backend's read and write.
#include "crisp/control/controller.hpp"

namespace crisp::loop {

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // Outside the loop, before the first tick: start filters from this state.
  virtual void reset(const control::RobotState& state) = 0;
  // At a tick boundary, on the loop thread. False when the set is rejected (the previous
  // parameters stay); publishers should validate before publishing.
  virtual bool setParameters(const control::ControllerParameters& parameters) noexcept = 0;
  // Torque-rate limit of the active parameters (Nm per tick, <= 0: none); the safe state
  // is entered at this rate.
  virtual double maxDeltaTau() const noexcept = 0;
  virtual const control::ControllerOutput& update(const control::RobotState& state,
                                                  const control::Targets& targets,
                                                  double dt) noexcept = 0;
  // The active parameters, where the loop takes how to follow trajectories (trajectory.*,
  // feedforward.held_target_velocity); nullptr (a test double): the defaults.
  virtual const control::ControllerParameters* parameters() const noexcept { return nullptr; }
};

// The CRISP controller as the loop's control law.
class ControllerLaw final : public ControlLaw {
 public:
  explicit ControllerLaw(control::Controller& controller) : controller_(controller) {}
  void reset(const control::RobotState& state) override;
  bool setParameters(const control::ControllerParameters& parameters) noexcept override;
  double maxDeltaTau() const noexcept override;
  const control::ControllerOutput& update(const control::RobotState& state,
                                          const control::Targets& targets,
                                          double dt) noexcept override;
  const control::ControllerParameters* parameters() const noexcept override;

 private:
  control::Controller& controller_;
};

}  // namespace crisp::loop
