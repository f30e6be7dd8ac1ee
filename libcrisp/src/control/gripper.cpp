#include "crisp/control/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace crisp::control {
namespace {

double clampTo(double value, double low, double high) noexcept {
  return std::min(high, std::max(low, value));
}

}  // namespace

const char* graspStateName(GraspState state) noexcept {
  switch (state) {
    case GraspState::kNone:
      return "none";
    case GraspState::kMoving:
      return "moving";
    case GraspState::kReached:
      return "reached";
    case GraspState::kHeld:
      return "held";
    case GraspState::kLost:
      return "lost";
  }
  return "unknown";
}

double openingFromValue(const GripperParameters& p, double value) noexcept {
  return p.opening_min + clampTo(value, 0.0, 1.0) * (p.opening_max - p.opening_min);
}

double valueFromOpening(const GripperParameters& p, double opening) noexcept {
  const double span = p.opening_max - p.opening_min;
  return span > 0.0 ? (opening - p.opening_min) / span : 0.0;
}

void GripperControl::reset(double opening) noexcept {
  const double x = std::isfinite(opening) ? opening : p_.opening_min;
  target_ = clampTo(x, p_.opening_min, p_.opening_max);
  reference_ = x;
  reference_rate_ = 0.0;
  peak_spent_ = false;
  speed_ = std::min(p_.default_speed, p_.max_speed);
  requested_force_ = p_.force_continuous;
  force_limit_ = p_.force_continuous;
  force_ = 0.0;
  stalled_s_ = 0.0;
  above_continuous_s_ = 0.0;
  held_opening_ = x;
  grasp_ = GraspState::kReached;
}

void GripperControl::command(const GripperCommand& command) noexcept {
  if (!std::isfinite(command.opening)) return;
  target_ = clampTo(command.opening, p_.opening_min, p_.opening_max);
  speed_ = command.speed > 0.0 ? std::min(command.speed, p_.max_speed)
                               : std::min(p_.default_speed, p_.max_speed);
  requested_force_ =
      command.force > 0.0 ? std::min(command.force, p_.force_peak) : p_.force_continuous;
}

