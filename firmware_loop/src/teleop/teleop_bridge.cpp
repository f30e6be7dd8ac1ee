#include "crisp/teleop/teleop_bridge.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/tick_record.hpp"

namespace crisp::teleop {
namespace {

using loop::copyPose;

// As the controller's feedback term applies it: the norm shrinks by the band, direction kept.
Vector3d deadband(const Vector3d& x, double band) noexcept {
  const double norm = x.norm();
  return norm > band ? Vector3d(x * ((norm - band) / norm)) : Vector3d::Zero();
}

}  // namespace

TeleopBridge::TeleopBridge(const BridgeConfig& config, const Model& leader_model,
                           const Model& follower_model, const Transform& leader_start,
                           const Transform& follower_start, LeaderLaw& leader_law,
                           const ContactTap& contact, VirtualOperator* op, HandActuator* hand,
                           loop::SpscRing<TeleopRecord>* ring)
    : config_(config),
      leader_model_(leader_model),
      follower_model_(follower_model),
      leader_data_(leader_model),
      follower_data_(follower_model),
      mapping_(config.mapping, leader_start, follower_start),
      leader_law_(leader_law),
      contact_(contact),
      operator_(op),
      hand_(hand),
      ring_(ring),
      leader_pose_(leader_start),
      streamed_target_(follower_start) {
  const int n = leader_model.dof();
  leader_q_ = VectorX::Zero(n);
  leader_qd_ = VectorX::Zero(n);
  joint_target_.q = VectorX::Zero(n);
  joint_target_.qd = VectorX::Zero(n);
  feedback_input_.torque = VectorX::Zero(n);
  follower_q_ = VectorX::Zero(follower_model.dof());
  follower_tau_external_ = VectorX::Zero(follower_model.dof());
  leader_motion_ = std::make_unique<loop::TargetTrajectory>();
}

void TeleopBridge::connect(loop::ControlLoop& leader, loop::ControlLoop& follower) {
  // Pose mode streams the leader's motion as short trajectories (pose and velocity).
  loop::TargetKinds kinds = config_.mode == TeleopMode::kPose
                                ? loop::TargetKind::kPose | loop::TargetKind::kTrajectory
                                : loop::TargetKinds(loop::TargetKind::kJoint);
  if (follower.gripper()) kinds = kinds | loop::TargetKind::kGripper;
  follower_targets_.emplace(follower.claimTargets("teleop leader", kinds));
  if (leader.gripper() && operator_ != nullptr)
    leader_gripper_.emplace(leader.claimTargets("virtual operator", loop::TargetKind::kGripper));
  stats_.follower_gripper = follower.gripper().has_value();
  leader_loop_ = &leader;
  follower_loop_ = &follower;
}

void TeleopBridge::afterRead(const loop::BackendState& state, loop::BackendStatus status) noexcept {
  if (status != loop::BackendStatus::kOk || !state.q.allFinite() || !state.qd.allFinite()) return;
  if (state.q.size() != leader_q_.size() || state.qd.size() != leader_qd_.size()) return;
  leader_q_ = state.q;
  leader_qd_ = state.qd;
}

void TeleopBridge::beforeWrite(const VectorX& tau) noexcept {
  if (leader_loop_ == nullptr || follower_loop_ == nullptr) return;
  const double t = static_cast<double>(tick_) * config_.period_s;
  leader_pose_ = framePose(leader_model_, leader_data_, leader_q_, leader_model_.end_effector);

  // 1. The operator's hand.
  if (operator_ != nullptr && hand_ != nullptr) {
    hand_wrench_ = operator_->wrench(t, leader_pose_, tick_ == 0 ? 0.0 : config_.period_s);
    hand_->applyHandWrench(hand_wrench_);
    stats_.hand_max = std::fmax(stats_.hand_max, hand_wrench_.head<3>().norm());
  }

  // 2. Faults: injected (tests), then either arm's safe state spreads to the other.
  if (config_.inject_fault_at_s >= 0.0 && !fault_injected_ && t >= config_.inject_fault_at_s) {
    fault_injected_ = true;
    (config_.inject_fault_side == Side::kLeader ? leader_loop_ : follower_loop_)->requestFault();
  }
  leader_loop_->latestState(leader_record_);
  const std::uint64_t follower_ticks = follower_loop_->latestState(follower_record_);
  const bool leader_faulted = (leader_record_.flags & loop::kLoopFlagFault) != 0;
  const bool follower_faulted = (follower_record_.flags & loop::kLoopFlagFault) != 0;
  if (leader_faulted && !fault_sent_to_follower_) {
    fault_sent_to_follower_ = true;
    follower_loop_->requestFault();
  }
  if (follower_faulted && !fault_sent_to_leader_) {
    fault_sent_to_leader_ = true;
    leader_loop_->requestFault();
  }
  const bool faulted = leader_faulted || follower_faulted;

  // 3. Feedback: what the follower exerts on its environment is minus what it measures.
  contact_.latest(contact_sample_);
  followerWrench();
  feedback_input_.wrench = -follower_wrench_;
  const int n = static_cast<int>(feedback_input_.torque.size());
  if (contact_sample_.dof == n) {
    for (int i = 0; i < n; ++i) feedback_input_.torque[i] = -contact_sample_.tau_external[i];
  }
  leader_law_.publishFeedback(feedback_input_);
  reflected_.setZero();
  if (config_.feedback.mode == control::FeedbackMode::kWrench) {
    reflected_.head<3>() = -config_.feedback.gain *
                           deadband(feedback_input_.wrench.head<3>(), config_.feedback.deadband);
    reflected_.tail<3>() = -config_.feedback.gain *
                           deadband(feedback_input_.wrench.tail<3>(), config_.feedback.deadband);
  } else if (config_.feedback.mode == control::FeedbackMode::kJoint) {
    // Joint mode reflects torques; the equivalent force is that of the follower's wrench.
    reflected_.head<3>() = -config_.feedback.gain * feedback_input_.wrench.head<3>();
  }
  const double contact_force = Vector3d(feedback_input_.wrench.head<3>()).norm();
  const double reflected_force = reflected_.head<3>().norm();
  ++stats_.ticks;
  stats_.contact_sum_sq += contact_force * contact_force;
  stats_.contact_max = std::fmax(stats_.contact_max, contact_force);
  stats_.feedback_sum_sq += reflected_force * reflected_force;
  stats_.feedback_max = std::fmax(stats_.feedback_max, reflected_force);

  // 4. Stream, and when the follower took what was streamed.
  if (config_.mode == TeleopMode::kPose) matchLatency();
  stream_tick_ = false;
  if (!faulted) stream(t);
  streamGripper(t, stream_tick_ && !faulted);

  // 5. Tracking: the follower's end effector against where the leader says it should be now.
  if (!faulted && follower_ticks > 0) {
    const Transform wanted = mapping_.followerTarget(leader_pose_);
    const Vector3d position(follower_record_.ee_position[0], follower_record_.ee_position[1],
                            follower_record_.ee_position[2]);
    const Eigen::Quaterniond q(follower_record_.ee_quaternion[3], follower_record_.ee_quaternion[0],
                               follower_record_.ee_quaternion[1],
                               follower_record_.ee_quaternion[2]);
    stats_.tracking.add((wanted.translation - position).norm(),
                        so3Log(wanted.rotation * q.toRotationMatrix().transpose()).norm());
  }
  record(t, tau, follower_ticks);
  ++tick_;
}

void TeleopBridge::followerWrench() noexcept {
  if (config_.wrench_source == WrenchSource::kSensor && contact_sample_.has_wrench) {
    for (int i = 0; i < 6; ++i) follower_wrench_[i] = contact_sample_.wrench[i];
    return;
  }
  const int m = follower_model_.dof();
  if (!contact_sample_.has_external_torque || contact_sample_.dof != m) {
    follower_wrench_.setZero();
    return;
  }
  for (int i = 0; i < m; ++i) {
    follower_q_[i] = contact_sample_.q[i];
    follower_tau_external_[i] = contact_sample_.tau_external[i];
  }
  // tau_ext = J^T F, solved for F by damped least squares: exact for contacts on the last
  // link of an arm with at least six joints, away from singularities.
  const Matrix6X& jacobian =
      frameJacobian(follower_model_, follower_data_, follower_q_, follower_model_.end_effector,
                    ReferenceFrame::kLocalWorldAligned);
  Matrix6 normal;
  normal.noalias() = jacobian * jacobian.transpose();
  normal.diagonal().array() += 1e-6;
  Vector6 rhs;
  rhs.noalias() = jacobian * follower_tau_external_;
  follower_wrench_ = normal.ldlt().solve(rhs);
}

void TeleopBridge::stopped() noexcept {
  if (leader_loop_ == nullptr || follower_loop_ == nullptr) return;
  leader_loop_->latestState(leader_record_);
  if ((leader_record_.flags & loop::kLoopFlagFault) != 0 && !fault_sent_to_follower_) {
    fault_sent_to_follower_ = true;
    follower_loop_->requestFault();
  }
}

void TeleopBridge::stream(double t) noexcept {
  if (config_.mode == TeleopMode::kPose) filterLeaderTwist();
  const bool every_tick = config_.stream_rate_hz <= 0.0;
  if (!every_tick && t + 1e-9 < next_stream_t_) return;
  if (!every_tick) {
    next_stream_t_ += 1.0 / config_.stream_rate_hz;
    if (next_stream_t_ <= t) next_stream_t_ = t + 1.0 / config_.stream_rate_hz;  // no bursts
  }
  bool published = false;
  if (config_.mode == TeleopMode::kPose) {
    streamed_target_ = mapping_.followerTarget(leader_pose_);
    published = follower_targets_->publishTrajectory(leaderMotion(every_tick));
    if (published) {
      pending_t_[pending_next_] = t;
      pending_x_[pending_next_] = streamed_target_.translation.x();
      pending_y_[pending_next_] = streamed_target_.translation.y();
      pending_z_[pending_next_] = streamed_target_.translation.z();
      pending_next_ = (pending_next_ + 1) % kPending;
    }
  } else {
    joint_target_.q = leader_q_;
    joint_target_.qd = leader_qd_;
    published = follower_targets_->publishJoint(joint_target_);
    streamed_target_ = mapping_.followerTarget(leader_pose_);
  }
  if (published) ++stats_.stream_messages;
  stream_tick_ = true;
}

void TeleopBridge::filterLeaderTwist() noexcept {
  // The leader's end-effector twist J qd, every tick, through a first-order low-pass of
  // kTwistTimeConstantS: a simulated arm's joint velocities ring at a few hundred hertz, and
  // the follower's reference carries this velocity forward for a tenth of a second.
  constexpr double kTwistTimeConstantS = 0.02;
  const Matrix6X& jacobian =
      frameJacobian(leader_model_, leader_data_, leader_q_, leader_model_.end_effector,
                    ReferenceFrame::kLocalWorldAligned);
  const Vector6 twist = jacobian * leader_qd_;
  const double a = config_.period_s / (kTwistTimeConstantS + config_.period_s);
  leader_twist_ = tick_ == 0 ? twist : Vector6((1.0 - a) * leader_twist_ + a * twist);
}

const loop::TargetTrajectory& TeleopBridge::leaderMotion(bool every_tick) noexcept {
  // The leader's pose now and where its velocity takes it over the next stream intervals, on
  // the follower's clock (its newest tick is this tick, give or take one): the follower's
  // reference passes over the points its lead time has left behind and runs through the rest
  // at the leader's velocity, with no step between two messages.
  Vector6 twist = leader_twist_;
  twist.head<3>() *= mapping_.config().scale;
  const double interval = every_tick ? config_.period_s : 1.0 / config_.stream_rate_hz;
  loop::TargetTrajectory& motion = *leader_motion_;
  motion.space = loop::TrajectorySpace::kPose;
  motion.has_stamp = true;
  motion.stamp = follower_record_.t + config_.period_s;
  // Long enough to reach past the follower's min_lead at any stream rate.
  const int points =
      std::clamp(static_cast<int>(std::ceil(0.15 / interval)) + 2, 3, loop::kMaxTrajectoryPoints);
  motion.size = points;
  for (int i = 0; i < points; ++i) {
    loop::TrajectoryPoint& point = motion.points[static_cast<std::size_t>(i)];
    const double dt = i * interval;
    point.t = dt;
    point.pose.translation = streamed_target_.translation + dt * twist.head<3>();
    point.pose.rotation = so3Exp(dt * twist.tail<3>()) * streamed_target_.rotation;
    point.has_velocity = true;
    point.twist = twist;
  }
  return motion;
}

void TeleopBridge::streamGripper(double t, bool stream_tick) noexcept {
  if (leader_gripper_ && operator_ != nullptr) {
    const double trigger = operator_->gripperValue(t);
    if (trigger != leader_trigger_) {
      const control::GripperParameters& p = *leader_loop_->gripper();
      leader_gripper_->publishGripper({control::openingFromValue(p, trigger), 0.0, 0.0});
      leader_trigger_ = trigger;
    }
  }
  const auto& follower = follower_loop_->gripper();
  if (!follower) return;
  if ((follower_record_.flags & loop::kLoopFlagGripper) != 0) {
    stats_.follower_grasp_force_max =
        std::fmax(stats_.follower_grasp_force_max, follower_record_.gripper_force);
    if (follower_record_.gripper_grasp == static_cast<std::uint32_t>(control::GraspState::kHeld))
      stats_.follower_held_s += config_.period_s;
    stats_.follower_grasp = follower_record_.gripper_grasp;
  }
  if (!stream_tick) return;
  // The leader's gripper as measured (a leader with a hand, or a trigger), else the operator's
  // trigger itself; nothing to stream without either.
  double value = -1.0;
  if (const auto& leader = leader_loop_->gripper();
      leader && (leader_record_.flags & loop::kLoopFlagGripper) != 0) {
    value = control::valueFromOpening(*leader, leader_record_.gripper_opening);
  } else if (operator_ != nullptr) {
    value = operator_->gripperValue(t);
  }
  if (value < 0.0) return;
  value = std::fmin(1.0, std::fmax(0.0, value));
  follower_targets_->publishGripper({control::openingFromValue(*follower, value), 0.0, 0.0});
}

void TeleopBridge::matchLatency() noexcept {
  const double* p = follower_record_.target_position;
  for (int k = 0; k < kPending; ++k) {
    if (pending_t_[k] <= newest_matched_t_) continue;
    if (p[0] == pending_x_[k] && p[1] == pending_y_[k] && p[2] == pending_z_[k] &&
        follower_record_.t >= pending_t_[k]) {
      const double latency = follower_record_.t - pending_t_[k] + config_.period_s;
      newest_matched_t_ = pending_t_[k];
      ++stats_.latency_samples;
      stats_.latency_sum_s += latency;
      stats_.latency_max_s = std::fmax(stats_.latency_max_s, latency);
    }
  }
}

void TeleopBridge::record(double t, const VectorX& tau, std::uint64_t follower_ticks) noexcept {
  if (ring_ == nullptr) return;
  TeleopRecord& r = row_;
  const int n = static_cast<int>(leader_q_.size());
  const int m = follower_model_.dof();  // the record is empty before the follower's first tick
  r.t = t;
  r.leader_dof = n;
  r.follower_dof = m;
  r.leader_flags = leader_record_.flags;
  r.follower_flags = follower_record_.flags;
  r.follower_gripper = follower_loop_ != nullptr && follower_loop_->gripper().has_value();
  r.follower_gripper_opening = follower_record_.gripper_opening;
  r.follower_gripper_target = follower_record_.gripper_target;
  r.follower_gripper_force = follower_record_.gripper_force;
  r.follower_gripper_grasp = follower_record_.gripper_grasp;
  if (r.follower_gripper && follower_ticks == 0) {  // before its first tick: where it starts
    r.follower_gripper_opening = r.follower_gripper_target =
        follower_loop_->initialState().gripper.opening;
    r.follower_gripper_force = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    r.leader_q[i] = leader_q_[i];
    r.leader_qd[i] = leader_qd_[i];
    r.leader_tau_cmd[i] = i < tau.size() ? tau[i] : 0.0;
  }
  copyPose(leader_pose_, r.leader_position, r.leader_quaternion);
  leader_law_.latestFeedbackTorque(feedback_torque_);
  for (int i = 0; i < n; ++i)
    r.feedback_tau[i] = i < feedback_torque_.dof ? feedback_torque_.tau[i] : 0.0;
  for (int i = 0; i < 6; ++i) {
    r.hand_wrench[i] = hand_wrench_[i];
    r.feedback_wrench[i] = reflected_[i];
    r.follower_wrench[i] = follower_wrench_[i];
  }
  if (follower_ticks > 0) {
    for (int i = 0; i < m; ++i) {
      r.follower_q[i] = follower_record_.q[i];
      r.follower_qd[i] = follower_record_.qd[i];
      r.follower_tau_cmd[i] = follower_record_.tau_cmd[i];
    }
    for (int i = 0; i < 3; ++i) r.follower_position[i] = follower_record_.ee_position[i];
    for (int i = 0; i < 4; ++i) r.follower_quaternion[i] = follower_record_.ee_quaternion[i];
  } else {
    // Before the follower's first tick: the state its loop started from (read-only by now).
    const loop::BackendState& initial = follower_loop_->initialState();
    for (int i = 0; i < m; ++i) {
      r.follower_q[i] = initial.q[i];
      r.follower_qd[i] = initial.qd[i];
      r.follower_tau_cmd[i] = 0.0;
    }
    copyPose(follower_loop_->initialPose(), r.follower_position, r.follower_quaternion);
  }
  copyPose(streamed_target_, r.target_position, r.target_quaternion);
  if (config_.wait_for_record_space) {
    const timespec pause{0, 50'000};
    // The writer drains it every 5 ms; a writer gone for 0.1 s costs rows, not a hang.
    for (int waits = 0; ring_->full() && waits < 2000; ++waits) nanosleep(&pause, nullptr);
  }
  if (!ring_->push(r)) ++stats_.record_drops;
}

}  // namespace crisp::teleop
