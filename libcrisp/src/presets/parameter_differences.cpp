// The fields where two parameter sets differ, named by their preset keys.
#include <functional>

#include "preset_detail.hpp"

namespace crisp::presets {

using control::ControllerParameters;
using detail::kClipAxes;
using detail::kGainAxes;

std::vector<std::string> parameterDifferences(const ControllerParameters& a,
                                              const ControllerParameters& b) {
  // Every field of ControllerParameters, by its preset key: a field added there belongs here.
  using Same = std::function<bool(const ControllerParameters&, const ControllerParameters&)>;
  const auto vector = [](const VectorX& x, const VectorX& y) {
    return x.size() == y.size() && x == y;
  };
  std::vector<std::pair<std::string, Same>> fields;
  for (int i = 0; i < 6; ++i) {
    fields.emplace_back(std::string("task.k_") + kGainAxes[i], [i](auto& x, auto& y) {
      return x.task.stiffness[i] == y.task.stiffness[i];
    });
    fields.emplace_back(std::string("task.d_") + kGainAxes[i],
                        [i](auto& x, auto& y) { return x.task.damping[i] == y.task.damping[i]; });
    fields.emplace_back(std::string("task.error_clip.") + kClipAxes[i], [i](auto& x, auto& y) {
      return x.task.error_clip[i] == y.task.error_clip[i];
    });
    fields.emplace_back(std::string("admittance.mass_") + kClipAxes[i], [i](auto& x, auto& y) {
      return x.admittance.mass[i] == y.admittance.mass[i];
    });
    fields.emplace_back(std::string("admittance.k_") + kGainAxes[i], [i](auto& x, auto& y) {
      return x.admittance.stiffness[i] == y.admittance.stiffness[i];
    });
    fields.emplace_back(std::string("admittance.d_") + kGainAxes[i], [i](auto& x, auto& y) {
      return x.admittance.damping[i] == y.admittance.damping[i];
    });
  }
  fields.emplace_back("task.stiffness_matrix", [](auto& x, auto& y) {
    return x.task.use_full_stiffness == y.task.use_full_stiffness &&
           x.task.full_stiffness == y.task.full_stiffness;
  });
  fields.emplace_back("limit_error",
                      [](auto& x, auto& y) { return x.task.limit_error == y.task.limit_error; });
  fields.emplace_back("use_local_jacobian",
                      [](auto& x, auto& y) { return x.task.frame == y.task.frame; });
  fields.emplace_back("use_operational_space", [](auto& x, auto& y) {
    return x.use_operational_space == y.use_operational_space;
  });
  fields.emplace_back("operational_space_regularization", [](auto& x, auto& y) {
    return x.operational_space_regularization == y.operational_space_regularization;
  });
  fields.emplace_back("nullspace.stiffness_vector", [vector](auto& x, auto& y) {
    return vector(x.nullspace.stiffness, y.nullspace.stiffness);
  });
  fields.emplace_back("nullspace.damping_vector", [vector](auto& x, auto& y) {
    return vector(x.nullspace.damping, y.nullspace.damping);
  });
  fields.emplace_back("nullspace.regularization", [](auto& x, auto& y) {
    return x.nullspace.regularization == y.nullspace.regularization;
  });
  fields.emplace_back("nullspace.projector_type", [](auto& x, auto& y) {
    return x.nullspace.projector == y.nullspace.projector;
  });
  fields.emplace_back("nullspace.max_tau",
                      [](auto& x, auto& y) { return x.nullspace.max_tau == y.nullspace.max_tau; });
  fields.emplace_back("joint_limit_repulsion.enabled", [](auto& x, auto& y) {
    return x.joint_limit_repulsion.enabled == y.joint_limit_repulsion.enabled;
  });
  fields.emplace_back("joint_limit_repulsion.safe_range", [](auto& x, auto& y) {
    return x.joint_limit_repulsion.safe_range == y.joint_limit_repulsion.safe_range;
  });
  fields.emplace_back("joint_limit_repulsion.max_torque", [](auto& x, auto& y) {
    return x.joint_limit_repulsion.max_torque == y.joint_limit_repulsion.max_torque;
  });
  fields.emplace_back("use_gravity_compensation", [](auto& x, auto& y) {
    return x.use_gravity_compensation == y.use_gravity_compensation;
  });
  fields.emplace_back("use_coriolis_compensation", [](auto& x, auto& y) {
    return x.use_coriolis_compensation == y.use_coriolis_compensation;
  });
  fields.emplace_back("use_friction",
                      [](auto& x, auto& y) { return x.use_friction == y.use_friction; });
  fields.emplace_back("friction.fp1", [vector](auto& x, auto& y) {
    return vector(x.friction.fp1, y.friction.fp1);
  });
  fields.emplace_back("friction.fp2", [vector](auto& x, auto& y) {
    return vector(x.friction.fp2, y.friction.fp2);
  });
  fields.emplace_back("friction.fp3", [vector](auto& x, auto& y) {
    return vector(x.friction.fp3, y.friction.fp3);
  });
  fields.emplace_back("friction.viscous", [vector](auto& x, auto& y) {
    return vector(x.friction.viscous, y.friction.viscous);
  });
  fields.emplace_back("friction.offset", [vector](auto& x, auto& y) {
    return vector(x.friction.offset, y.friction.offset);
  });
  fields.emplace_back("use_target_wrench",
                      [](auto& x, auto& y) { return x.use_target_wrench == y.use_target_wrench; });
  fields.emplace_back("filter.target_pose", [](auto& x, auto& y) {
    return x.filter.target_pose == y.filter.target_pose;
  });
  fields.emplace_back("filter.q", [](auto& x, auto& y) { return x.filter.q == y.filter.q; });
  fields.emplace_back("filter.dq", [](auto& x, auto& y) { return x.filter.dq == y.filter.dq; });
  fields.emplace_back("filter.q_ref",
                      [](auto& x, auto& y) { return x.filter.q_ref == y.filter.q_ref; });
  fields.emplace_back("crisp.gain_filter",
                      [](auto& x, auto& y) { return x.filter.gains == y.filter.gains; });
  fields.emplace_back("crisp.nullspace_clip",
                      [](auto& x, auto& y) { return x.nullspace.clip == y.nullspace.clip; });
  fields.emplace_back("crisp.joint_limit_shape", [](auto& x, auto& y) {
    return x.joint_limit_repulsion.shape == y.joint_limit_repulsion.shape;
  });
  fields.emplace_back("crisp.operational_space_inverse", [](auto& x, auto& y) {
    return x.operational_space_inverse == y.operational_space_inverse;
  });
  fields.emplace_back("crisp.feedforward.enabled", [](auto& x, auto& y) {
    return x.feedforward.enabled == y.feedforward.enabled;
  });
  fields.emplace_back("crisp.feedforward.inertia", [](auto& x, auto& y) {
    return x.feedforward.inertia == y.feedforward.inertia;
  });
  fields.emplace_back("crisp.feedforward.held_target_velocity", [](auto& x, auto& y) {
    return x.feedforward.held_target_velocity == y.feedforward.held_target_velocity;
  });
  fields.emplace_back("crisp.trajectory.interpolate_timed_targets", [](auto& x, auto& y) {
    return x.trajectory.interpolate_timed_targets == y.trajectory.interpolate_timed_targets;
  });
  fields.emplace_back("crisp.trajectory.min_lead", [](auto& x, auto& y) {
    return x.trajectory.min_lead == y.trajectory.min_lead;
  });
  fields.emplace_back("crisp.trajectory.max_acceleration", [](auto& x, auto& y) {
    return x.trajectory.max_acceleration == y.trajectory.max_acceleration;
  });
  fields.emplace_back("variable_max_stiffness.cross", [](auto& x, auto& y) {
    return x.variable_max_stiffness.max_cross == y.variable_max_stiffness.max_cross;
  });
  fields.emplace_back("filter.output_torque", [](auto& x, auto& y) {
    return x.filter.output_torque == y.filter.output_torque;
  });
  fields.emplace_back("limit_torques",
                      [](auto& x, auto& y) { return x.limit_torques == y.limit_torques; });
  fields.emplace_back("max_delta_tau",
                      [](auto& x, auto& y) { return x.max_delta_tau == y.max_delta_tau; });
  fields.emplace_back("torque_limit", [vector](auto& x, auto& y) {
    return vector(x.torque_limit, y.torque_limit);
  });
  fields.emplace_back("variable_max_stiffness.translational", [](auto& x, auto& y) {
    return x.variable_max_stiffness.max_translational == y.variable_max_stiffness.max_translational;
  });
  fields.emplace_back("variable_max_stiffness.rotational", [](auto& x, auto& y) {
    return x.variable_max_stiffness.max_rotational == y.variable_max_stiffness.max_rotational;
  });
  fields.emplace_back("admittance.enabled", [](auto& x, auto& y) {
    return x.admittance.enabled == y.admittance.enabled;
  });
  fields.emplace_back("feedback.mode",
                      [](auto& x, auto& y) { return x.feedback.mode == y.feedback.mode; });
  fields.emplace_back("feedback.k_fb",
                      [](auto& x, auto& y) { return x.feedback.gain == y.feedback.gain; });
  fields.emplace_back("feedback.kd",
                      [](auto& x, auto& y) { return x.feedback.damping == y.feedback.damping; });
  fields.emplace_back("feedback.deadband",
                      [](auto& x, auto& y) { return x.feedback.deadband == y.feedback.deadband; });
  fields.emplace_back("feedback.max_tau", [](auto& x, auto& y) {
    return x.feedback.max_torque == y.feedback.max_torque;
  });

  std::vector<std::string> differences;
  for (const auto& [name, same] : fields) {
    if (!same(a, b)) differences.push_back(name);
  }
  return differences;
}

}  // namespace crisp::presets
