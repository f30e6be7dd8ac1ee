// The parts of the teleop coupling, in process: the leader-to-follower pose map, the virtual
// operator's hand, and the lockstep of two free-running loops.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "crisp/algorithms/lie.hpp"
#include "crisp/teleop/lockstep.hpp"
#include "crisp/teleop/pose_mapping.hpp"
#include "crisp/teleop/virtual_operator.hpp"

namespace crisp::teleop {
namespace {

Transform pose(const Vector3d& position, const Vector3d& rotation_vector) {
  Transform t;
  t.translation = position;
  t.rotation = so3Exp(rotation_vector);
  return t;
}

TEST(PoseMapping, StartMapsToStartAndMotionIsScaledAndBoxed) {
  const Transform leader_start = pose({0.3, 0.0, 0.5}, {0.1, 0.2, 0.0});
  const Transform follower_start = pose({0.5, 0.1, 0.4}, {3.0, 0.0, 0.0});
  PoseMappingConfig config;
  config.scale = 0.5;
  config.box_half_size = {1.0, 1.0, 0.02};
  const PoseMapping mapping(config, leader_start, follower_start);

  const Transform same = mapping.followerTarget(leader_start);
  EXPECT_LT((same.translation - follower_start.translation).norm(), 1e-12);
  EXPECT_LT(so3Log(same.rotation * follower_start.rotation.transpose()).norm(), 1e-12);

  // 10 cm along x at half scale: 5 cm; 10 cm down: boxed to 2 cm.
  Transform moved = leader_start;
  moved.translation += Vector3d(0.1, 0.0, -0.1);
  const Transform target = mapping.followerTarget(moved);
  EXPECT_NEAR(target.translation.x() - follower_start.translation.x(), 0.05, 1e-12);
  EXPECT_NEAR(target.translation.z() - follower_start.translation.z(), -0.02, 1e-12);

  // A rotation of the leader about base z turns the follower about base z by the same angle.
  Transform turned = leader_start;
  turned.rotation = so3Exp(Vector3d(0, 0, 0.3)) * leader_start.rotation;
  const Transform turned_target = mapping.followerTarget(turned);
  const Vector3d relative = so3Log(turned_target.rotation * follower_start.rotation.transpose());
  EXPECT_LT((relative - Vector3d(0, 0, 0.3)).norm(), 1e-12);
}

TEST(VirtualOperator, PathsStartAtTheStartAndTheHandPullsTowardThePath) {
  const Transform start = pose({0.3, 0.0, 0.5}, {0, 0, 0});
  for (const char* name : {"line", "circle", "pick-place", "press"}) {
    OperatorConfig config;
    config.path = parseOperatorPath(name);
    EXPECT_STREQ(operatorPathName(config.path), name);
    VirtualOperator op(config, start);
    EXPECT_LT((op.handPosition(0.0) - start.translation).norm(), 1e-12) << name;
    // The path leaves the start: somewhere in the first two periods it is > 5 cm away.
    double furthest = 0.0;
    for (double t = 0; t < 8.0; t += 0.01)
      furthest = std::fmax(furthest, (op.handPosition(t) - start.translation).norm());
    EXPECT_GT(furthest, 0.05) << name;
    // At rest at the start pose the wrench is the spring toward the hand: k (p_hand - p).
    VirtualOperator fresh(config, start);
    const double t = 2.0;
    const Vector6 w = fresh.wrench(t, start, 0.0);
    const Vector3d expected = config.stiffness * (fresh.handPosition(t) - start.translation);
    EXPECT_LT((w.head<3>() - expected).norm(), 1e-9) << name;
    EXPECT_LT(w.tail<3>().norm(), 1e-12) << name;  // orientation held: no twist, no torque
  }
  EXPECT_THROW(parseOperatorPath("zigzag"), std::invalid_argument);
}

// With a cube in the follower's scene the hand comes over it, goes down to it, stays there
// while the trigger closes, carries it 2 size along y, stays at the bottom of the second
// descent while the trigger opens, and comes back: 11 segments of a quarter period.
TEST(VirtualOperator, PickPlaceGoesDownToThePickPointAndTriggersThere) {
  const Transform start = pose({0.3, 0.0, 0.5}, {0, 0, 0});
  OperatorConfig config;
  config.path = OperatorPath::kPickPlace;
  config.has_pick_offset = true;
  config.pick_offset = Vector3d(0.02, -0.01, -0.09);
  config.period = 4.0;  // 1 s a segment
  const VirtualOperator op(config, start);
  const Vector3d above_pick = start.translation + Vector3d(0.02, -0.01, 0.0);
  const Vector3d pick = start.translation + config.pick_offset;
  const Vector3d place = pick + Vector3d(0, 2 * config.size, 0);
  // Over the cube first, at the start's height: the descent is vertical.
  EXPECT_LT((op.handPosition(1.0) - above_pick).norm(), 1e-12);
  for (double t = 1.0; t <= 2.0; t += 0.01) {
    EXPECT_NEAR(op.handPosition(t).x(), above_pick.x(), 1e-12) << t;
    EXPECT_NEAR(op.handPosition(t).y(), above_pick.y(), 1e-12) << t;
  }
  for (double t : {2.0, 3.0, 4.0})  // still at the bottom while the hand closes
    EXPECT_LT((op.handPosition(t) - pick).norm(), 1e-12) << t;
  EXPECT_LT((op.handPosition(5.0) - above_pick).norm(), 1e-12);
  for (double t : {7.0, 8.0, 9.0})  // still at the bottom while it opens
    EXPECT_LT((op.handPosition(t) - place).norm(), 1e-12) << t;
  EXPECT_LT((op.handPosition(11.0) - start.translation).norm(), 1e-12);
  // Continuous: no step between samples 1 ms apart.
  for (double t = 0.0; t < 11.0; t += 0.001)
    ASSERT_LT((op.handPosition(t + 0.001) - op.handPosition(t)).norm(), 1e-3) << t;
  EXPECT_EQ(op.gripperValue(1.99), 1.0);
  EXPECT_EQ(op.gripperValue(2.0), 0.0);  // closing once at the bottom of the first descent
  EXPECT_EQ(op.gripperValue(6.99), 0.0);
  EXPECT_EQ(op.gripperValue(7.0), 1.0);   // opened once at the bottom of the second
  EXPECT_EQ(op.gripperValue(13.5), 0.0);  // and again in the next cycle
  // Without a cube: down by the size, and no horizontal move to a pick point.
  OperatorConfig bare = config;
  bare.has_pick_offset = false;
  const VirtualOperator plain(bare, start);
  EXPECT_LT((plain.handPosition(3.0) - (start.translation - Vector3d(0, 0, bare.size))).norm(),
            1e-12);
  OperatorConfig circle;
  EXPECT_EQ(VirtualOperator(circle, start).gripperValue(1.0), 1.0);
}

TEST(VirtualOperator, PressGoesTheDepthAlongTheDirectionAndHolds) {
  const Transform start = pose({0.3, 0.0, 0.5}, {0, 0, 0});
  OperatorConfig config;
  config.path = OperatorPath::kPress;
  config.press_depth = 0.15;
  const VirtualOperator op(config, start);
  EXPECT_LT((op.handPosition(3.0) - (start.translation - Vector3d(0, 0, 0.15))).norm(), 1e-12);
  EXPECT_LT((op.handPosition(9.0) - op.handPosition(3.0)).norm(), 1e-12);
}

TEST(VirtualOperator, DampingOpposesVelocity) {
  const Transform start = pose({0.3, 0.0, 0.5}, {0, 0, 0});
  OperatorConfig config;
  config.path = OperatorPath::kPress;
  config.stiffness = 0.0;
  config.damping = 10.0;
  VirtualOperator op(config, start);
  op.wrench(0.0, start, 0.0);
  Transform moved = start;
  moved.translation.x() += 0.001;  // 1 m/s along x over 1 ms
  const Vector6 w = op.wrench(0.001, moved, 0.001);
  EXPECT_NEAR(w[0], -10.0, 1e-9);
}

// Tick by tick in turn: 0's tick k, 1's tick k, 0's tick k + 1, ... Never both inside a
// tick at once, and the participant left alone after the other leaves runs on.
TEST(Lockstep, TicksRunInTurnOneAtATimeAndLeavingReleases) {
  Lockstep lockstep;
  constexpr int kTicks = 2000;
  std::vector<int> order(2 * kTicks, -1);  // who ran the n-th turn (only one writer at a time)
  std::atomic<int> turns{0}, inside{0}, overlaps{0};
  auto participant = [&](int me, int count) {
    for (int k = 0; k < count; ++k) {
      lockstep.takeTurn(me, static_cast<std::uint64_t>(k));
      if (inside.fetch_add(1) != 0) overlaps.fetch_add(1);
      order[static_cast<std::size_t>(turns.load())] = me * kTicks * 2 + k;
      turns.fetch_add(1);
      std::this_thread::yield();  // give the other every chance to barge in
      inside.fetch_sub(1);
    }
    lockstep.leave(me);
  };
  // The second participant stops halfway; the first must still finish.
  std::thread b(participant, 1, kTicks / 2);  // started first, as the follower is
  std::thread a(participant, 0, kTicks);
  a.join();
  b.join();
  EXPECT_EQ(overlaps.load(), 0);
  ASSERT_EQ(turns.load(), kTicks + kTicks / 2);
  for (int k = 0; k < kTicks / 2; ++k) {
    ASSERT_EQ(order[static_cast<std::size_t>(2 * k)], k) << "turn " << 2 * k;
    ASSERT_EQ(order[static_cast<std::size_t>(2 * k + 1)], kTicks * 2 + k) << "turn " << 2 * k + 1;
  }
  for (int k = kTicks / 2; k < kTicks; ++k)
    ASSERT_EQ(order[static_cast<std::size_t>(kTicks / 2 + k)], k);
}

}  // namespace
}  // namespace crisp::teleop
