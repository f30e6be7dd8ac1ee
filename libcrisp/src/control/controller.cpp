// The controller: sums the terms of the CRISP control law (one file each in this folder)
// and runs the safety stage. Per tick, M and J are computed once; every buffer lives in
// Impl, in fixed-capacity types, so update() never touches the heap.
#include "crisp/control/controller.hpp"

#include "admittance.hpp"
#include "cartesian_impedance.hpp"
#include "crisp/algorithms/algorithms.hpp"
#include "crisp/control/friction_model.hpp"
#include "feedback.hpp"
#include "feedforward.hpp"
#include "filters.hpp"
#include "gains.hpp"
#include "joint_limit_barrier.hpp"
#include "nullspace.hpp"
#include "operational_space.hpp"
#include "safety.hpp"
#include "target_wrench.hpp"
#include "task_error.hpp"
#include "variable_stiffness.hpp"

namespace crisp::control {
namespace {

bool finiteTransform(const Transform& t) {
  return t.rotation.allFinite() && t.translation.allFinite();
}

// A joint vector that must have n entries, or may be empty when `optional`.
bool validJointVector(const VectorX& v, int n, bool optional) {
  if (v.size() == 0) return optional;
  return v.size() == n && v.allFinite();
}

}  // namespace

struct Controller::Impl {
  Impl(const Model& m, const ControllerParameters& p)
      : model(m), data(model), n(model.dof()), parameters(p) {
    applyParameters(p);
    zero = VectorX::Zero(n);
    q = qd = joint_target = q_reference = tau_previous = secondary = zero;
    ControllerTerms& terms = output.terms;
    for (VectorX* term : {&terms.task, &terms.nullspace, &terms.joint_limits, &terms.gravity,
                          &terms.coriolis, &terms.friction, &terms.wrench, &terms.feedback}) {
      *term = zero;
    }
    output.tau = zero;
  }

  void applyParameters(const ControllerParameters& p) {
    parameters = p;
    configured_task_gains = taskGains(p.task, p.variable_max_stiffness);
    configured_nullspace_gains = nullspaceGains(p.nullspace);
  }

  // Filters, targets and gains from this state; the rate limiter from `previous` or, when
  // null, from the law's torque at this state with zero error.
  void start(const RobotState& state, const VectorX* previous) {
    q = state.q;
    qd = state.qd;
    joint_target = q_reference = state.q;
    task_gains = configured_task_gains;
    nullspace_gains = configured_nullspace_gains;
    admittance = AdmittanceState{};
    framePose(model, data, q, model.end_effector);
    target_filter.reset(data.frame_pose);
    started = true;
    if (previous != nullptr) {
      tau_previous = *previous;
    } else {
      Targets rest;
      rest.pose = data.frame_pose;
      VectorX tau;
      const std::uint32_t flags = evaluateLaw(rest, target_filter.pose(), tau);
      tau_previous = (flags & kFlagSingular) || !tau.allFinite() ? zero : tau;
      limitTorque(nullptr, tau_previous);
    }
    output.tau = tau_previous;
    output.flags = kFlagNone;
    output.end_effector_pose = data.frame_pose;
    output.filtered_target = target_filter.pose();
    output.reference_pose = target_filter.pose();
    output.q_reference = q_reference;
    output.pose_error.setZero();
    output.pose_error_unclipped.setZero();
  }

  bool stateValid(const RobotState& s) const {
    return s.q.size() == n && s.qd.size() == n && s.q.allFinite() && s.qd.allFinite() &&
           validJointVector(s.tau_measured, n, true) && (!s.has_wrench || s.wrench.allFinite());
  }

  bool targetsValid(const Targets& t) const {
    return finiteTransform(t.pose) && validJointVector(t.q, n, true) &&
           validJointVector(t.qd, n, true) && t.wrench.allFinite() &&
           (!t.has_stiffness || stiffnessTargetAccepted(t.stiffness)) &&
           validJointVector(t.feedback_torque, n, true) && t.feedback_wrench.allFinite() &&
           (!t.has_reference_motion ||
            (t.reference_twist.allFinite() && t.reference_acceleration.allFinite() &&
             validJointVector(t.reference_qd, n, true)));
  }

