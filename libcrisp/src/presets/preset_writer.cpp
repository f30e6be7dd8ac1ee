// ControllerParameters back to a crisp preset (nested YAML, every field).
#include <charconv>
#include <functional>
#include <sstream>

#include "preset_detail.hpp"

namespace crisp::presets {
namespace {

using control::ControllerParameters;

using detail::kClipAxes;
using detail::kGainAxes;

// Shortest text that reads back as the same double.
std::string number(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  return std::string(text, result.ptr);
}

std::string list(const VectorX& values) {
  std::string text = "[";
  for (int i = 0; i < values.size(); ++i) text += (i ? ", " : "") + number(values[i]);
  return text + "]";
}

const char* boolean(bool value) { return value ? "true" : "false"; }

const char* projectorName(control::NullspaceProjector projector) {
  switch (projector) {
    case control::NullspaceProjector::kKinematic:
      return "kinematic";
    case control::NullspaceProjector::kDynamic:
      return "dynamic";
    case control::NullspaceProjector::kNone:
      return "none";
  }
  return "kinematic";
}

const char* feedbackName(control::FeedbackMode mode) {
  switch (mode) {
    case control::FeedbackMode::kOff:
      return "off";
    case control::FeedbackMode::kJoint:
      return "joint";
    case control::FeedbackMode::kWrench:
      return "wrench";
  }
  return "off";
}

}  // namespace

std::string presetYaml(const ControllerParameters& p, const Model& model) {
  std::ostringstream out;
  out << "# crisp controller preset for " << (model.name.empty() ? "a robot" : model.name)
      << " (crisp-presets(5)); damping -1: critical, 2 sqrt(k)\n";
  out << "task:\n";
  for (int i = 0; i < 6; ++i)
    out << "  k_" << kGainAxes[i] << ": " << number(p.task.stiffness[i]) << "\n";
  for (int i = 0; i < 6; ++i)
    out << "  d_" << kGainAxes[i] << ": " << number(p.task.damping[i]) << "\n";
  out << "  error_clip:\n";
  for (int i = 0; i < 6; ++i)
    out << "    " << kClipAxes[i] << ": " << number(p.task.error_clip[i]) << "\n";
  if (p.task.use_full_stiffness) {
    out << "  stiffness_matrix:\n";
    for (int r = 0; r < 6; ++r)
      out << "    - " << list(p.task.full_stiffness.row(r).transpose()) << "\n";
  }
  out << "limit_error: " << boolean(p.task.limit_error) << "\n";
  out << "use_local_jacobian: " << boolean(p.task.frame == control::TaskFrame::kEndEffector)
      << "\n";
  out << "use_operational_space: " << boolean(p.use_operational_space) << "\n";
  out << "operational_space_regularization: " << number(p.operational_space_regularization) << "\n";
  out << "nullspace:\n";
  out << "  stiffness_vector: " << list(p.nullspace.stiffness) << "\n";
  out << "  damping_vector: " << list(p.nullspace.damping) << "\n";
  out << "  regularization: " << number(p.nullspace.regularization) << "\n";
  out << "  projector_type: " << projectorName(p.nullspace.projector) << "\n";
  out << "  max_tau: " << number(p.nullspace.max_tau) << "\n";
  out << "joint_limit_repulsion:\n";
  out << "  enabled: " << boolean(p.joint_limit_repulsion.enabled) << "\n";
  out << "  safe_range: " << number(p.joint_limit_repulsion.safe_range) << "\n";
  out << "  max_torque: " << number(p.joint_limit_repulsion.max_torque) << "\n";
  out << "use_gravity_compensation: " << boolean(p.use_gravity_compensation) << "\n";
  out << "use_coriolis_compensation: " << boolean(p.use_coriolis_compensation) << "\n";
  out << "use_friction: " << boolean(p.use_friction) << "\n";
  // Per-joint vectors left empty (not given) stay out: the loader keeps its defaults.
  const std::pair<const char*, const VectorX*> friction[] = {{"fp1", &p.friction.fp1},
                                                             {"fp2", &p.friction.fp2},
                                                             {"fp3", &p.friction.fp3},
                                                             {"viscous", &p.friction.viscous},
                                                             {"offset", &p.friction.offset}};
  bool friction_header = false;
  for (const auto& [name, values] : friction) {
    if (values->size() == 0) continue;
    if (!friction_header) out << "friction:\n";
    friction_header = true;
    out << "  " << name << ": " << list(*values) << "\n";
  }
  out << "use_target_wrench: " << boolean(p.use_target_wrench) << "\n";
  out << "filter:\n";
  out << "  target_pose: " << number(p.filter.target_pose) << "\n";
  out << "  q: " << number(p.filter.q) << "\n";
  out << "  dq: " << number(p.filter.dq) << "\n";
  out << "  q_ref: " << number(p.filter.q_ref) << "\n";
  out << "  output_torque: " << number(p.filter.output_torque) << "\n";
  out << "limit_torques: " << boolean(p.limit_torques) << "\n";
  out << "max_delta_tau: " << number(p.max_delta_tau) << "\n";
  if (p.torque_limit.size() > 0) out << "torque_limit: " << list(p.torque_limit) << "\n";
  out << "variable_max_stiffness:\n";
  out << "  translational: " << number(p.variable_max_stiffness.max_translational) << "\n";
  out << "  rotational: " << number(p.variable_max_stiffness.max_rotational) << "\n";
  out << "  cross: " << number(p.variable_max_stiffness.max_cross) << "\n";
  out << "crisp:\n";
  out << "  gain_filter: " << number(p.filter.gains) << "\n";
  out << "  nullspace_clip: "
      << (p.nullspace.clip == control::NullspaceClip::kScale ? "scale" : "per_joint") << "\n";
  out << "  joint_limit_shape: "
      << (p.joint_limit_repulsion.shape == control::JointLimitShape::kQuadratic ? "quadratic"
                                                                                : "linear")
      << "\n";
  out << "  operational_space_inverse: "
      << (p.operational_space_inverse == control::TaskInertiaInverse::kRegularized
              ? "regularized"
              : "damped_pseudo_inverse")
      << "\n";
  out << "  feedforward:\n";
  out << "    enabled: " << boolean(p.feedforward.enabled) << "\n";
  out << "    inertia: " << boolean(p.feedforward.inertia) << "\n";
  out << "    held_target_velocity: " << boolean(p.feedforward.held_target_velocity) << "\n";
  out << "  trajectory:\n";
  out << "    interpolate_timed_targets: " << boolean(p.trajectory.interpolate_timed_targets)
      << "\n";
  out << "    min_lead: " << number(p.trajectory.min_lead) << "\n";
  out << "    max_acceleration: " << number(p.trajectory.max_acceleration) << "\n";
  out << "admittance:\n";
  out << "  enabled: " << boolean(p.admittance.enabled) << "\n";
  for (int i = 0; i < 6; ++i)
    out << "  mass_" << kClipAxes[i] << ": " << number(p.admittance.mass[i]) << "\n";
  for (int i = 0; i < 6; ++i)
    out << "  k_" << kGainAxes[i] << ": " << number(p.admittance.stiffness[i]) << "\n";
  for (int i = 0; i < 6; ++i)
    out << "  d_" << kGainAxes[i] << ": " << number(p.admittance.damping[i]) << "\n";
  out << "feedback:\n";
  out << "  mode: " << feedbackName(p.feedback.mode) << "\n";
  out << "  k_fb: " << number(p.feedback.gain) << "\n";
  out << "  kd: " << number(p.feedback.damping) << "\n";
  out << "  deadband: " << number(p.feedback.deadband) << "\n";
  out << "  max_tau: " << number(p.feedback.max_torque) << "\n";
  return out.str();
}

}  // namespace crisp::presets
