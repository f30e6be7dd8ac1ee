#include "crisp/loop/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "crisp/algorithms/lie.hpp"

namespace crisp::loop {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The rotation vector of `rotation` nearest to `previous` among its equivalents
// (phi + 2 pi k phi/|phi|): a trajectory that turns through pi stays continuous.
Vector3d unwrappedRotationVector(const Matrix3d& rotation, const Vector3d& previous) noexcept {
  Vector3d phi = so3Log(rotation);
  const double angle = phi.norm();
  if (angle < 1e-9) return phi;
  const Vector3d axis = phi / angle;
  Vector3d best = phi;
  for (const double turn : {-2.0 * kPi, 2.0 * kPi}) {
    const Vector3d candidate = phi + turn * axis;
    if ((candidate - previous).norm() < (best - previous).norm()) best = candidate;
  }
  return best;
}

// Cubic Hermite basis at s in [0, 1] and its first two derivatives in s.
struct Hermite {
  double h00, h10, h01, h11;
  double d00, d10, d01, d11;
  double a00, a10, a01, a11;
};

Hermite hermite(double s) noexcept {
  const double s2 = s * s;
  const double s3 = s2 * s;
  return {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s,    -2 * s3 + 3 * s2, s3 - s2,
          6 * s2 - 6 * s,      3 * s2 - 4 * s + 1, -6 * s2 + 6 * s,  3 * s2 - 2 * s,
          12 * s - 6,          6 * s - 4,          -12 * s + 6,      6 * s - 2};
}

// Quintic Hermite basis at s in [0, 1] (position, velocity, acceleration at both ends:
// x0, h v0, h^2 a0, h^2 a1, h v1, x1) and its first two derivatives in s.
struct Quintic {
  std::array<double, 6> p, d, a;
};

Quintic quintic(double s) noexcept {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  return {
      {1 - 10 * s3 + 15 * s4 - 6 * s5, s - 6 * s3 + 8 * s4 - 3 * s5,
       0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, 0.5 * s3 - s4 + 0.5 * s5,
       -4 * s3 + 7 * s4 - 3 * s5, 10 * s3 - 15 * s4 + 6 * s5},
      {-30 * s2 + 60 * s3 - 30 * s4, 1 - 18 * s2 + 32 * s3 - 15 * s4,
       s - 4.5 * s2 + 6 * s3 - 2.5 * s4, 1.5 * s2 - 4 * s3 + 2.5 * s4, -12 * s2 + 28 * s3 - 15 * s4,
       30 * s2 - 60 * s3 + 30 * s4},
      {-60 * s + 180 * s2 - 120 * s3, -36 * s + 96 * s2 - 60 * s3, 1 - 9 * s + 18 * s2 - 10 * s3,
       3 * s - 12 * s2 + 10 * s3, -24 * s + 84 * s2 - 60 * s3, 60 * s - 180 * s2 + 120 * s3}};
}

}  // namespace

ReferenceTrajectory::Knot ReferenceTrajectory::cubicStartAcceleration(
    const Knot& x0, const Knot& m0, const Knot& x1, const Knot& m1, double h) noexcept {
  return (6.0 * (x1 - x0) - 4.0 * h * m0 - 2.0 * h * m1) / (h * h);
}

double ReferenceTrajectory::segmentAcceleration(const Knot& x0, const Knot& v0, const Knot& a0,
                                                const Knot& x1, const Knot& v1, const Knot& a1,
                                                double h) const noexcept {
  // The quintic's acceleration is a cubic in s: sampled finely enough to bound it within 1 %.
  constexpr int kSamples = 32;
  double largest = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const Quintic b = quintic(static_cast<double>(i) / kSamples);
    const Knot a = (b.a[0] * x0 + b.a[1] * h * v0 + b.a[2] * h * h * a0 + b.a[3] * h * h * a1 +
                    b.a[4] * h * v1 + b.a[5] * x1) /
                   (h * h);
    if (space_ == TrajectorySpace::kPose) {
      largest = std::max({largest, a.head<3>().norm(), a.segment<3>(3).norm()});
    } else {
      largest = std::max(largest, a.cwiseAbs().maxCoeff());
    }
  }
  return largest;
}

