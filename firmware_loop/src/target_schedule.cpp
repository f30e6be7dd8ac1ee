#include "crisp/loop/target_schedule.hpp"

#include <cmath>

namespace crisp::loop {

TargetSchedule::TargetSchedule(std::vector<ScheduledTarget> samples, double repeat_period)
    : samples_(std::move(samples)), repeat_period_(repeat_period) {
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (samples_[i].t < samples_[i - 1].t)
      throw TargetError("target schedule: sample times must not decrease");
  }
  for (const ScheduledTarget& s : samples_) has_joint_ = has_joint_ || s.has_joint;
}

const ScheduledTarget* TargetSchedule::at(double t, std::size_t& cursor) const noexcept {
  if (samples_.empty()) return nullptr;
  const double local = repeat_period_ > 0.0 ? std::fmod(t, repeat_period_) : t;
  if (cursor >= samples_.size() || samples_[cursor].t > local) cursor = 0;
  if (samples_[0].t > local) return nullptr;
  while (cursor + 1 < samples_.size() && samples_[cursor + 1].t <= local) ++cursor;
  return &samples_[cursor];
}

bool TargetSchedule::window(double t, std::size_t cursor, TargetTrajectory& out) const noexcept {
  if (cursor >= samples_.size()) return false;
  const bool joint = has_joint_;
  const bool repeats = repeat_period_ > 0.0;
  const double cycle = repeats ? t - std::fmod(t, repeat_period_) : 0.0;
  out.space = joint ? TrajectorySpace::kJoint : TrajectorySpace::kPose;
  out.has_stamp = true;
  out.stamp = cycle + samples_[cursor].t;
  out.size = 0;
  double offset = cycle;
  std::size_t index = cursor;
  while (out.size < kMaxTrajectoryPoints) {
    if (index == samples_.size()) {
      if (!repeats) break;
      index = 0;
      offset += repeat_period_;
    }
    const ScheduledTarget& sample = samples_[index++];
    if (joint ? !sample.has_joint : !sample.has_pose) continue;
    const double time = offset + sample.t - out.stamp;
    if (out.size > 0 && !(time > out.points[static_cast<std::size_t>(out.size - 1)].t)) continue;
    TrajectoryPoint& point = out.points[static_cast<std::size_t>(out.size++)];
    point.t = time;
    point.has_velocity = false;
    if (joint) {
      point.q = sample.q;
    } else {
      point.pose = sample.pose;
    }
    point.has_gripper = false;  // the script's gripper commands go as they always do
  }
  return out.size > 0;
}

bool TargetSchedule::hasJointTargets() const { return has_joint_; }

TargetKinds TargetSchedule::kinds() const {
  TargetKinds kinds;
  for (const ScheduledTarget& s : samples_) {
    if (s.has_pose) kinds = kinds | TargetKind::kPose;
    if (s.has_joint) kinds = kinds | TargetKind::kJoint;
    if (s.has_gripper) kinds = kinds | TargetKind::kGripper;
    if (s.trajectory) kinds = kinds | TargetKind::kTrajectory;
  }
  return kinds;
}

double TargetSchedule::lastTime() const {
  return repeat_period_ > 0.0 || samples_.empty() ? 0.0 : samples_.back().t;
}

}  // namespace crisp::loop
