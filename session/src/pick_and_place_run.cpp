#include "crisp/session/pick_and_place_run.hpp"

#include <cmath>

#include "crisp/control/gripper.hpp"
#include "crisp/session/gripper_summary.hpp"
#include "crisp/session/spec_error.hpp"

namespace crisp::session {
namespace {

Vector3d objectPosition(const loop::TickRecord& r) {
  return {r.object_position[0], r.object_position[1], r.object_position[2]};
}

Transform endEffector(const loop::TickRecord& r) {
  const Eigen::Quaterniond q(r.ee_quaternion[3], r.ee_quaternion[0], r.ee_quaternion[1],
                             r.ee_quaternion[2]);
  return {q.normalized().toRotationMatrix(),
          Vector3d(r.ee_position[0], r.ee_position[1], r.ee_position[2])};
}

}  // namespace

PickAndPlaceSetup pickAndPlaceSetup(const Rig& rig, double rate_hz) {
  const auto gripper = loopGripper(rig);
  if (!gripper)
    throw SpecError(std::string("--demo ") + kPickAndPlaceDemo + ": robot " + rig.robot.name +
                    " has no gripper (a robot preset declares one under gripper:; fr3 and "
                    "panda have the Franka Hand)");
  if (rig.plant == nullptr || !rig.plant->sceneObjects().has_cube)
    throw SpecError(std::string("--demo ") + kPickAndPlaceDemo +
                    ": needs a cube to pick: --scene table-cube on the simulator");
  const sim::SceneObjects& scene = rig.plant->sceneObjects();
  PickAndPlaceSetup setup;
  setup.table_height = scene.table_top_height;
  setup.cube_edge = scene.cube_edge;
  loop::PickAndPlacePlan& plan = setup.plan;
  plan.start = rig.start_pose;
  plan.object = scene.cube_initial;
  plan.up = Vector3d::UnitZ();  // the scene's table is level in the base frame
  plan.place = scene.cube_initial.translation + Vector3d(0.0, kPlaceOffset, 0.0);
  plan.open_opening = gripper->opening_max;
  plan.grasp_force = gripper->force_continuous * 0.6;
  try {
    setup.schedule = loop::pickAndPlaceSchedule(plan, rate_hz, &setup.times);
  } catch (const loop::TargetError& e) {
    throw SpecError(std::string("--demo ") + kPickAndPlaceDemo + ": " + e.what());
  }
  setup.duration_s = setup.times.end + kSettleAfter;
  setup.probe_times = {setup.times.lifted, setup.times.hold_end, setup.duration_s - 0.01};
  return setup;
}

PickAndPlaceReport evaluatePickAndPlace(const PickAndPlaceSetup& setup,
                                        const std::vector<loop::TickRecord>& probes) {
  PickAndPlaceReport report;
  if (probes.size() < 3) {
    report.grasp = "the run ended before the script did";
    return report;
  }
  const loop::TickRecord& lifted = probes[0];
  const loop::TickRecord& hold_end = probes[1];
  const loop::TickRecord& end = probes[2];
  const double half = 0.5 * setup.cube_edge;
  report.grasp = graspName(hold_end.gripper_grasp);
  report.grasp_force_n = hold_end.gripper_force;
  report.lift_m = objectPosition(hold_end).z() - half - setup.table_height;
  // In the hand's frame the cube should not move while it is held up.
  const Transform ee_lifted = endEffector(lifted), ee_end = endEffector(hold_end);
  const Vector3d in_hand_lifted =
      ee_lifted.rotation.transpose() * (objectPosition(lifted) - ee_lifted.translation);
  const Vector3d in_hand_end =
      ee_end.rotation.transpose() * (objectPosition(hold_end) - ee_end.translation);
  report.slip_mm = (in_hand_end - in_hand_lifted).norm() * 1e3;
  report.held = report.grasp == "held" && report.lift_m >= kLiftedAbove;
  const Vector3d final = objectPosition(end);
  report.place_error_m = Vector3d(final - setup.plan.place).head<2>().norm();
  report.final_height_m = final.z() - half - setup.table_height;
  report.placed = report.place_error_m <= kPlacedWithin && std::abs(report.final_height_m) < 0.005;
  report.success = report.held && report.placed;
  return report;
}

}  // namespace crisp::session
