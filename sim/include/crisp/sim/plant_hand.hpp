#pragma once
// The virtual operator's hand on a simulated leader: the force it pushes with becomes the
// plant's external wrench at the tool. Header only, for programs that link both the
// teleoperation library and the MuJoCo plant (the sim library itself needs neither side).
#include "crisp/sim/mujoco_plant.hpp"
#include "crisp/teleop/teleop_bridge.hpp"

namespace crisp::sim {

class PlantHand final : public teleop::HandActuator {
 public:
  explicit PlantHand(MujocoPlant& plant) : plant_(plant) {}
  void applyHandWrench(const Vector6& wrench) noexcept override {
    plant_.setExternalWrench(wrench);
  }

 private:
  MujocoPlant& plant_;
};

}  // namespace crisp::sim
