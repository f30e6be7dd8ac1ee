#pragma once
// Every parameter of the CRISP control law. Field comments give the parameter
// name of the original CRISP controllers (reference/crisp-controllers.md) that a
// preset file uses for it; a field means what that key means in the newest original and
// defaults are the original's. crisp's own extensions (`crisp.*` keys, crisp-presets(5)) are
// off by default: a file that does not ask for them gets the original's law.
#include <array>

#include "crisp/control/friction_model.hpp"
#include "crisp/model/types.hpp"

namespace crisp::control {

// Frame in which the pose error, gains, Jacobian and target wrench are expressed.
enum class TaskFrame { kBase, kEndEffector };                   // use_local_jacobian: false / true
enum class NullspaceProjector { kKinematic, kDynamic, kNone };  // nullspace.projector_type
enum class FeedbackMode { kOff, kJoint, kWrench };              // leader-arm force feedback
// crisp.nullspace_clip: the original clips each joint to max_tau; `scale` scales the whole
// vector so that its largest joint is max_tau (keeps the torque's direction).
enum class NullspaceClip { kPerJoint, kScale };
// crisp.joint_limit_shape: the original's torque is linear in the depth into the safe range;
// `quadratic` starts with zero slope at the edge of the range (no kink in the torque).
enum class JointLimitShape { kLinear, kQuadratic };
// crisp.operational_space_inverse: Lambda from J M^-1 J^T as the original's damped
// pseudo-inverse U diag(s / (s^2 + eps^2)) U^T, or crisp's `regularized` (J M^-1 J^T + eps I)^-1.
enum class TaskInertiaInverse { kDampedPseudoInverse, kRegularized };

struct TaskParameters {
  // task.k_pos_x, k_pos_y, k_pos_z (N/m), task.k_rot_x, k_rot_y, k_rot_z (Nm/rad).
  Vector6 stiffness = (Vector6() << 500, 500, 500, 30, 30, 30).finished();
  // task.d_pos_x ... task.d_rot_z; an entry <= 0 means critical damping 2 sqrt(k) of the
  // parameter k (before the variable_max_stiffness clamp, as the original).
  Vector6 damping = Vector6::Constant(-1.0);
  // Optional full 6x6 stiffness (task.stiffness_matrix, 36 values row-major); when
  // set it replaces the diagonal above. Must be symmetric positive semi-definite. Critical
  // damping (negative damping entries) then uses its diagonal: 2 sqrt(K_ii).
  bool use_full_stiffness = false;
  Matrix6 full_stiffness = Matrix6::Zero();
  TaskFrame frame = TaskFrame::kBase;  // use_local_jacobian
  bool limit_error = true;             // limit_error
  // task.error_clip.x, y, z (m), rx, ry, rz (rad).
  Vector6 error_clip = (Vector6() << 0.1, 0.1, 0.1, 0.5, 0.5, 0.5).finished();
};

struct NullspaceParameters {
  // nullspace.stiffness (scalar, 0..500) times nullspace.weights.<joint>.value gives
  // the per-joint stiffness; nullspace.stiffness_vector / damping_vector (one value
  // per joint) replace them when given. Damping <= 0: 2 sqrt(k) per joint.
  VectorX stiffness;  // per joint, after weights; sized to dof by the loader
  VectorX damping;    // per joint; entries <= 0: critical
  // nullspace.regularization: eps of the damped pseudo-inverse of J in the kinematic
  // projector, J^+ = J^T (J J^T + eps^2 I)^-1 (= V diag(s / (s^2 + eps^2)) U^T).
  double regularization = 1e-6;
  NullspaceProjector projector = NullspaceProjector::kKinematic;  // nullspace.projector_type
  double max_tau = 5.0;                                           // nullspace.max_tau (Nm)
  NullspaceClip clip = NullspaceClip::kPerJoint;                  // crisp.nullspace_clip
};

struct JointLimitParameters {
  // joint_limit_repulsion.enabled. The original reads it nowhere (always on); crisp honours it.
  bool enabled = true;
  double safe_range = 0.1;                           // joint_limit_repulsion.safe_range (rad)
  double max_torque = 5.0;                           // joint_limit_repulsion.max_torque (Nm)
  JointLimitShape shape = JointLimitShape::kLinear;  // crisp.joint_limit_shape
};

// Exponential filters, in [0, 1], as the original means them (its
// exponential_moving_average(previous, input, a) = (1 - a) input + a previous):
// - target_pose, q, dq, q_ref and crisp.gain_filter weight the PREVIOUS value:
//   x = (1 - a) input + a x; 0 = no filtering, close to 1 = heavy smoothing, 1 = frozen.
// - output_torque weights the NEW value: tau = (1 - a) tau_previous + a tau; 1 = no filtering.
struct FilterParameters {
  double target_pose = 0.1;    // filter.target_pose (position EMA, orientation slerp)
  double q = 0.5;              // filter.q (measured positions)
  double dq = 0.5;             // filter.dq (measured velocities)
  double q_ref = 0.5;          // filter.q_ref (nullspace reference towards the joint target)
  double output_torque = 0.5;  // filter.output_torque
  // crisp.gain_filter: task and nullspace gains move to new values (a parameter change, a
  // stiffness target) through this EMA; the original switches them at once (0).
  double gains = 0.0;
};

// Bounds of the stiffness in effect, parameter or target: the diagonal is clamped to
// [0, translational] (x, y, z) and [0, rotational] (rx, ry, rz); the off-diagonal entries of
// a 36-value target to +-translational, +-rotational and +-cross (the 3x3 coupling blocks).
struct VariableStiffnessParameters {
  double max_translational = 900.0;  // variable_max_stiffness.translational (N/m)
  double max_rotational = 60.0;      // variable_max_stiffness.rotational (Nm/rad)
  double max_cross = 500.0;          // variable_max_stiffness.cross (N/rad, Nm/m)
};

// Admittance: a virtual mass-spring-damper, driven by the measured end-effector
// wrench, moves the impedance target away from the commanded pose.
struct AdmittanceParameters {
  bool enabled = false;                                                     // admittance.enabled
  Vector6 mass = (Vector6() << 2, 2, 2, 0.05, 0.05, 0.05).finished();       // admittance.mass_*
  Vector6 stiffness = (Vector6() << 200, 200, 200, 10, 10, 10).finished();  // admittance.k_*
  Vector6 damping = Vector6::Constant(-1.0);  // admittance.d_*; <0: critical, 2 sqrt(k m)
};

// Leader-arm feedback of a teleoperation pair:
//   joint:  tau = -k_fb tau_ext_follower - kd qd (deadband on tau_ext)
//   wrench: tau = -k_fb J^T F_follower - kd qd (deadband on |F|)
struct FeedbackParameters {
  FeedbackMode mode = FeedbackMode::kOff;  // feedback.mode: off | joint | wrench
  double gain = 0.6;                       // feedback.k_fb
  double damping = 0.1;                    // feedback.kd (Nm s/rad)
  double deadband = 0.1;                   // feedback.deadband (Nm or N)
  double max_torque = 10.0;                // feedback.max_tau (Nm, per joint clamp)
};

// crisp's extension for target trajectories (action chunks; crisp-presets(5)). Off by default:
// the paper's law, which knows no target velocity.
struct FeedForwardParameters {
  // crisp.feedforward.enabled: the reference motion of a trajectory enters the law: the task
  // damping acts on the velocity error, Kd (v_ref - v) instead of -Kd v, operational space adds
  // the reference acceleration, Lambda (a_ref + Kp e + Kd (v_ref - v)), and the nullspace the
  // joint reference velocity of a joint trajectory.
  bool enabled = false;
  // crisp.feedforward.inertia: Cartesian impedance also carries the task's inertia along the
  // reference, J^T Lambda a_ref (operational space always does): the lag Lambda a / K of an
  // accelerating target goes, for the price of the mass matrix each tick.
  bool inertia = false;
  // crisp.feedforward.held_target_velocity: single (held) pose targets get a velocity
  // estimate from their arrivals (their difference over the interval), used as v_ref.
  bool held_target_velocity = false;
};

// How the loop turns target trajectories into the law's reference (crisp.trajectory.*).
struct TrajectoryParameters {
  // crisp.trajectory.interpolate_timed_targets: a timed script (a target CSV) is followed as a
  // trajectory through its samples (continuous position and velocity) instead of held.
  bool interpolate_timed_targets = false;
  // crisp.trajectory.min_lead (s): at a switch the new reference heads first for a point at
  // least this far ahead (nearer points are passed over), which bounds its acceleration.
  double min_lead = 0.05;
  // crisp.trajectory.max_acceleration (m/s^2 for the position, rad/s^2 for the rotation and
  // joints): the segment from the switch to the first point is lengthened (further points
  // taken) until its acceleration is within this bound.
  double max_acceleration = 2.0;
};

struct ControllerParameters {
  TaskParameters task;
  bool use_operational_space = false;  // use_operational_space
  // operational_space_regularization: eps of the inverse of J M^-1 J^T (Lambda, and Mx of the
  // dynamic projector), as operational_space_inverse says.
  double operational_space_regularization = 0.01;
  TaskInertiaInverse operational_space_inverse =
      TaskInertiaInverse::kDampedPseudoInverse;  // crisp.operational_space_inverse
  NullspaceParameters nullspace;
  JointLimitParameters joint_limit_repulsion;
  bool use_gravity_compensation = false;   // use_gravity_compensation
  bool use_coriolis_compensation = false;  // use_coriolis_compensation
  bool use_friction = false;               // use_friction
  FrictionParameters friction;
  bool use_target_wrench = true;  // use_target_wrench (J^T F of the wrench target)
  FilterParameters filter;
  // limit_torques: the torque-rate saturation tau_previous +- max_delta_tau (the original's
  // meaning); false: none in the controller (the loop's hard layer still limits the rate).
  bool limit_torques = true;
  double max_delta_tau = 0.5;  // max_delta_tau (Nm per tick); <= 0: none (crisp)
  // crisp's torque_limit (an extension): per joint (Nm), applied after the rate saturation
  // when given; empty (the default): no clamp in the law, as the original (the loop's hard
  // layer holds the URDF effort limits in every run).
  VectorX torque_limit;
  VariableStiffnessParameters variable_max_stiffness;
  AdmittanceParameters admittance;
  FeedbackParameters feedback;
  FeedForwardParameters feedforward;
  TrajectoryParameters trajectory;
};

}  // namespace crisp::control
