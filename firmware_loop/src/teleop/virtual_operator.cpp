#include "crisp/teleop/virtual_operator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "crisp/algorithms/lie.hpp"

namespace crisp::teleop {
namespace {

// 0 -> 1 with zero slope at both ends.
double smoothstep(double x) noexcept {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

// The pick-and-place cycle as waypoints, one segment apart: over the pick point, down to it,
// stay while the hand closes, lift, carry sideways, down to place, stay while it opens,
// lift, carry back. Each is {over, across, down}: the fraction of the way over the pick
// point (the cube's offset from the start, horizontally; none without a cube), the sideways
// carry (units of the size, along y) and the depth (the cube's, or the size).
// A person's hand comes over an object before going down to it (fingers that come down on
// its side land on its top), and stays still while the gripper moves (a lift that starts
// before the grasp is firm takes the object along or not depending on a few milliseconds).
// The follower's fingers follow the leader's, streamed, and a grasp is firm once its force
// has built up, about 1.5 s after the trigger: two segments (2 s by default) stay.
struct PickPlaceWaypoint {
  double over, across, down;
};
constexpr PickPlaceWaypoint kPickPlace[] = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {1, 0, 1},
                                            {1, 0, 1}, {1, 0, 0}, {1, 2, 0}, {1, 2, 1},
                                            {1, 2, 1}, {1, 2, 1}, {1, 2, 0}, {0, 0, 0}};
constexpr int kPickPlaceSegments = 11;
constexpr double kCloseAtSegment = 2.0;  // at the bottom of the descent to pick
constexpr double kOpenAtSegment = 7.0;   // at the bottom of the descent to place

}  // namespace

OperatorPath parseOperatorPath(const std::string& name) {
  if (name == "line") return OperatorPath::kLine;
  if (name == "circle") return OperatorPath::kCircle;
  if (name == "pick-place") return OperatorPath::kPickPlace;
  if (name == "press") return OperatorPath::kPress;
  throw std::invalid_argument("unknown operator path '" + name +
                              "'; available: line, circle, pick-place, press");
}

const char* operatorPathName(OperatorPath path) noexcept {
  switch (path) {
    case OperatorPath::kLine:
      return "line";
    case OperatorPath::kCircle:
      return "circle";
    case OperatorPath::kPickPlace:
      return "pick-place";
    case OperatorPath::kPress:
      return "press";
  }
  return "line";
}

VirtualOperator::VirtualOperator(const OperatorConfig& config, const Transform& start_pose)
    : config_(config), start_(start_pose), previous_(start_pose) {}

Vector3d VirtualOperator::handPosition(double t) const noexcept {
  const Vector3d& p0 = start_.translation;
  const double ease = smoothstep(t);  // the first second: from rest, no jerk
  const double omega = 2.0 * std::numbers::pi / config_.period;
  switch (config_.path) {
    case OperatorPath::kLine:
      return p0 + ease * config_.size * std::sin(omega * t) * Vector3d::UnitY();
    case OperatorPath::kCircle:
      return p0 +
             ease * config_.size * Vector3d(std::cos(omega * t) - 1.0, std::sin(omega * t), 0.0);
    case OperatorPath::kPickPlace: {
      const double segment_time = config_.period / 4.0;
      const double cycle = std::fmod(t, segment_time * kPickPlaceSegments) / segment_time;
      const int k = std::min(static_cast<int>(cycle), kPickPlaceSegments - 1);
      const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * (cycle - k));
      const PickPlaceWaypoint& from = kPickPlace[k];
      const PickPlaceWaypoint& to = kPickPlace[k + 1];
      const double over = from.over + s * (to.over - from.over);
      const double across = from.across + s * (to.across - from.across);
      const double down = from.down + s * (to.down - from.down);
      const Vector3d pick =
          config_.has_pick_offset ? config_.pick_offset : Vector3d(0.0, 0.0, -config_.size);
      return p0 +
             Vector3d(pick.x() * over, pick.y() * over + config_.size * across, pick.z() * down);
    }
    case OperatorPath::kPress:
      return p0 + smoothstep(t / 1.5) * config_.press_depth * config_.press_direction.normalized();
  }
  return p0;
}

double VirtualOperator::gripperValue(double t) const noexcept {
  if (config_.path != OperatorPath::kPickPlace) return 1.0;
  const double segment_time = config_.period / 4.0;
  const double cycle = std::fmod(t, segment_time * kPickPlaceSegments) / segment_time;
  // Closed from the bottom of the pick to the bottom of the place; either takes the gripper
  // a few tenths of a second, well within the segment the hand stays there.
  return cycle >= kCloseAtSegment && cycle < kOpenAtSegment ? 0.0 : 1.0;
}

const Vector6& VirtualOperator::wrench(double t, const Transform& ee, double dt) noexcept {
  Vector3d velocity = Vector3d::Zero();
  Vector3d angular_velocity = Vector3d::Zero();
  if (has_previous_ && dt > 0.0) {
    velocity = (ee.translation - previous_.translation) / dt;
    angular_velocity = so3Log(ee.rotation * previous_.rotation.transpose()) / dt;
  }
  previous_ = ee;
  has_previous_ = true;
  const Vector3d stretch = handPosition(t) - ee.translation;
  const Vector3d twist = so3Log(start_.rotation * ee.rotation.transpose());
  wrench_.head<3>() = config_.stiffness * stretch - config_.damping * velocity;
  wrench_.tail<3>() =
      config_.rotational_stiffness * twist - config_.rotational_damping * angular_velocity;
  return wrench_;
}

}  // namespace crisp::teleop
