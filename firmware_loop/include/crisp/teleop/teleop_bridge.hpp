#pragma once
// The leader-to-follower coupling of `crisp teleop`, run on the leader's loop thread just
// before each of its writes (a TickHook of the leader's backend):
//   1. the virtual operator's hand force (simulation) goes to the leader's plant;
//   2. the leader's end-effector pose and velocity (pose mode: a short trajectory, the
//      velocity carried forward) or joints (joint mode) are streamed into the follower's
//      target mailboxes, the ones a policy would use, at the stream rate;
//   3. the follower's action on its environment goes to the leader law's feedback input;
//   4. a fault on either arm puts the other into its safe state;
//   5. tracking, stream and feedback statistics, and a record row per tick.
// No heap, no lock, no throw, no I/O in any of it.
#include <cstdint>
#include <memory>
#include <optional>

#include "crisp/control/parameters.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/loop_statistics.hpp"
#include "crisp/loop/spsc_ring.hpp"
#include "crisp/loop/target_publisher.hpp"
#include "crisp/model/data.hpp"
#include "crisp/model/model.hpp"
#include "crisp/teleop/contact_tap.hpp"
#include "crisp/teleop/coupled_backend.hpp"
#include "crisp/teleop/leader_law.hpp"
#include "crisp/teleop/pose_mapping.hpp"
#include "crisp/teleop/teleop_record.hpp"
#include "crisp/teleop/virtual_operator.hpp"

namespace crisp::teleop {

enum class TeleopMode { kPose, kJoint };

// Where the operator's hand force goes: the simulated leader's external wrench.
class HandActuator {
 public:
  virtual ~HandActuator() = default;
  virtual void applyHandWrench(const Vector6& wrench) noexcept = 0;
};

enum class Side : std::uint8_t { kLeader, kFollower };

// Where the follower's wrench comes from: its F/T sensor (the estimate when it has none), or
// always the estimate from its external joint torque, tau_ext = J^T F.
enum class WrenchSource : std::uint8_t { kSensor, kEstimate };

struct BridgeConfig {
  TeleopMode mode = TeleopMode::kPose;
  double stream_rate_hz = 30.0;          // 0: every tick
  double period_s = 0.001;               // the leader's loop period
  control::FeedbackParameters feedback;  // as the leader's controller applies it
  WrenchSource wrench_source = WrenchSource::kSensor;
  PoseMappingConfig mapping;
  // With free-running simulations only: wait for record ring space rather than drop a row.
  bool wait_for_record_space = false;
  // Test hook (--inject-fault): an external fault on one side at this time (< 0: none).
  double inject_fault_at_s = -1.0;
  Side inject_fault_side = Side::kLeader;
};

struct TeleopStatistics {
  loop::TrackingStatistics tracking;  // follower end effector vs the mapped leader pose, now
  std::uint64_t stream_messages = 0;
  std::uint64_t latency_samples = 0;
  double latency_sum_s = 0.0, latency_max_s = 0.0;  // leader sample to the follower's tick
  std::uint64_t ticks = 0;
  double feedback_sum_sq = 0.0, feedback_max = 0.0;  // |reflected force| (N)
  double contact_sum_sq = 0.0, contact_max = 0.0;    // |environment force on the follower| (N)
  double hand_max = 0.0;                             // |operator hand force| (N)
  // The follower's gripper, when it has one (its target streamed from the leader's gripper or
  // the operator's trigger): its largest grasp force, the time it held an object, its last
  // verdict (control::GraspState).
  bool follower_gripper = false;
  double follower_grasp_force_max = 0.0;  // N
  double follower_held_s = 0.0;
  std::uint32_t follower_grasp = 0;
  std::uint64_t record_drops = 0;
};

class TeleopBridge final : public TickHook {
 public:
  // Everything passed in must outlive the bridge. op and hand may be null (no virtual
  // operator); ring may be null (no recording).
  TeleopBridge(const BridgeConfig& config, const Model& leader_model, const Model& follower_model,
               const Transform& leader_start, const Transform& follower_start,
               LeaderLaw& leader_law, const ContactTap& contact, VirtualOperator* op,
               HandActuator* hand, loop::SpscRing<TeleopRecord>* ring);
  // Before starting the loops. Claims the follower's pose (pose mode) or joint (joint mode)
  // target mailbox as "teleop leader": throws loop::ClaimError if another writer holds it.
  void connect(loop::ControlLoop& leader, loop::ControlLoop& follower);

  void afterRead(const loop::BackendState& state, loop::BackendStatus status) noexcept override;
  void beforeWrite(const VectorX& tau) noexcept override;
  // The leader's loop ended: if it ended in its safe state (e.g. at the very tick of its
  // fault), the follower goes there too.
  void stopped() noexcept override;

  // Read after both loops have stopped.
  const TeleopStatistics& statistics() const noexcept { return stats_; }

 private:
  void followerWrench() noexcept;
  void stream(double t) noexcept;
  const loop::TargetTrajectory& leaderMotion(bool every_tick) noexcept;
  void filterLeaderTwist() noexcept;
  void matchLatency() noexcept;
  // The operator's trigger to the leader's gripper, the leader's gripper to the follower's.
  void streamGripper(double t, bool stream_tick) noexcept;
  void record(double t, const VectorX& tau, std::uint64_t follower_ticks) noexcept;

  BridgeConfig config_;
  const Model& leader_model_;
  const Model& follower_model_;
  Data leader_data_;
  Data follower_data_;
  PoseMapping mapping_;
  LeaderLaw& leader_law_;
  const ContactTap& contact_;
  VirtualOperator* operator_;
  HandActuator* hand_;
  loop::SpscRing<TeleopRecord>* ring_;
  loop::ControlLoop* leader_loop_ = nullptr;
  loop::ControlLoop* follower_loop_ = nullptr;
  std::optional<loop::TargetPublisher> follower_targets_;  // from connect()
  std::optional<loop::TargetPublisher> leader_gripper_;    // the operator's trigger
  double leader_trigger_ = -1.0;                           // the last one sent

  // Leader-thread state.
  VectorX leader_q_, leader_qd_;
  Transform leader_pose_;
  Transform streamed_target_;
  std::unique_ptr<loop::TargetTrajectory> leader_motion_;  // pose mode's stream, reused
  Vector6 leader_twist_ = Vector6::Zero();                 // low-passed J qd (base axes)
  loop::JointTarget joint_target_;
  FeedbackInput feedback_input_;
  Vector6 hand_wrench_ = Vector6::Zero();
  Vector6 reflected_ = Vector6::Zero();
  Vector6 follower_wrench_ = Vector6::Zero();  // the environment on the follower
  VectorX follower_q_, follower_tau_external_;
  ContactSample contact_sample_;
  FeedbackTorqueSample feedback_torque_;
  loop::TickRecord leader_record_, follower_record_;
  TeleopRecord row_;
  std::uint64_t tick_ = 0;
  double next_stream_t_ = 0.0;
  bool stream_tick_ = false;  // stream() published this tick
  bool fault_sent_to_leader_ = false, fault_sent_to_follower_ = false, fault_injected_ = false;
  // Recent publishes, to find when the follower took each one (pose mode).
  static constexpr int kPending = 8;
  double pending_t_[kPending] = {};
  double pending_x_[kPending] = {}, pending_y_[kPending] = {}, pending_z_[kPending] = {};
  int pending_next_ = 0;
  double newest_matched_t_ = -1.0;
  TeleopStatistics stats_;
};

}  // namespace crisp::teleop