  // The control law at the filtered state (q, qd) towards `target`; fills output.terms,
  // pose_error and end_effector_pose. Returns the flags it raised.
  std::uint32_t evaluateLaw(const Targets& targets, const Transform& target, VectorX& tau) {
    const ControllerParameters& p = parameters;
    std::uint32_t flags = kFlagNone;
    ControllerTerms& terms = output.terms;
    const TaskFrame frame = p.task.frame;

    // Kinematics once: J in the task frame (base axes at the end-effector origin, or the
    // end effector's own axes) and the end-effector pose.
    const Matrix6X& jacobian = frameJacobian(
        model, data, q, model.end_effector,
        frame == TaskFrame::kBase ? ReferenceFrame::kLocalWorldAligned : ReferenceFrame::kLocal);
    const Transform pose = data.frame_pose;
    output.end_effector_pose = pose;

    // Dynamics once: M and Lambda when a term needs them.
    const bool feedforward = p.feedforward.enabled && targets.has_reference_motion;
    const bool inertia_feedforward = feedforward && p.feedforward.inertia;
    const bool need_inertia = p.use_operational_space ||
                              p.nullspace.projector == NullspaceProjector::kDynamic ||
                              inertia_feedforward;
    if (need_inertia) {
      crba(model, data, q);
      if (!computeTaskSpaceInertia(data.mass_matrix, jacobian, p.operational_space_regularization,
                                   p.operational_space_inverse, inertia)) {
        return flags | kFlagSingular;
      }
    }

    // Task: impedance (or operational space) towards the target.
    Vector6 error = taskError(pose, target, frame);
    output.pose_error_unclipped = error;
    if (p.task.limit_error && clipError(p.task.error_clip, error)) flags |= kFlagErrorClipped;
    output.pose_error = error;
    // With feed-forward the damping acts on the velocity error (v - v_ref); without, v_ref is 0
    // and this is the paper's law to the bit.
    TaskReferenceMotion reference;
    if (feedforward) {
      reference = taskReferenceMotion(frame, pose.rotation, targets.reference_twist,
                                      targets.reference_acceleration);
    }
    const Vector6 twist = jacobian * qd;
    const Vector6 wrench = impedanceWrench(task_gains.stiffness, task_gains.damping, error,
                                           feedforward ? Vector6(twist - reference.twist) : twist);
    if (p.use_operational_space) {
      operationalSpaceTorque(jacobian, inertia.lambda,
                             feedforward ? Vector6(wrench + reference.acceleration) : wrench,
                             terms.task);
    } else {
      cartesianImpedanceTorque(jacobian, wrench, terms.task);
      // The task's own inertia carried along the reference: J^T Lambda a_ref.
      if (inertia_feedforward) {
        terms.task.noalias() += jacobian.transpose() * (inertia.lambda * reference.acceleration);
      }
    }

    // Nullspace: secondary joint impedance towards the reference, projected, bounded by max_tau.
    const VectorX& qd_target = feedforward && targets.reference_qd.size() == n
                                   ? targets.reference_qd
                                   : (targets.qd.size() == n ? targets.qd : zero);
    secondaryTorque(nullspace_gains.stiffness, nullspace_gains.damping, q_reference, q, qd_target,
                    qd, secondary);
    if (!projectNullspace(p.nullspace.projector, jacobian, &inertia, p.nullspace.regularization,
                          secondary)) {
      return flags | kFlagSingular;
    }
    limitNullspaceTorque(p.nullspace.clip, p.nullspace.max_tau, secondary);
    terms.nullspace = secondary;

    if (p.joint_limit_repulsion.enabled) {
      if (jointLimitBarrier(model, p.joint_limit_repulsion, q, terms.joint_limits)) {
        flags |= kFlagNearJointLimit;
      }
    } else {
      terms.joint_limits.setZero();
    }

    // Gravity and Coriolis in joint space (also under operational space control).
    if (p.use_gravity_compensation) {
      terms.gravity = gravity(model, data, q);
    } else {
      terms.gravity.setZero();
    }
    if (p.use_coriolis_compensation) {
      terms.coriolis = coriolis(model, data, q, qd);
    } else {
      terms.coriolis.setZero();
    }

    if (p.use_friction) {
      frictionTorque(p.friction, qd, terms.friction);
    } else {
      terms.friction.setZero();
    }
    if (p.use_target_wrench) {
      targetWrenchTorque(jacobian, targets.wrench, terms.wrench);
    } else {
      terms.wrench.setZero();
    }
    feedbackTorque(p.feedback, jacobian, targets.feedback_torque, targets.feedback_wrench, qd,
                   terms.feedback);

    tau = terms.task + terms.nullspace + terms.joint_limits + terms.gravity + terms.coriolis +
          terms.friction + terms.wrench + terms.feedback;
    return flags;
  }

