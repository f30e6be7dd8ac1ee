// Validation and defaults of the controller's parameters. Messages name the parameter as
// the original CRISP controllers do (task.k_pos_x, nullspace.max_tau, ...) and give the
// expected range. Nothing here allocates unless it throws, so setParameters can run on
// the loop thread between ticks.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "crisp/control/controller.hpp"

namespace crisp::control {
namespace {

constexpr const char* kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};
constexpr const char* kStiffnessNames[6] = {"task.k_pos_x", "task.k_pos_y", "task.k_pos_z",
                                            "task.k_rot_x", "task.k_rot_y", "task.k_rot_z"};
constexpr const char* kDampingNames[6] = {"task.d_pos_x", "task.d_pos_y", "task.d_pos_z",
                                          "task.d_rot_x", "task.d_rot_y", "task.d_rot_z"};
constexpr double kMaxGain = 5000.0;  // the original's bound on stiffness and damping
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string rangeText(double low, double high, bool open_low) {
  if (high == kInf) return std::string(open_low ? "> " : ">= ") + number(low);
  return (open_low ? "(" : "[") + number(low) + ", " + number(high) + "]";
}

// `name` already formatted, only on failure.
[[noreturn]] void failRange(const std::string& name, double value, double low, double high,
                            bool open_low) {
  const bool bounded = high != kInf;
  throw ParameterError(name + " must be " + (bounded ? "in " : "") +
                       rangeText(low, high, open_low) + " (got " + number(value) + ")");
}

bool inRange(double value, double low, double high, bool open_low) {
  // NaN fails both comparisons; +inf passes an unbounded range only.
  const bool above = open_low ? value > low : value >= low;
  return above && value <= high && !std::isnan(value);
}

void checkScalar(const char* name, double value, double low, double high, bool open_low = false) {
  if (!inRange(value, low, high, open_low)) failRange(name, value, low, high, open_low);
}

void checkAxis(const char* prefix, int axis, double value, double low, double high,
               bool open_low = false) {
  if (!inRange(value, low, high, open_low)) {
    failRange(std::string(prefix) + kAxes[axis], value, low, high, open_low);
  }
}

void checkFinite(const char* name, double value) {
  if (!std::isfinite(value)) {
    throw ParameterError(std::string(name) + " must be a finite number (got " + number(value) +
                         ")");
  }
}

std::string jointLabel(const char* name, const Model& model, int joint) {
  return std::string(name) + "[" + std::to_string(joint) + "] (" + model.joints[joint].name + ")";
}

// A per-joint vector: size dof (or empty when allowed), entries in range.
void checkJointVector(const char* name, const VectorX& values, const Model& model, double low,
                      double high, bool allow_empty, bool open_low = false) {
  const int n = model.dof();
  if (values.size() == 0 && allow_empty) return;
  if (values.size() != n) {
    throw ParameterError(std::string(name) + " must have " + std::to_string(n) +
                         " values, one per joint of " + model.name + " (got " +
                         std::to_string(values.size()) + ")");
  }
  for (int i = 0; i < n; ++i) {
    if (!inRange(values[i], low, high, open_low)) {
      failRange(jointLabel(name, model, i), values[i], low, high, open_low);
    }
  }
}

void checkFiniteJointVector(const char* name, const VectorX& values, const Model& model,
                            bool allow_empty) {
  checkJointVector(name, values, model, -kInf, kInf, allow_empty);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw ParameterError(jointLabel(name, model, static_cast<int>(i)) +
                           " must be a finite number (got " + number(values[i]) + ")");
    }
  }
}

void checkFilter(const char* name, double value) { checkScalar(name, value, 0.0, 1.0); }

