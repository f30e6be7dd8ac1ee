#include "crisp/loop/control_law.hpp"

namespace crisp::loop {

void ControllerLaw::reset(const control::RobotState& state) { controller_.reset(state); }

bool ControllerLaw::setParameters(const control::ControllerParameters& parameters) noexcept {
  // Parameters reaching the loop were validated by their publisher, so this does not
  // throw in practice; if it does, the running set stays.
  try {
    controller_.setParameters(parameters);
    return true;
  } catch (...) {
    return false;
  }
}

double ControllerLaw::maxDeltaTau() const noexcept {
  return controller_.parameters().max_delta_tau;
}

const control::ControllerOutput& ControllerLaw::update(const control::RobotState& state,
                                                       const control::Targets& targets,
                                                       double dt) noexcept {
  return controller_.update(state, targets, dt);
}

const control::ControllerParameters* ControllerLaw::parameters() const noexcept {
  return controller_.configured() ? &controller_.parameters() : nullptr;
}

}  // namespace crisp::loop