  const ControllerOutput& hold(std::uint32_t flags) {
    output.tau = tau_previous;
    output.flags = flags;
    return output;
  }

  const ControllerOutput& tick(const RobotState& state, const Targets& targets, double dt) {
    if (!stateValid(state)) return hold(kFlagInvalidState);
    if (!targetsValid(targets)) return hold(kFlagInvalidTarget);
    if (!started) start(state, nullptr);
    const ControllerParameters& p = parameters;

    // The original's order: the nullspace reference moves towards the joint target held
    // before this tick's (a new one reaches it a tick later), then q and dq are filtered.
    exponentialFilter(joint_target, p.filter.q_ref, q_reference);
    exponentialFilter(state.q, p.filter.q, q);
    exponentialFilter(state.qd, p.filter.dq, qd);
    if (targets.q.size() == n) joint_target = targets.q;
    output.q_reference = q_reference;

    // Gains move to their goal (configured, or the variable stiffness target).
    blendGains(goalTaskGains(targets), p.filter.gains, task_gains);
    blendGains(configured_nullspace_gains, p.filter.gains, nullspace_gains);

    // The target the task law tracks: filtered, then displaced by the admittance.
    // A trajectory's reference is smooth already: tracked as it is (the filter restarts there).
    if (targets.smooth_reference) target_filter.reset(targets.pose);
    const Transform& filtered = targets.smooth_reference
                                    ? target_filter.pose()
                                    : target_filter.update(targets.pose, p.filter.target_pose);
    output.reference_pose = filtered;
    Transform target = filtered;
    if (p.admittance.enabled) {
      const Vector6 measured = state.has_wrench ? state.wrench : Vector6::Zero();
      if (dt > 0.0 && std::isfinite(dt)) stepAdmittance(p.admittance, measured, dt, admittance);
      target = displacedTarget(filtered, admittance.offset);
    }
    output.filtered_target = target;

    VectorX tau;
    std::uint32_t flags = evaluateLaw(targets, target, tau);
    if ((flags & kFlagSingular) || !tau.allFinite()) {
      return hold(flags | (flags & kFlagSingular ? 0u : kFlagInvalidState));
    }

    // Safety stage: rate limit (limit_torques), clamp (torque_limit), output filter. Each
    // keeps the others' bounds: the clamp only moves towards the (in-limit) previous torque's
    // box, and the filter is a convex combination of the previous torque and the limited one.
    flags |= limitTorque(&tau_previous, tau);
    outputTorqueFilter(tau, p.filter.output_torque, tau_previous);
    output.tau = tau_previous;
    output.flags = flags;
    return output;
  }

  // The rate limit from `previous` (none when null) and crisp's torque_limit clamp.
  std::uint32_t limitTorque(const VectorX* previous, VectorX& tau) const {
    std::uint32_t flags = kFlagNone;
    if (previous != nullptr && parameters.limit_torques && parameters.max_delta_tau > 0.0 &&
        limitRate(*previous, parameters.max_delta_tau, tau)) {
      flags |= kFlagRateLimited;
    }
    if (parameters.torque_limit.size() == n && clampTorque(parameters.torque_limit, tau)) {
      flags |= kFlagTorqueClamped;
    }
    return flags;
  }

  // The task gains this tick's targets ask for: the stiffness target's, else the configured.
  const TaskGains& goalTaskGains(const Targets& targets) {
    if (!targets.has_stiffness) return configured_task_gains;
    variableStiffnessGains(targets.stiffness, parameters.task, parameters.variable_max_stiffness,
                           target_gains);
    return target_gains;
  }