int ReferenceTrajectory::start(const TargetTrajectory& trajectory, double now,
                               const ReferenceState& from, const ReferenceLimits& limits) noexcept {
  space_ = trajectory.space;
  const bool pose = space_ == TrajectorySpace::kPose;
  dimension_ = pose ? 6 : static_cast<int>(from.q.size());
  const int count = trajectory.size;
  const double base = trajectory.has_stamp ? trajectory.stamp : now;

  // The points in knot coordinates: poses relative to the orientation at the switch.
  if (pose) anchor_ = from.pose.rotation;
  Vector3d previous_phi = Vector3d::Zero();
  gripper_points_ = 0;
  for (int i = 0; i < count; ++i) {
    const TrajectoryPoint& point = trajectory.points[static_cast<std::size_t>(i)];
    const std::size_t k = static_cast<std::size_t>(i);
    point_times_[k] = base + point.t;
    Knot& x = point_positions_[k];
    Knot& v = point_velocities_[k];
    x.resize(dimension_);
    v.resize(dimension_);
    if (pose) {
      const Vector3d phi =
          unwrappedRotationVector(anchor_.transpose() * point.pose.rotation, previous_phi);
      previous_phi = phi;
      x << point.pose.translation, phi;
      if (point.has_velocity) {
        v << point.twist.head<3>(),
            so3LeftJacobianInverse(phi) * (anchor_.transpose() * point.twist.tail<3>());
      }
    } else {
      x = point.q;
      if (point.has_velocity) v = point.qd;
    }
    if (point.has_gripper) {
      gripper_times_[static_cast<std::size_t>(gripper_points_)] = point_times_[k];
      gripper_openings_[static_cast<std::size_t>(gripper_points_)] = point.gripper_opening;
      ++gripper_points_;
    }
  }
  // Tangents the writer did not give: the slope through the neighbours; zero at the end.
  for (int i = 0; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (trajectory.points[k].has_velocity && i + 1 < count) continue;
    if (i + 1 == count) {
      point_velocities_[k].setZero();
    } else if (i == 0) {
      point_velocities_[k] =
          (point_positions_[1] - point_positions_[0]) / (point_times_[1] - point_times_[0]);
    } else {
      point_velocities_[k] = (point_positions_[k + 1] - point_positions_[k - 1]) /
                             (point_times_[k + 1] - point_times_[k - 1]);
    }
  }

  // The first knot: the reference in force now.
  times_[0] = now;
  positions_[0].resize(dimension_);
  velocities_[0].resize(dimension_);
  // At phi = 0 the rotation vector's rates are the angular ones in the anchor's axes (the rate
  // of J_l there is skew(phi') / 2, which leaves phi' itself unchanged).
  start_acceleration_.resize(dimension_);
  if (pose) {
    positions_[0] << from.pose.translation, Vector3d::Zero();
    velocities_[0] << from.twist.head<3>(), anchor_.transpose() * from.twist.tail<3>();
    start_acceleration_ << from.acceleration.head<3>(),
        anchor_.transpose() * from.acceleration.tail<3>();
  } else {
    positions_[0] = from.q;
    velocities_[0] = from.qd.size() == dimension_ ? from.qd : Knot(Knot::Zero(dimension_));
    start_acceleration_ = from.qdd.size() == dimension_ ? from.qdd : Knot(Knot::Zero(dimension_));
  }

  // The first point to head for: ahead by min_lead, and reachable within max_acceleration.
  int first = 0;
  while (first < count && point_times_[static_cast<std::size_t>(first)] < now + limits.min_lead)
    ++first;
  double arrival_shift = 0.0;  // for a trajectory wholly behind: its last point, later
  if (first == count) {
    first = count - 1;
    arrival_shift = now + limits.min_lead - point_times_[static_cast<std::size_t>(first)];
  }
  // The first segment ends with the acceleration the next one starts with (at rest: none).
  const auto endAcceleration = [&](int k) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (k + 1 >= count) return Knot(Knot::Zero(dimension_));
    return cubicStartAcceleration(point_positions_[i], point_velocities_[i],
                                  point_positions_[i + 1], point_velocities_[i + 1],
                                  point_times_[i + 1] - point_times_[i]);
  };
  while (true) {
    const std::size_t k = static_cast<std::size_t>(first);
    const double h = point_times_[k] + arrival_shift - now;
    first_knot_acceleration_ = endAcceleration(first);
    if (segmentAcceleration(positions_[0], velocities_[0], start_acceleration_, point_positions_[k],
                            point_velocities_[k], first_knot_acceleration_,
                            h) <= limits.max_acceleration) {
      break;
    }
    if (first + 1 < count) {
      ++first;
    } else {
      // The last point: later until the bound holds (the acceleration falls as 1/h^2).
      arrival_shift += std::max(h, 1e-3);
      if (arrival_shift > kMaxTrajectoryHorizonS) break;
    }
  }

  knots_ = 1;
  for (int i = first; i < count; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const std::size_t j = static_cast<std::size_t>(knots_);
    times_[j] = point_times_[k] + arrival_shift;
    positions_[j] = point_positions_[k];
    velocities_[j] = point_velocities_[k];
    ++knots_;
  }
  segment_ = 0;
  active_ = true;
  return first;
}

