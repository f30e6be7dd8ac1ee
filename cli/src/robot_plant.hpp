#pragma once
// The MuJoCo plant as a robot preset describes it: what every simulating command (run,
// excite, bench controllers, teleop) starts from before its own options.
#include "crisp/sim/mujoco_plant.hpp"
#include "robot_catalog.hpp"

namespace crisp::cli {

// Period, the firmware's gravity compensation, the robot's true friction (unless
// plant_friction is false or the preset gives none), its rotor inertia and home.
sim::PlantOptions robotPlantOptions(const RobotDescription& robot, const Model& model,
                                    const VectorX& home, double period, bool plant_friction);

}  // namespace crisp::cli