  // One tick with every filter settled at this state and these targets (Controller::evaluate).
  const ControllerOutput& settledTick(const RobotState& state, const Targets& targets,
                                      const VectorX* previous) {
    q = state.q;
    qd = state.qd;
    joint_target = q_reference = targets.q.size() == n ? targets.q : state.q;
    task_gains = goalTaskGains(targets);
    nullspace_gains = configured_nullspace_gains;
    admittance = AdmittanceState{};
    target_filter.reset(targets.pose);
    started = true;
    output.filtered_target = target_filter.pose();
    output.reference_pose = target_filter.pose();
    output.q_reference = q_reference;
    VectorX tau;
    std::uint32_t flags = evaluateLaw(targets, target_filter.pose(), tau);
    if ((flags & kFlagSingular) || !tau.allFinite()) {
      tau_previous = previous != nullptr ? *previous : zero;
      return hold(flags | (flags & kFlagSingular ? 0u : kFlagInvalidState));
    }
    flags |= limitTorque(previous, tau);
    tau_previous = tau;
    output.tau = tau;
    output.flags = flags;
    return output;
  }

  Model model;
  Data data;
  int n;
  ControllerParameters parameters;
  TaskGains configured_task_gains;
  NullspaceGains configured_nullspace_gains;

  // Run-time state.
  bool started = false;
  VectorX q, qd;         // filtered measurements
  VectorX joint_target;  // the newest joint target (the original's q_target)
  VectorX q_reference;   // the nullspace reference, filtered towards joint_target (q_ref)
  PoseFilter target_filter;
  AdmittanceState admittance;
  TaskGains task_gains;    // current, moving to the configured or variable goal
  TaskGains target_gains;  // the stiffness target's, this tick
  NullspaceGains nullspace_gains;
  VectorX tau_previous;  // last output

  // Per-tick workspace.
  TaskSpaceInertia inertia;
  VectorX zero;
  VectorX secondary;
  ControllerOutput output;
};

Controller::Controller() = default;
Controller::~Controller() = default;
Controller::Controller(Controller&&) noexcept = default;
Controller& Controller::operator=(Controller&&) noexcept = default;

void Controller::configure(const Model& model, const ControllerParameters& parameters) {
  validateParameters(parameters, model);
  impl_ = std::make_unique<Impl>(model, parameters);
}

bool Controller::configured() const { return impl_ != nullptr; }

void Controller::setParameters(const ControllerParameters& parameters) {
  if (!impl_) throw std::logic_error("Controller::setParameters before configure");
  validateParameters(parameters, impl_->model);
  impl_->applyParameters(parameters);
}

const ControllerParameters& Controller::parameters() const {
  if (!impl_) throw std::logic_error("Controller::parameters before configure");
  return impl_->parameters;
}

void Controller::reset(const RobotState& state) {
  if (!impl_) throw std::logic_error("Controller::reset before configure");
  if (!impl_->stateValid(state)) {
    throw std::invalid_argument("Controller::reset: the state needs " + std::to_string(impl_->n) +
                                " finite q and qd values");
  }
  impl_->start(state, nullptr);
}

void Controller::reset(const RobotState& state, const VectorX& previous_torque) {
  if (!impl_) throw std::logic_error("Controller::reset before configure");
  if (!impl_->stateValid(state) || previous_torque.size() != impl_->n ||
      !previous_torque.allFinite()) {
    throw std::invalid_argument("Controller::reset: the state and previous torque need " +
                                std::to_string(impl_->n) + " finite values each");
  }
  impl_->start(state, &previous_torque);
}

const ControllerOutput& Controller::evaluate(const RobotState& state, const Targets& targets,
                                             const VectorX* previous_torque) {
  if (!impl_) throw std::logic_error("Controller::evaluate before configure");
  const int n = impl_->n;
  if (!impl_->stateValid(state)) {
    throw std::invalid_argument("Controller::evaluate: the state needs " + std::to_string(n) +
                                " finite q and qd values");
  }
  if (!impl_->targetsValid(targets)) {
    throw std::invalid_argument("Controller::evaluate: the targets must be finite, joint targets " +
                                std::to_string(n) + " values, a stiffness symmetric");
  }
  if (previous_torque != nullptr &&
      (previous_torque->size() != n || !previous_torque->allFinite())) {
    throw std::invalid_argument("Controller::evaluate: the previous torque needs " +
                                std::to_string(n) + " finite values");
  }
  return impl_->settledTick(state, targets, previous_torque);
}

const ControllerOutput& Controller::update(const RobotState& state, const Targets& targets,
                                           double dt) noexcept {
  if (!impl_) {
    static const ControllerOutput unconfigured = [] {
      ControllerOutput out;
      out.flags = kFlagInvalidState;
      return out;
    }();
    return unconfigured;
  }
  return impl_->tick(state, targets, dt);
}

}  // namespace crisp::control
