// The preset keys: every parameter name (the original CRISP controllers' where one
// exists), its type and range, and where it lands in control::ControllerParameters.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>

#include "preset_detail.hpp"

namespace crisp::presets::detail {
namespace {

using control::ControllerParameters;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;  // lo itself excluded
  const char* unit = "";
};

// Ranges below are the original's where it has them (reference/crisp-controllers.md:
// gains 0..5000, damping -1..5000, nullspace.stiffness 0..500), else the physically
// meaningful ones. Filters as the original means them: a weights the previous value
// (0 = none, 1 = frozen); filter.output_torque weights the new one, and 0 (a command frozen
// at its first value) is refused.
constexpr Range kFilter{0, 1, false, "the weight of the previous value; 0: no filtering"};
constexpr Range kOutputFilter{0, 1, true, "the weight of the new torque; 1: no filtering"};
constexpr Range kRegularization{0, 1, false, ""};

std::string formatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::string withUnit(const Range& range) {
  return *range.unit != '\0' ? std::string(" (") + range.unit + ")" : std::string();
}

std::string describe(const Range& range) {
  std::string text;
  if (std::isfinite(range.lo) && std::isfinite(range.hi)) {
    text = range.lo_open
               ? "a value greater than " + formatNumber(range.lo) + " and at most " +
                     formatNumber(range.hi)
               : "a value from " + formatNumber(range.lo) + " to " + formatNumber(range.hi);
  } else if (std::isfinite(range.lo)) {
    text =
        (range.lo_open ? "a value greater than " : "a value of at least ") + formatNumber(range.lo);
  } else {
    text = "a finite number";
  }
  return text + withUnit(range);
}

std::string kindOf(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "'" + node.Scalar() + "'";
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

std::vector<std::string> jointNames(const Model& model) {
  std::vector<std::string> names;
  for (const Joint& joint : model.joints) names.push_back(joint.name);
  return names;
}

void checkRange(const ApplyState& state, int line, const std::string& label,
                const std::string& text, double value, const Range& range) {
  const bool below = value < range.lo || (range.lo_open && value == range.lo);
  if (!below && value <= range.hi) return;
  const std::string problem =
      value < 0 && range.lo >= 0 ? "must not be negative" : "is out of range";
  fail(state.source, line, label + " = " + text + " " + problem + "; expected " + describe(range));
}

double scalarNumber(const ApplyState& state, const YAML::Node& node, int line,
                    const std::string& label, const Range& range) {
  double value = 0.0;
  bool ok = node.IsScalar();
  if (ok) {
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) {
    fail(state.source, line,
         label + ": expected a number" + withUnit(range) + ", got " + kindOf(node));
  }
  if (!std::isfinite(value)) {
    fail(state.source, line, label + " = " + node.Scalar() + ": expected " + describe(range));
  }
  checkRange(state, line, label, node.Scalar(), value, range);
  return value;
}

double readNumber(const ApplyState& state, const Entry& entry, const Range& range) {
  return scalarNumber(state, entry.value, entry.line, entry.key, range);
}

bool readBool(const ApplyState& state, const Entry& entry) {
  bool ok = entry.value.IsScalar();
  bool value = false;
  if (ok) {
    try {
      value = entry.value.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) {
    fail(state.source, entry.line,
         entry.key + ": expected true or false, got " + kindOf(entry.value));
  }
  return value;
}

std::string readString(const ApplyState& state, const Entry& entry, const char* expected) {
  if (!entry.value.IsScalar()) {
    fail(state.source, entry.line,
         entry.key + ": expected " + expected + ", got " + kindOf(entry.value));
  }
  return entry.value.Scalar();
}

template <typename Enum>
Enum readChoice(const ApplyState& state, const Entry& entry,
                const std::vector<std::pair<std::string, Enum>>& choices) {
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) names.push_back(name);
  const std::string text = readString(state, entry, ("one of " + joinNames(names)).c_str());
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
  }
  const std::string suggestion = closestKey(text, names);
  fail(state.source, entry.line,
       entry.key + " = '" + text + "' is not one of " + joinNames(names) +
           (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
}

// A list of one number per joint, each within range (or within its joint's bound).
VectorX readJointVector(const ApplyState& state, const Entry& entry, const Range& range,
                        const std::function<Range(int joint)>& joint_range = nullptr) {
  const int n = state.model.dof();
  const std::vector<std::string> names = jointNames(state.model);
  if (!entry.value.IsSequence()) {
    fail(state.source, entry.line,
         entry.key + ": expected a list of " + std::to_string(n) + " numbers, one per joint (" +
             joinNames(names) + "), got " + kindOf(entry.value));
  }
  if (static_cast<int>(entry.value.size()) != n) {
    fail(state.source, entry.line,
         entry.key + " has " + std::to_string(entry.value.size()) + " values; expected " +
             std::to_string(n) + ", one per joint (" + joinNames(names) + ")");
  }
  VectorX values(n);
  for (int i = 0; i < n; ++i) {
    const YAML::Node element = entry.value[i];
    const int line = element.Mark().line >= 0 ? element.Mark().line + 1 : entry.line;
    const std::string label = entry.key + "[" + std::to_string(i) + "] (" + names[i] + ")";
    values[i] = scalarNumber(state, element, line, label, joint_range ? joint_range(i) : range);
  }
  return values;
}

// The original applies an explicit damping only when it is > 0; otherwise 2 sqrt(k).
// crisp stores critical damping as a negative entry.
double criticalWhenNotPositive(double damping) { return damping > 0.0 ? damping : -1.0; }

struct KeySpec {
  std::string name;
  std::function<void(ApplyState&, const Entry&)> apply;
};

using DoubleField = std::function<double&(ControllerParameters&)>;
using BoolField = std::function<bool&(ControllerParameters&)>;
using VectorField = std::function<VectorX&(ControllerParameters&)>;

KeySpec number(std::string name, Range range, DoubleField field) {
  return {std::move(name), [range, field](ApplyState& state, const Entry& entry) {
            field(state.parameters) = readNumber(state, entry, range);
          }};
}

KeySpec damping(std::string name, Range range, DoubleField field) {
  return {std::move(name), [range, field](ApplyState& state, const Entry& entry) {
            field(state.parameters) = criticalWhenNotPositive(readNumber(state, entry, range));
          }};
}

KeySpec flag(std::string name, BoolField field) {
  return {std::move(name), [field](ApplyState& state, const Entry& entry) {
            field(state.parameters) = readBool(state, entry);
          }};
}

KeySpec jointVector(std::string name, Range range, VectorField field) {
  return {std::move(name), [range, field](ApplyState& state, const Entry& entry) {
            field(state.parameters) = readJointVector(state, entry, range);
          }};
}

void applyStiffnessMatrix(ApplyState& state, const Entry& entry) {
  // 36 numbers row-major, or 6 rows of 6; an empty list goes back to the diagonal gains.
  const YAML::Node& value = entry.value;
  if (value.IsSequence() && value.size() == 0) {
    state.parameters.task.use_full_stiffness = false;
    state.parameters.task.full_stiffness.setZero();
    return;
  }
  std::vector<std::pair<YAML::Node, std::string>> elements;
  if (value.IsSequence() && value.size() == 36) {
    for (int i = 0; i < 36; ++i) elements.emplace_back(value[i], std::to_string(i));
  } else if (value.IsSequence() && value.size() == 6) {
    for (int r = 0; r < 6; ++r) {
      if (!value[r].IsSequence() || value[r].size() != 6) {
        fail(state.source, entry.line,
             entry.key + ": row " + std::to_string(r) + " must be a list of 6 numbers, got " +
                 kindOf(value[r]));
      }
      for (int c = 0; c < 6; ++c)
        elements.emplace_back(value[r][c], std::to_string(r) + "][" + std::to_string(c));
    }
  } else {
    fail(state.source, entry.line,
         entry.key +
             ": expected 36 numbers (row-major 6x6, N/m, N/rad, Nm/rad) or 6 rows of 6, got " +
             (value.IsSequence() ? std::to_string(value.size()) + " values" : kindOf(value)));
  }
  Matrix6 k;
  for (int i = 0; i < 36; ++i) {
    k(i / 6, i % 6) = scalarNumber(state, elements[i].first, entry.line,
                                   entry.key + "[" + elements[i].second + "]", Range{});
  }
  const double scale = std::max(1.0, k.cwiseAbs().maxCoeff());
  if ((k - k.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    fail(state.source, entry.line, entry.key + " must be symmetric");
  }
  const double smallest = Eigen::SelfAdjointEigenSolver<Matrix6>(k).eigenvalues().minCoeff();
  if (smallest < -1e-9 * scale) {
    fail(state.source, entry.line,
         entry.key + " must be positive semi-definite (its smallest eigenvalue is " +
             formatNumber(smallest) + ")");
  }
  state.parameters.task.use_full_stiffness = true;
  state.parameters.task.full_stiffness = k;
}

// nullspace.weights.<joint>.value: the joint as written, with the prefix removed.
constexpr const char* kWeightsPrefix = "nullspace.weights.";
constexpr const char* kWeightsSuffix = ".value";
constexpr Range kWeight{0, 1000, false, ""};

bool isWeightKey(const std::string& key) {
  const std::string prefix = kWeightsPrefix, suffix = kWeightsSuffix;
  return key.size() > prefix.size() + suffix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
         key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void applyWeight(ApplyState& state, const Entry& entry) {
  const std::string prefix = kWeightsPrefix, suffix = kWeightsSuffix;
  const std::string written =
      entry.key.substr(prefix.size(), entry.key.size() - prefix.size() - suffix.size());
  const std::vector<std::string> names = jointNames(state.model);
  const std::string joint = modelName(state, written, names);
  const auto found = std::find(names.begin(), names.end(), joint);
  if (found == names.end()) {
    const std::string detected = prefixOn(written, names);
    const std::string suggestion = detected.empty() ? closestKey(joint, names) : "";
    failNames(state, entry.line,
              entry.key + ": the robot has no joint '" + joint + "'" +
                  (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?") +
                  " (joints: " + joinNames(names) + ")",
              detected);
  }
  state.terms.weights[found - names.begin()] = readNumber(state, entry, kWeight);
  state.terms_changed = true;
}

// The prefix every written joint carries on the model's joint at its place, or "".
std::string commonPrefix(const std::vector<std::string>& written,
                         const std::vector<std::string>& names) {
  if (written.size() != names.size() || written.empty()) return "";
  const std::string prefix = prefixOn(written.front(), {names.front()});
  for (std::size_t i = 0; i < written.size(); ++i) {
    if (prefix.empty() || written[i] != prefix + names[i]) return "";
  }
  return prefix;
}

// joints, end_effector_frame, base_frame: the robot the file was written for.
void checkJoints(ApplyState& state, const Entry& entry) {
  const std::vector<std::string> names = jointNames(state.model);
  std::vector<std::string> written, mapped;
  if (entry.value.IsSequence()) {
    for (const auto& item : entry.value) {
      written.push_back(item.IsScalar() ? item.Scalar() : "?");
      mapped.push_back(modelName(state, written.back(), names));
    }
  }
  if (!entry.value.IsSequence() || mapped != names) {
    failNames(state, entry.line,
              "joints [" + joinNames(mapped) + "] are not the robot's joints [" + joinNames(names) +
                  "]" +
                  (state.joint_prefix.empty()
                       ? ""
                       : " (after removing the prefix '" + state.joint_prefix + "')"),
              commonPrefix(written, names));
  }
}

void checkFrame(ApplyState& state, const Entry& entry, const std::string& expected,
                bool empty_allowed) {
  const std::string written = readString(state, entry, "a frame name");
  if (written.empty() && empty_allowed) return;
  const std::string frame = modelName(state, written, {expected});
  if (frame != expected) {
    failNames(state, entry.line,
              entry.key + " '" + written + "' is not the robot model's " + entry.key + " '" +
                  expected + "'; build the model for that frame or fix the file",
              prefixOn(written, {expected}));
  }
}

std::vector<KeySpec> buildKeyTable() {
  std::vector<KeySpec> keys;
  for (int i = 0; i < 6; ++i) {
    const bool rotation = i >= 3;
    const std::string axis = kGainAxes[i];
    keys.push_back(number("task.k_" + axis, Range{0, 5000, false, rotation ? "Nm/rad" : "N/m"},
                          [i](ControllerParameters& p) -> double& { return p.task.stiffness[i]; }));
    keys.push_back(damping("task.d_" + axis,
                           Range{-1, 5000, false, rotation ? "Nm s/rad" : "N s/m"},
                           [i](ControllerParameters& p) -> double& { return p.task.damping[i]; }));
    keys.push_back(
        number("task.error_clip." + std::string(kClipAxes[i]),
               Range{0, kInf, true, rotation ? "rad" : "m"},
               [i](ControllerParameters& p) -> double& { return p.task.error_clip[i]; }));
    keys.push_back(
        number("admittance.k_" + axis, Range{0, 5000, false, rotation ? "Nm/rad" : "N/m"},
               [i](ControllerParameters& p) -> double& { return p.admittance.stiffness[i]; }));
    keys.push_back(
        damping("admittance.d_" + axis, Range{-1, 5000, false, rotation ? "Nm s/rad" : "N s/m"},
                [i](ControllerParameters& p) -> double& { return p.admittance.damping[i]; }));
    keys.push_back(
        number("admittance.mass_" + std::string(kClipAxes[i]),
               Range{0, 1000, true, rotation ? "kg m^2" : "kg"},
               [i](ControllerParameters& p) -> double& { return p.admittance.mass[i]; }));
  }
  keys.push_back({"task.stiffness_matrix", applyStiffnessMatrix});
  keys.push_back(
      flag("limit_error", [](ControllerParameters& p) -> bool& { return p.task.limit_error; }));
  keys.push_back({"use_local_jacobian", [](ApplyState& state, const Entry& entry) {
                    state.parameters.task.frame = readBool(state, entry)
                                                      ? control::TaskFrame::kEndEffector
                                                      : control::TaskFrame::kBase;
                  }});
  keys.push_back(flag("use_operational_space",
                      [](ControllerParameters& p) -> bool& { return p.use_operational_space; }));
  keys.push_back(number(
      "operational_space_regularization", kRegularization,
      [](ControllerParameters& p) -> double& { return p.operational_space_regularization; }));

  // Nullspace: the original's scalar terms and weights, or crisp's per-joint vectors.
  keys.push_back(
      {"nullspace.stiffness", [](ApplyState& state, const Entry& entry) {
         state.terms.stiffness = readNumber(state, entry, Range{0, 500, false, "Nm/rad"});
         state.terms_changed = true;
       }});
  keys.push_back({"nullspace.damping", [](ApplyState& state, const Entry& entry) {
                    state.terms.damping = criticalWhenNotPositive(
                        readNumber(state, entry, Range{-1, 5000, false, "Nm s/rad"}));
                    state.terms_changed = true;
                  }});
  keys.push_back({"nullspace.weights", [](ApplyState& state, const Entry& entry) {
                    // The original's first versions: a plain list, one weight per joint.
                    const VectorX weights = readJointVector(state, entry, kWeight);
                    state.terms.weights.assign(weights.data(), weights.data() + weights.size());
                    state.terms_changed = true;
                  }});
  keys.push_back({"nullspace.stiffness_vector", [](ApplyState& state, const Entry& entry) {
                    state.parameters.nullspace.stiffness =
                        readJointVector(state, entry, Range{0, 5000, false, "Nm/rad"});
                    state.stiffness_vector_given = true;
                  }});
  keys.push_back({"nullspace.damping_vector", [](ApplyState& state, const Entry& entry) {
                    VectorX d = readJointVector(state, entry, Range{-1, 5000, false, "Nm s/rad"});
                    for (int i = 0; i < d.size(); ++i) d[i] = criticalWhenNotPositive(d[i]);
                    state.parameters.nullspace.damping = d;
                    state.damping_vector_given = true;
                  }});
  keys.push_back(
      number("nullspace.regularization", kRegularization,
             [](ControllerParameters& p) -> double& { return p.nullspace.regularization; }));
  keys.push_back({"nullspace.projector_type", [](ApplyState& state, const Entry& entry) {
                    using control::NullspaceProjector;
                    state.parameters.nullspace.projector = readChoice<NullspaceProjector>(
                        state, entry,
                        {{"kinematic", NullspaceProjector::kKinematic},
                         {"dynamic", NullspaceProjector::kDynamic},
                         {"none", NullspaceProjector::kNone}});
                  }});
  keys.push_back(number("nullspace.max_tau", Range{0, 1000, false, "Nm"},
                        [](ControllerParameters& p) -> double& { return p.nullspace.max_tau; }));

  keys.push_back(flag("joint_limit_repulsion.enabled", [](ControllerParameters& p) -> bool& {
    return p.joint_limit_repulsion.enabled;
  }));
  keys.push_back(number(
      "joint_limit_repulsion.safe_range", Range{0, M_PI, true, "rad"},
      [](ControllerParameters& p) -> double& { return p.joint_limit_repulsion.safe_range; }));
  keys.push_back(number(
      "joint_limit_repulsion.max_torque", Range{0, 1000, false, "Nm"},
      [](ControllerParameters& p) -> double& { return p.joint_limit_repulsion.max_torque; }));

  keys.push_back(flag("use_gravity_compensation",
                      [](ControllerParameters& p) -> bool& { return p.use_gravity_compensation; }));
  keys.push_back(flag("use_coriolis_compensation", [](ControllerParameters& p) -> bool& {
    return p.use_coriolis_compensation;
  }));
  keys.push_back(
      flag("use_friction", [](ControllerParameters& p) -> bool& { return p.use_friction; }));
  keys.push_back(jointVector("friction.fp1", Range{0, 1000, false, "Nm"},
                             [](ControllerParameters& p) -> VectorX& { return p.friction.fp1; }));
  keys.push_back(jointVector("friction.fp2", Range{0, 10000, false, "s/rad"},
                             [](ControllerParameters& p) -> VectorX& { return p.friction.fp2; }));
  keys.push_back(jointVector("friction.fp3", Range{-100, 100, false, "rad/s"},
                             [](ControllerParameters& p) -> VectorX& { return p.friction.fp3; }));
  keys.push_back(
      jointVector("friction.viscous", Range{0, 1000, false, "Nm s/rad"},
                  [](ControllerParameters& p) -> VectorX& { return p.friction.viscous; }));
  keys.push_back(
      jointVector("friction.offset", Range{-1000, 1000, false, "Nm"},
                  [](ControllerParameters& p) -> VectorX& { return p.friction.offset; }));
  keys.push_back(flag("use_target_wrench",
                      [](ControllerParameters& p) -> bool& { return p.use_target_wrench; }));

  keys.push_back(number("filter.target_pose", kFilter,
                        [](ControllerParameters& p) -> double& { return p.filter.target_pose; }));
  keys.push_back(
      number("filter.q", kFilter, [](ControllerParameters& p) -> double& { return p.filter.q; }));
  keys.push_back(
      number("filter.dq", kFilter, [](ControllerParameters& p) -> double& { return p.filter.dq; }));
  keys.push_back(number("filter.q_ref", kFilter,
                        [](ControllerParameters& p) -> double& { return p.filter.q_ref; }));
  keys.push_back(number("filter.output_torque", kOutputFilter,
                        [](ControllerParameters& p) -> double& { return p.filter.output_torque; }));

  // crisp's extensions of the original's law (crisp-presets(5)); off unless a file asks.
  keys.push_back(number("crisp.gain_filter", kFilter,
                        [](ControllerParameters& p) -> double& { return p.filter.gains; }));
  keys.push_back({"crisp.limit_to_effort", [](ApplyState& state, const Entry& entry) {
                    // The law itself clamps to the model's effort limits (so that its rate
                    // limiter does not wind up beyond them); false: no clamp, as the original.
                    VectorX& limit = state.parameters.torque_limit;
                    if (!readBool(state, entry)) {
                      limit.resize(0);
                      return;
                    }
                    limit.resize(state.model.dof());
                    for (int i = 0; i < state.model.dof(); ++i)
                      limit[i] = state.model.joints[i].limits.effort;
                  }});
  keys.push_back({"crisp.nullspace_clip", [](ApplyState& state, const Entry& entry) {
                    using control::NullspaceClip;
                    state.parameters.nullspace.clip =
                        readChoice<NullspaceClip>(state, entry,
                                                  {{"per_joint", NullspaceClip::kPerJoint},
                                                   {"scale", NullspaceClip::kScale}});
                  }});
  keys.push_back({"crisp.joint_limit_shape", [](ApplyState& state, const Entry& entry) {
                    using control::JointLimitShape;
                    state.parameters.joint_limit_repulsion.shape =
                        readChoice<JointLimitShape>(state, entry,
                                                    {{"linear", JointLimitShape::kLinear},
                                                     {"quadratic", JointLimitShape::kQuadratic}});
                  }});
  keys.push_back({"crisp.operational_space_inverse", [](ApplyState& state, const Entry& entry) {
                    using control::TaskInertiaInverse;
                    state.parameters.operational_space_inverse = readChoice<TaskInertiaInverse>(
                        state, entry,
                        {{"damped_pseudo_inverse", TaskInertiaInverse::kDampedPseudoInverse},
                         {"regularized", TaskInertiaInverse::kRegularized}});
                  }});

  keys.push_back(flag("crisp.feedforward.enabled",
                      [](ControllerParameters& p) -> bool& { return p.feedforward.enabled; }));
  keys.push_back(flag("crisp.feedforward.inertia",
                      [](ControllerParameters& p) -> bool& { return p.feedforward.inertia; }));
  keys.push_back(
      flag("crisp.feedforward.held_target_velocity",
           [](ControllerParameters& p) -> bool& { return p.feedforward.held_target_velocity; }));
  keys.push_back(flag(
      "crisp.trajectory.interpolate_timed_targets",
      [](ControllerParameters& p) -> bool& { return p.trajectory.interpolate_timed_targets; }));
  keys.push_back(number("crisp.trajectory.min_lead", Range{0, 1, false, "s"},
                        [](ControllerParameters& p) -> double& { return p.trajectory.min_lead; }));
  keys.push_back(
      number("crisp.trajectory.max_acceleration",
             Range{0, 1000, true, "m/s^2 for the position, rad/s^2 for the rotation and joints"},
             [](ControllerParameters& p) -> double& { return p.trajectory.max_acceleration; }));

  keys.push_back(
      flag("limit_torques", [](ControllerParameters& p) -> bool& { return p.limit_torques; }));
  keys.push_back(number("max_delta_tau", Range{-kInf, kInf, false, "Nm per tick; <= 0: no limit"},
                        [](ControllerParameters& p) -> double& { return p.max_delta_tau; }));
  keys.push_back({"torque_limit", [](ApplyState& state, const Entry& entry) {
                    // Never above the model's effort limit: it stands for the hardware's.
                    state.parameters.torque_limit =
                        readJointVector(state, entry, Range{}, [&state](int joint) {
                          const double effort = state.model.joints[joint].limits.effort;
                          return effort > 0 ? Range{0, effort, true, "Nm, the model's effort limit"}
                                            : Range{0, kInf, true, "Nm"};
                        });
                  }});

  keys.push_back(number("variable_max_stiffness.translational", Range{0, 5000, false, "N/m"},
                        [](ControllerParameters& p) -> double& {
                          return p.variable_max_stiffness.max_translational;
                        }));
  keys.push_back(number(
      "variable_max_stiffness.rotational", Range{0, 5000, false, "Nm/rad"},
      [](ControllerParameters& p) -> double& { return p.variable_max_stiffness.max_rotational; }));
  keys.push_back(number(
      "variable_max_stiffness.cross", Range{0, 5000, false, "N/rad, Nm/m"},
      [](ControllerParameters& p) -> double& { return p.variable_max_stiffness.max_cross; }));

  keys.push_back(flag("admittance.enabled",
                      [](ControllerParameters& p) -> bool& { return p.admittance.enabled; }));

  keys.push_back({"feedback.mode", [](ApplyState& state, const Entry& entry) {
                    using control::FeedbackMode;
                    state.parameters.feedback.mode =
                        readChoice<FeedbackMode>(state, entry,
                                                 {{"off", FeedbackMode::kOff},
                                                  {"joint", FeedbackMode::kJoint},
                                                  {"wrench", FeedbackMode::kWrench}});
                  }});
  keys.push_back(number("feedback.k_fb", Range{0, 100, false, ""},
                        [](ControllerParameters& p) -> double& { return p.feedback.gain; }));
  keys.push_back(number("feedback.kd", Range{0, 100, false, "Nm s/rad"},
                        [](ControllerParameters& p) -> double& { return p.feedback.damping; }));
  keys.push_back(number("feedback.deadband", Range{0, 1000, false, "Nm or N"},
                        [](ControllerParameters& p) -> double& { return p.feedback.deadband; }));
  keys.push_back(number("feedback.max_tau", Range{0, 1000, false, "Nm"},
                        [](ControllerParameters& p) -> double& { return p.feedback.max_torque; }));

  // The target topic names (the robot's DDS bridge subscribes to them).
  const auto topic = [](std::string name, std::string TopicNames::*field) {
    return KeySpec{std::move(name), [field](ApplyState& state, const Entry& entry) {
                     const std::string value = readString(state, entry, "a topic name");
                     if (value.empty() || value.find_first_of(" \t#*?") != std::string::npos) {
                       fail(state.source, entry.line,
                            entry.key + " = '" + value +
                                "': expected a topic name (letters, digits, _ and /)");
                     }
                     state.topics.*field = value;
                   }};
  };
  keys.push_back(topic("topics.target_pose", &TopicNames::target_pose));
  keys.push_back(topic("topics.target_joint", &TopicNames::target_joint));
  keys.push_back(topic("topics.target_wrench", &TopicNames::target_wrench));
  keys.push_back(topic("variable_stiffness.topic", &TopicNames::target_stiffness));

  // Not parameters: the robot the file was written for, and a one-line description.
  keys.push_back({"joints", checkJoints});
  keys.push_back({"end_effector_frame", [](ApplyState& state, const Entry& entry) {
                    checkFrame(state, entry, state.model.end_effector_frame, false);
                  }});
  keys.push_back({"base_frame", [](ApplyState& state, const Entry& entry) {
                    // The original's default "" means the model's root.
                    checkFrame(state, entry, state.model.base_frame, true);
                  }});
  keys.push_back({"description", [](ApplyState& state, const Entry& entry) {
                    state.description = readString(state, entry, "a line of text");
                  }});
  return keys;
}

const std::map<std::string, KeySpec>& keyTable() {
  static const std::map<std::string, KeySpec> table = [] {
    std::map<std::string, KeySpec> byName;
    for (KeySpec& spec : buildKeyTable()) byName.emplace(spec.name, std::move(spec));
    return byName;
  }();
  return table;
}

// Keys that only mean something under ROS: single keys, and groups (every key below).
// variable_stiffness.enabled: the original reads it nowhere and takes every valid stiffness
// target; so does crisp (capped by variable_max_stiffness.*).
const std::vector<std::string> kIgnoredKeys = {"enable_introspection", "stop_commands", "type",
                                               "use_sim_time", "variable_stiffness.enabled"};
const std::vector<std::string> kIgnoredGroups = {"log", "noise"};

bool isIgnored(const std::string& key) {
  if (std::find(kIgnoredKeys.begin(), kIgnoredKeys.end(), key) != kIgnoredKeys.end()) return true;
  for (const std::string& group : kIgnoredGroups) {
    if (key == group || key.compare(0, group.size() + 1, group + ".") == 0) return true;
  }
  return false;
}

// A group name given a value (`task: 600`) rather than keys below it.
bool isGroup(const std::string& key) {
  const auto& table = keyTable();
  const auto after = table.upper_bound(key + ".");
  return (after != table.end() && after->first.compare(0, key.size() + 1, key + ".") == 0) ||
         key == "nullspace.weights";
}

}  // namespace

void applyEntry(ApplyState& state, const Entry& entry) {
  if (isIgnored(entry.key)) {
    state.ignored.push_back(entry.key);
    return;
  }
  const auto& table = keyTable();
  const auto spec = table.find(entry.key);
  if (spec != table.end()) {
    spec->second.apply(state, entry);
  } else if (isWeightKey(entry.key)) {
    applyWeight(state, entry);
  } else if (isGroup(entry.key) && entry.value.IsNull()) {
    return;  // an empty section (`log:` or `task:` with nothing below)
  } else if (isGroup(entry.key)) {
    fail(state.source, entry.line,
         entry.key + ": expected a map of " + entry.key + ".* parameters, got " +
             kindOf(entry.value));
  } else {
    const std::string suggestion = closestKey(entry.key, suggestionCandidates(state.model));
    fail(state.source, entry.line,
         "unknown parameter '" + entry.key + "'" +
             (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
  }
  state.applied.push_back(entry.key);
  state.applied_lines.push_back(entry.line);
}

void finish(ApplyState& state) {
  const int n = state.model.dof();
  control::NullspaceParameters& nullspace = state.parameters.nullspace;
  if (state.terms_changed) {
    const Eigen::Map<const Eigen::VectorXd> weights(state.terms.weights.data(), n);
    if (!state.stiffness_vector_given) nullspace.stiffness = state.terms.stiffness * weights;
    if (!state.damping_vector_given) {
      nullspace.damping = state.terms.damping > 0.0 ? VectorX(state.terms.damping * weights)
                                                    : VectorX(VectorX::Constant(n, -1.0));
    }
  }
}

std::vector<std::string> suggestionCandidates(const Model& model) {
  std::vector<std::string> keys;
  for (const auto& [name, spec] : keyTable()) keys.push_back(name);
  for (const Joint& joint : model.joints)
    keys.push_back(kWeightsPrefix + joint.name + kWeightsSuffix);
  for (const std::string& key : kIgnoredKeys) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> ignoredKeyPatterns() {
  std::vector<std::string> keys = kIgnoredKeys;
  for (const std::string& group : kIgnoredGroups) keys.push_back(group + ".*");
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace crisp::presets::detail

namespace crisp::presets {

std::vector<std::string> knownParameterKeys(const Model& model) {
  std::vector<std::string> keys = detail::suggestionCandidates(model);
  // The public list names parameters only; ROS-only keys are in ignoredParameterKeys().
  const std::vector<std::string> ignored = ignoredParameterKeys();
  std::erase_if(keys, [&](const std::string& key) {
    return std::find(ignored.begin(), ignored.end(), key) != ignored.end();
  });
  return keys;
}

std::vector<std::string> ignoredParameterKeys() { return detail::ignoredKeyPatterns(); }

}  // namespace crisp::presets