void checkTask(const TaskParameters& task) {
  for (int i = 0; i < 6; ++i) {
    if (!inRange(task.stiffness[i], 0.0, kMaxGain, false)) {
      failRange(kStiffnessNames[i], task.stiffness[i], 0.0, kMaxGain, false);
    }
    if (!inRange(task.damping[i], -1.0, kMaxGain, false)) {
      failRange(kDampingNames[i], task.damping[i], -1.0, kMaxGain, false);
    }
    checkAxis("task.error_clip.", i, task.error_clip[i], 0.0, kInf, true);
  }
  if (task.use_full_stiffness) {
    const Matrix6& k = task.full_stiffness;
    if (!k.allFinite()) throw ParameterError("task.stiffness_matrix must be finite");
    const double scale = std::max(1.0, k.cwiseAbs().maxCoeff());
    if ((k - k.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
      throw ParameterError("task.stiffness_matrix must be symmetric");
    }
    for (int i = 0; i < 6; ++i) {
      if (!inRange(k(i, i), 0.0, kMaxGain, false)) {
        failRange("task.stiffness_matrix diagonal entry " + std::to_string(i), k(i, i), 0.0,
                  kMaxGain, false);
      }
    }
    const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(k, Eigen::EigenvaluesOnly);
    const double smallest = eigen.eigenvalues().minCoeff();
    if (smallest < -1e-9 * scale) {
      throw ParameterError(
          "task.stiffness_matrix must be positive semi-definite (smallest "
          "eigenvalue " +
          number(smallest) + ")");
    }
  }
}

bool isFrankaArm(const Model& model) {
  if (model.dof() != 7) return false;
  for (int i = 0; i < 7; ++i) {
    const std::string& name = model.joints[i].name;
    const std::string suffix = "joint" + std::to_string(i + 1);
    const auto ends_with = [&](const std::string& tail) {
      return name.size() >= tail.size() &&
             name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (!ends_with("fr3_" + suffix) && !ends_with("panda_" + suffix) &&
        !ends_with("fer_" + suffix)) {
      return false;
    }
  }
  return true;
}

}  // namespace

void validateParameters(const ControllerParameters& p, const Model& model) {
  const int n = model.dof();
  if (n <= 0 || n > kMaxDof) {
    throw ParameterError("joints: the controller needs 1 to " + std::to_string(kMaxDof) +
                         " joints (model " + model.name + " has " + std::to_string(n) + ")");
  }
  if (model.end_effector < 0 || model.end_effector >= static_cast<int>(model.frames.size())) {
    throw ParameterError("end_effector_frame: model " + model.name +
                         " has no valid end-effector frame");
  }
  checkTask(p.task);
  checkScalar("operational_space_regularization", p.operational_space_regularization, 0.0, 1.0);

  checkJointVector("nullspace.stiffness", p.nullspace.stiffness, model, 0.0, kMaxGain, false);
  checkJointVector("nullspace.damping", p.nullspace.damping, model, -1.0, kMaxGain, false);
  checkScalar("nullspace.regularization", p.nullspace.regularization, 0.0, 1.0);
  checkScalar("nullspace.max_tau", p.nullspace.max_tau, 0.0, kInf);

  checkScalar("joint_limit_repulsion.safe_range", p.joint_limit_repulsion.safe_range, 0.0, M_PI,
              true);
  checkScalar("joint_limit_repulsion.max_torque", p.joint_limit_repulsion.max_torque, 0.0, 1000.0);

  // Friction vectors must be complete when the term is on; empty is zero otherwise.
  const bool need_friction = p.use_friction;
  checkFiniteJointVector("friction.fp1", p.friction.fp1, model, !need_friction);
  checkJointVector("friction.fp2", p.friction.fp2, model, 0.0, kInf, !need_friction);
  checkFiniteJointVector("friction.fp2", p.friction.fp2, model, !need_friction);
  checkFiniteJointVector("friction.fp3", p.friction.fp3, model, !need_friction);
  checkFiniteJointVector("friction.viscous", p.friction.viscous, model, true);
  checkFiniteJointVector("friction.offset", p.friction.offset, model, true);

  // The original's ranges ([0.1, 1] for filter.target_pose: crisp takes 0, no filtering, too).
  // filter.output_torque 0 would freeze the command at its first value: refused.
  checkFilter("filter.target_pose", p.filter.target_pose);
  checkFilter("filter.q", p.filter.q);
  checkFilter("filter.dq", p.filter.dq);
  checkFilter("filter.q_ref", p.filter.q_ref);
  checkScalar("filter.output_torque", p.filter.output_torque, 0.0, 1.0, true);
  checkFilter("crisp.gain_filter", p.filter.gains);

  checkScalar("crisp.trajectory.min_lead", p.trajectory.min_lead, 0.0, 1.0);
  checkScalar("crisp.trajectory.max_acceleration", p.trajectory.max_acceleration, 0.0, 1000.0,
              true);

  checkFinite("max_delta_tau", p.max_delta_tau);
  if (p.torque_limit.size() > 0) {
    if (p.torque_limit.size() == n) {
      for (int i = 0; i < n; ++i) {
        if (!(p.torque_limit[i] > 0.0)) {
          throw ParameterError(jointLabel("torque_limit", model, i) + " must be > 0 (got " +
                               number(p.torque_limit[i]) +
                               "); the model gives no effort limit for it: set torque_limit");
        }
      }
    } else {
      checkJointVector("torque_limit", p.torque_limit, model, 0.0, kInf, false, true);
    }
  }

  checkScalar("variable_max_stiffness.translational", p.variable_max_stiffness.max_translational,
              0.0, kMaxGain);
  checkScalar("variable_max_stiffness.rotational", p.variable_max_stiffness.max_rotational, 0.0,
              kMaxGain);
  checkScalar("variable_max_stiffness.cross", p.variable_max_stiffness.max_cross, 0.0, kMaxGain);

  if (p.admittance.enabled) {
    for (int i = 0; i < 6; ++i) {
      checkAxis("admittance.mass_", i, p.admittance.mass[i], 0.0, kInf, true);
      checkAxis("admittance.k_", i, p.admittance.stiffness[i], 0.0, kMaxGain);
      checkAxis("admittance.d_", i, p.admittance.damping[i], -1.0, kMaxGain);
    }
  }

  if (p.feedback.mode != FeedbackMode::kOff) {
    checkScalar("feedback.k_fb", p.feedback.gain, 0.0, 100.0);
    checkScalar("feedback.kd", p.feedback.damping, 0.0, 100.0);
    checkScalar("feedback.deadband", p.feedback.deadband, 0.0, kInf);
    checkScalar("feedback.max_tau", p.feedback.max_torque, 0.0, kInf, true);
  }
}

ControllerParameters defaultParameters(const Model& model) {
  const int n = model.dof();
  ControllerParameters p;
  // nullspace.stiffness 1.0 times nullspace.weights.<joint>.value 1.0; damping critical.
  p.nullspace.stiffness = VectorX::Constant(n, 1.0);
  p.nullspace.damping = VectorX::Constant(n, -1.0);
  p.friction.fp1 = VectorX::Zero(n);
  p.friction.fp2 = VectorX::Zero(n);
  p.friction.fp3 = VectorX::Zero(n);
  p.friction.viscous = VectorX::Zero(n);
  p.friction.offset = VectorX::Zero(n);
  if (isFrankaArm(model)) {
    // The original's friction defaults: FR3 / Panda, Gaz et al. 2019, supplementary table I.
    p.friction.fp1 << 0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489;
    p.friction.fp2 << 5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336;
    p.friction.fp3 << 0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526;
  }
  // torque_limit stays empty: the original's law has no clamp (the loop's hard layer holds
  // every joint to its URDF effort whatever the law commands).
  return p;
}

}  // namespace crisp::control
