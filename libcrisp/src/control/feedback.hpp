#pragma once
// Teleoperation force feedback on the leader arm (seed paper, "Additional Features"):
//   joint form:  tau = -k_fb db(tau_ext_follower) - kd qd_leader
//   wrench form: tau = -k_fb J^T db(F_follower) - kd qd_leader
// db is a soft deadband (|x| below it: 0, above: shrunk by it, so continuous), per joint
// for torques and on the norms of the force and moment for wrenches; the result is clamped
// to max_torque per joint. Friction compensation and a weak nullspace hold come from the
// controller's regular terms.
#include "crisp/control/parameters.hpp"

namespace crisp::control {

// follower_torque may be empty (zero); the wrench and J are in the task frame.
void feedbackTorque(const FeedbackParameters& parameters, const Matrix6X& jacobian,
                    const VectorX& follower_torque, const Vector6& follower_wrench,
                    const VectorX& qd, VectorX& tau);

}  // namespace crisp::control