double GripperControl::update(double x, double v, double dt) noexcept {
  if (!std::isfinite(x) || !std::isfinite(v) || !(dt > 0.0)) {
    force_ = 0.0;
    return force_;
  }
  // Above the continuous force the gripper may push for peak_time_s; then the continuous
  // force, until the budget has refilled (as fast as it drained).
  const bool above = std::abs(force_) > p_.force_continuous * (1.0 + 1e-9);
  above_continuous_s_ = std::max(0.0, above_continuous_s_ + (above ? dt : -dt));
  if (above_continuous_s_ >= p_.peak_time_s) peak_spent_ = true;
  if (above_continuous_s_ == 0.0) peak_spent_ = false;
  force_limit_ = peak_spent_ ? std::min(requested_force_, p_.force_continuous) : requested_force_;
  const double lead = force_limit_ / p_.kp;

  // A target on the other side of the fingers from the reference (by more than the fingers'
  // own overshoot, hold_gap): start again from them.
  if ((target_ - x) * (reference_ - x) < 0.0 && std::abs(reference_ - x) > p_.hold_gap) {
    reference_ = x;
    reference_rate_ = 0.0;
  }
  // The reference's trapezoid toward its goal: the target, or, holding, the squeeze.
  const double goal = grasp_ == GraspState::kHeld ? x - lead : target_;
  const double previous = reference_;
  const double distance = goal - reference_;
  const bool blocked = std::abs(v) < p_.stall_speed && std::abs(reference_ - x) > p_.hold_gap &&
                       (goal - x) * (reference_ - x) > 0.0;
  const double speed = blocked ? std::max(speed_, p_.squeeze_rate / p_.kp) : speed_;
  const double acceleration = blocked ? std::max(p_.acceleration, speed / 0.01) : p_.acceleration;
  const double cruise = std::min(speed, std::sqrt(2.0 * acceleration * std::abs(distance)));
  const double wanted = distance > 0.0 ? cruise : -cruise;
  reference_rate_ += clampTo(wanted - reference_rate_, -acceleration * dt, acceleration * dt);
  reference_ += reference_rate_ * dt;
  if ((goal - reference_) * distance <= 0.0) {  // arrived (or passed it): stop there
    reference_ = goal;
    reference_rate_ = 0.0;
  }
  if (reference_ < x - lead || reference_ > x + lead) {
    reference_ = clampTo(reference_, x - lead, x + lead);
    reference_rate_ = 0.0;
  }
  const double reference_speed = (reference_ - previous) / dt;
  force_ = clampTo(p_.kp * (x - reference_) + p_.kd * (v - reference_speed), -force_limit_,
                   force_limit_);

  // Verdict.
  const bool stopped = std::abs(v) < p_.stall_speed;
  const bool short_of_closing_target = x - target_ > p_.hold_gap;
  const bool opening_past_fingers = target_ - x > p_.hold_gap;
  const bool pushing_all_it_may = force_ >= 0.95 * force_limit_ || reference_ == target_;
  switch (grasp_) {
    case GraspState::kHeld:
      // An object that settles into the fingers (a cube turning square to them, a soft one
      // giving) narrows the opening slowly, the fingers stopped: still held, from there.
      if (stopped) held_opening_ = std::min(held_opening_, x);
      if (x < held_opening_ - p_.lost_drop) {
        grasp_ = GraspState::kLost;
      } else if (opening_past_fingers) {
        grasp_ = GraspState::kMoving;
        stalled_s_ = 0.0;
      }
      return force_;
    case GraspState::kLost:
      if (opening_past_fingers) grasp_ = GraspState::kMoving;
      return force_;
    default:
      break;
  }
  if (stopped && short_of_closing_target && pushing_all_it_may) {
    stalled_s_ += dt;
    if (stalled_s_ >= p_.stall_time_s) {
      grasp_ = GraspState::kHeld;
      held_opening_ = x;
    }
    return force_;
  }
  stalled_s_ = 0.0;
  grasp_ =
      stopped && std::abs(x - target_) <= p_.hold_gap ? GraspState::kReached : GraspState::kMoving;
  return force_;
}

const char* gripperParametersProblem(const GripperParameters& p) noexcept {
  for (double v : {p.opening_min, p.opening_max, p.max_speed, p.default_speed, p.acceleration,
                   p.squeeze_rate, p.force_continuous, p.force_peak, p.peak_time_s, p.kp, p.kd,
                   p.stall_speed, p.stall_time_s, p.hold_gap, p.lost_drop}) {
    if (!std::isfinite(v)) return "every gripper value must be a finite number";
  }
  if (!(p.opening_min >= 0.0 && p.opening_max > p.opening_min))
    return "opening must be [min, max] with 0 <= min < max (m)";
  if (!(p.max_speed > 0.0)) return "max_speed must be > 0 (m/s)";
  if (!(p.default_speed > 0.0 && p.default_speed <= p.max_speed))
    return "default_speed must be within (0, max_speed] (m/s)";
  if (!(p.acceleration > 0.0)) return "acceleration must be > 0 (m/s^2)";
  if (!(p.squeeze_rate > 0.0)) return "squeeze_rate must be > 0 (N/s)";
  if (!(p.force_continuous > 0.0)) return "force_continuous must be > 0 (N)";
  if (!(p.force_peak >= p.force_continuous)) return "force_peak must be >= force_continuous (N)";
  if (!(p.peak_time_s >= 0.0)) return "peak_time must be >= 0 (s)";
  if (!(p.kp > 0.0)) return "kp must be > 0 (N/m)";
  if (!(p.kd >= 0.0)) return "kd must be >= 0 (N s/m)";
  if (!(p.stall_speed > 0.0 && p.stall_time_s >= 0.0 && p.hold_gap > 0.0 && p.lost_drop > 0.0))
    return "stall_speed, hold_gap and lost_drop must be > 0, stall_time >= 0";
  return "";
}

}  // namespace crisp::control
