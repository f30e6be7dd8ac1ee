#include "robot_plant.hpp"

namespace crisp::cli {

sim::PlantOptions robotPlantOptions(const RobotDescription& robot, const Model& model,
                                    const VectorX& home, double period, bool plant_friction) {
  const int n = model.dof();
  const auto vector = [n](const std::vector<double>& v) {
    return VectorX(Eigen::Map<const Eigen::VectorXd>(v.data(), n));
  };
  sim::PlantOptions plant;
  plant.period = period;
  plant.firmware_gravity_compensation = robot.firmware_gravity_compensation;
  plant.friction = plant_friction && !robot.friction_fp1.empty();
  if (plant.friction) {
    plant.true_friction.fp1 = vector(robot.friction_fp1);
    plant.true_friction.fp2 = vector(robot.friction_fp2);
    plant.true_friction.fp3 = vector(robot.friction_fp3);
  }
  if (static_cast<int>(robot.rotor_inertia.size()) == n)
    plant.rotor_inertia = vector(robot.rotor_inertia);
  plant.home = home;
  return plant;
}

}  // namespace crisp::cli
