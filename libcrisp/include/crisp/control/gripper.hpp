#pragma once
// A parallel two-finger gripper's position loop with a force limit, and its grasp verdict.
// Runs in the 1 kHz tick beside the arm's law: noexcept, no heap.
//
// The opening x (m, between the fingers) follows a reference r that moves toward the
// commanded opening at the commanded speed (a trapezoid: bounded acceleration, so the
// fingers do not overshoot the speed); the closing force is
//
//   F = kp (x - r) + kd (dx/dt - dr/dt),  clamped to [-F_limit, F_limit],
//
// (+ closes). r never leads x by more than F_limit / kp, so no error winds up behind a
// blocked finger, and a target on the other side of the fingers restarts r at them: opening
// a grasp lets go at once. Verdict (GraspState): held when the fingers have stopped short of
// a closing target with the force at its limit (or with nothing left for the position loop
// to give: r at the target); held, r moves to x - F_limit / kp, so the fingers squeeze with
// exactly F_limit, the grasp force. Lost when, held, the opening collapses (falls by
// lost_drop, the fingers moving, below where they last stood still: the object slipped out
// or broke); an object settling into the fingers, slower than stall_speed, stays held.
#include <cstdint>

namespace crisp::control {

// The gripper's figures (robot preset `gripper:`) and its loop's gains.
struct GripperParameters {
  double opening_min = 0.0;   // m, fully closed
  double opening_max = 0.08;  // m, fully open
  double max_speed = 0.1;     // m/s of the opening: no command moves faster
  double default_speed = 0.1;
  double acceleration = 1.0;  // m/s^2 of the reference (0.1 m/s in 0.1 s)
  // N/s: how fast the force builds up against a blocked finger (the reference then moves at
  // squeeze_rate / kp if that is faster than the speed): 140 N in 0.14 s.
  double squeeze_rate = 1000.0;
  double force_continuous = 70.0;  // N: the default force limit; held indefinitely
  double force_peak = 140.0;       // N: the most a command may ask, for peak_time_s at a time
  double peak_time_s = 1.0;        // above force_continuous this long, the limit drops to it
  double kp = 2000.0;              // N/m on the opening error
  double kd = 50.0;                // N s/m on the opening rate error
  // Grasp verdict.
  double stall_speed = 0.005;  // m/s: slower than this the fingers have stopped
  double stall_time_s = 0.03;  // stopped this long short of the target with the force at
  double hold_gap = 0.002;     // the limit (within 5 %), and farther than hold_gap: held
  double lost_drop = 0.005;    // m: held, the opening falls this much, moving: lost
};

// A command, in the gripper's own unit (m). speed <= 0: default_speed; force <= 0:
// force_continuous. Out-of-range values are clamped (opening to the range, speed to
// max_speed, force to force_peak).
struct GripperCommand {
  double opening = 0.0;
  double speed = 0.0;
  double force = 0.0;
};

enum class GraspState : std::uint8_t {
  kNone,     // no gripper
  kMoving,   // on the way to the target
  kReached,  // at the target (within hold_gap), stopped
  kHeld,     // stopped short of a closing target with the force at its limit
  kLost,     // was held, and the opening collapsed
};
const char* graspStateName(GraspState state) noexcept;  // "none", "moving", ...

// Normalized value (crisp_py's: 0 closed, 1 open) <-> opening (m).
double openingFromValue(const GripperParameters& p, double value) noexcept;
double valueFromOpening(const GripperParameters& p, double opening) noexcept;

class GripperControl {
 public:
  GripperControl() = default;
  explicit GripperControl(const GripperParameters& parameters) : p_(parameters) {}

  // Starts from the measured opening: the target and reference are set there (nothing moves).
  void reset(double opening) noexcept;
  // A new command (clamped as GripperCommand says). Takes effect at the next update().
  void command(const GripperCommand& command) noexcept;
  // One period: returns the closing force to apply (N).
  double update(double opening, double speed, double dt) noexcept;

  const GripperParameters& parameters() const noexcept { return p_; }
  double target() const noexcept { return target_; }
  double reference() const noexcept { return reference_; }
  double forceLimit() const noexcept { return force_limit_; }
  double force() const noexcept { return force_; }  // the last update's
  GraspState grasp() const noexcept { return grasp_; }

 private:
  GripperParameters p_;
  double target_ = 0.0;
  double speed_ = 0.1;
  double requested_force_ = 70.0;
  double force_limit_ = 70.0;
  double reference_ = 0.0;
  double reference_rate_ = 0.0;
  double force_ = 0.0;
  bool peak_spent_ = false;  // above the continuous force for peak_time_s: until it refills
  double stalled_s_ = 0.0;
  double above_continuous_s_ = 0.0;
  double held_opening_ = 0.0;
  GraspState grasp_ = GraspState::kReached;
};

// "" when the parameters describe a gripper (finite, range and forces ordered, gains > 0),
// else the first problem, naming the key as the robot preset spells it.
const char* gripperParametersProblem(const GripperParameters& p) noexcept;

}  // namespace crisp::control