void ReferenceTrajectory::evaluateKnots(double t, Knot& x, Knot& v, Knot& a) noexcept {
  const std::size_t last = static_cast<std::size_t>(knots_ - 1);
  if (t >= times_[last]) {
    x = positions_[last];
    v.setZero(dimension_);
    a.setZero(dimension_);
    return;
  }
  if (t < times_[segment_]) segment_ = 0;
  while (segment_ + 1 < last && times_[segment_ + 1] <= t) ++segment_;
  const std::size_t k = segment_;
  const double h = times_[k + 1] - times_[k];
  const double s = std::clamp((t - times_[k]) / h, 0.0, 1.0);
  const Knot& x0 = positions_[k];
  const Knot& x1 = positions_[k + 1];
  const Knot& m0 = velocities_[k];
  const Knot& m1 = velocities_[k + 1];
  if (k == 0) {  // the quintic from the switch
    const Quintic q = quintic(s);
    const Knot& a0 = start_acceleration_;
    const Knot& a1 = first_knot_acceleration_;
    const double h2 = h * h;
    x = q.p[0] * x0 + q.p[1] * h * m0 + q.p[2] * h2 * a0 + q.p[3] * h2 * a1 + q.p[4] * h * m1 +
        q.p[5] * x1;
    v = (q.d[0] * x0 + q.d[1] * h * m0 + q.d[2] * h2 * a0 + q.d[3] * h2 * a1 + q.d[4] * h * m1 +
         q.d[5] * x1) /
        h;
    a = (q.a[0] * x0 + q.a[1] * h * m0 + q.a[2] * h2 * a0 + q.a[3] * h2 * a1 + q.a[4] * h * m1 +
         q.a[5] * x1) /
        h2;
    return;
  }
  const Hermite b = hermite(s);
  x = b.h00 * x0 + b.h10 * h * m0 + b.h01 * x1 + b.h11 * h * m1;
  v = (b.d00 * x0 + b.d10 * h * m0 + b.d01 * x1 + b.d11 * h * m1) / h;
  a = (b.a00 * x0 + b.a10 * h * m0 + b.a01 * x1 + b.a11 * h * m1) / (h * h);
}

void ReferenceTrajectory::evaluate(double t, ReferenceState& out) noexcept {
  Knot x, v, a;
  evaluateKnots(t, x, v, a);
  if (space_ == TrajectorySpace::kJoint) {
    out.q = x;
    out.qd = v;
    out.qdd = a;
    return;
  }
  const Vector3d phi = x.segment<3>(3);
  const Vector3d phi_rate = v.segment<3>(3);
  out.pose.translation = x.head<3>();
  out.pose.rotation = anchor_ * so3Exp(phi);
  // omega = R_s J_l(phi) phi'; its rate R_s (J_l phi'' + (d/dt J_l) phi'), the second term by
  // a central difference of J_l along phi' (exact to O(step^2); J_l is smooth).
  const Matrix3d jacobian = so3LeftJacobian(phi);
  constexpr double kStep = 1e-4;  // s
  const Matrix3d jacobian_rate =
      (so3LeftJacobian(phi + kStep * phi_rate) - so3LeftJacobian(phi - kStep * phi_rate)) /
      (2.0 * kStep);
  out.twist << v.head<3>(), anchor_ * (jacobian * phi_rate);
  out.acceleration << a.head<3>(),
      anchor_ * (jacobian * a.segment<3>(3) + jacobian_rate * phi_rate);
}

bool ReferenceTrajectory::gripperAt(double t, double& opening) const noexcept {
  bool found = false;
  for (int i = 0; i < gripper_points_ && gripper_times_[static_cast<std::size_t>(i)] <= t; ++i) {
    opening = gripper_openings_[static_cast<std::size_t>(i)];
    found = true;
  }
  return found;
}

}  // namespace crisp::loop
