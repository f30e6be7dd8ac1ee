#pragma once
// The CRISP controller: tau = tau_task + tau_nullspace + tau_joint_limits + tau_gravity
// + tau_coriolis + tau_friction + tau_wrench (+ feedback), then the safety stage.
//
// configure() may allocate and throws ParameterError with the parameter name; update()
// runs every tick: no heap, no throw, no I/O.
#include <cstdint>
#include <memory>
#include <stdexcept>

#include "crisp/control/parameters.hpp"
#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"

namespace crisp::control {

class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// What the robot measured this tick.
struct RobotState {
  VectorX q;             // rad
  VectorX qd;            // rad/s
  VectorX tau_measured;  // Nm, measured joint torque (may be empty)
  // Measured end-effector wrench (F/T sensor): what the environment exerts on the end
  // effector, base frame, at the end-effector origin. Drives the admittance.
  Vector6 wrench = Vector6::Zero();
  bool has_wrench = false;
};

// The newest targets (from a policy, teleop or a script).
struct Targets {
  Transform pose;  // end-effector target in the base frame
  // q empty: the last joint target stays (initially the q of reset()); qd empty: zero.
  VectorX q;                         // nullspace / joint target (size dof)
  VectorX qd;                        // joint velocity target (size dof, zero by default)
  Vector6 wrench = Vector6::Zero();  // target wrench, in the task frame (base or end effector)
  // Variable stiffness target (the original's target_stiffness): a 6x6 matrix in the task
  // frame (x y z rx ry rz), symmetric; 6 values are its diagonal (stiffnessFromValues).
  // Clamped entry-wise by variable_max_stiffness and applied while has_stiffness is set;
  // cleared, the gains return to the configured ones. Damping: task.d_* where > 0, else
  // 2 sqrt of this diagonal (the original keeps 2 sqrt of the parameter k: crisp-presets(5)).
  Matrix6 stiffness = Matrix6::Zero();
  bool has_stiffness = false;
  // Leader side of teleoperation: the follower's external torque (per joint; empty: zero)
  // or wrench (in the task frame, like wrench).
  VectorX feedback_torque;
  Vector6 feedback_wrench = Vector6::Zero();
  // The pose comes from an interpolated trajectory: it is smooth already, so it is tracked as
  // it is (no filter.target_pose; the filter restarts from it when single targets return).
  bool smooth_reference = false;
  // The reference motion (crisp.feedforward): the pose target's twist and acceleration
  // (linear, angular; base axes, at the end-effector origin) and a joint trajectory's joint
  // velocity (empty: none). Used by the law only with crisp.feedforward.enabled.
  bool has_reference_motion = false;
  Vector6 reference_twist = Vector6::Zero();
  Vector6 reference_acceleration = Vector6::Zero();
  VectorX reference_qd;
};

// Why a tick's output is not the control law's.
enum ControllerFlag : std::uint32_t {
  kFlagNone = 0,
  kFlagInvalidState = 1u << 0,    // NaN/Inf in q, qd or measured torque: previous torque held
  kFlagInvalidTarget = 1u << 1,   // NaN/Inf in a target: previous torque held
  kFlagTorqueClamped = 1u << 2,   // a joint hit its torque limit
  kFlagRateLimited = 1u << 3,     // the torque-rate limit was active
  kFlagErrorClipped = 1u << 4,    // the pose error was clipped
  kFlagNearJointLimit = 1u << 5,  // the joint-limit barrier is active
  kFlagSingular = 1u << 6,        // a task-space matrix could not be factorized (only with a
                                  // zero regularization): previous torque held
};

// Each term of the control law this tick, before the safety stage (zero when switched off).
struct ControllerTerms {
  VectorX task;          // J^T (Kp e - Kd J qd), or J^T Lambda (...) in operational space
  VectorX nullspace;     // N (Kp_s (q_t - q) + Kd_s (qd_t - qd)), scaled into max_tau
  VectorX joint_limits;  // joint-limit barrier
  VectorX gravity;       // g(q)
  VectorX coriolis;      // C(q, qd) qd
  VectorX friction;      // sigmoid friction model
  VectorX wrench;        // J^T F_target
  VectorX feedback;      // leader-arm force feedback
};

struct ControllerOutput {
  VectorX tau;                                     // commanded joint torque (Nm)
  Vector6 pose_error = Vector6::Zero();            // task error after clipping (task frame)
  Vector6 pose_error_unclipped = Vector6::Zero();  // before the clip
  Transform end_effector_pose;                     // measured, base frame
  Transform filtered_target;  // the target the task law tracked this tick (after the admittance)
  Transform reference_pose;   // the target after filter.target_pose, before the admittance
  VectorX q_reference;        // the nullspace reference (filter.q_ref) this tick
  std::uint32_t flags = kFlagNone;
  ControllerTerms terms;
};

class Controller {
 public:
  Controller();
  ~Controller();
  Controller(Controller&&) noexcept;
  Controller& operator=(Controller&&) noexcept;

  // Validates parameters against the model (sizes, ranges) and sizes every buffer.
  void configure(const Model& model, const ControllerParameters& parameters);
  // New parameters between ticks (validated here; does not allocate unless it throws);
  // bumpless: task and nullspace gains move to the new values through the target filter
  // (filter.target_pose), and the torque-rate limit bounds the change of the next output.
  void setParameters(const ControllerParameters& parameters);
  const ControllerParameters& parameters() const;
  // Starts filters and the rate limiter from this state (targets = current pose, joint
  // target = current q). The rate limiter starts from the law's torque at this state with
  // zero error (gravity, Coriolis, friction, ... as configured), clamped to the limits.
  void reset(const RobotState& state);
  // As reset(state), but the rate limiter and output filter start from previous_torque
  // (e.g. the torque the robot was last commanded; size dof).
  void reset(const RobotState& state, const VectorX& previous_torque);
  bool configured() const;
  // One tick. dt in seconds.
  const ControllerOutput& update(const RobotState& state, const Targets& targets,
                                 double dt) noexcept;
  // The law at one state with every filter settled (`crisp law`): the desired pose is
  // targets.pose, the nullspace reference targets.q (the state's q when empty), q and qd the
  // state's, the gains those of the parameters or of the stiffness target, no output filter.
  // The rate limit applies from previous_torque when it is given (else none). Leaves the
  // controller started at this state, as reset() does. Throws std::invalid_argument for a
  // state or previous torque of the wrong size or not finite.
  const ControllerOutput& evaluate(const RobotState& state, const Targets& targets,
                                   const VectorX* previous_torque = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A stiffness target from 6 values (its diagonal) or 36 (row-major 6x6); false for another
// count. Symmetry and bounds are the controller's (stiffnessTargetAccepted).
bool stiffnessFromValues(const double* values, int count, Matrix6& stiffness);
// As the original takes a target_stiffness: finite and symmetric to 1e-6 (else refused).
bool stiffnessTargetAccepted(const Matrix6& stiffness);

// Throws ParameterError naming the parameter and the expected range.
void validateParameters(const ControllerParameters& parameters, const Model& model);
// Defaults of the original, sized for this model (nullspace vectors, torque limits).
ControllerParameters defaultParameters(const Model& model);

}  // namespace crisp::control
