#pragma once
// The safety stage around the control law: error clipping before it (precise yet safe
// when the target is far), torque-rate limit and torque clamp after it. Each returns true
// when it changed its input.
#include "crisp/model/types.hpp"

namespace crisp::control {

// Clamps each axis of the pose error into [-clip_i, clip_i].
bool clipError(const Vector6& clip, Vector6& error);

// Bounds each joint's change from `previous` to max_delta (per tick).
bool limitRate(const VectorX& previous, double max_delta, VectorX& tau);

// Clamps each joint into [-limit_i, limit_i]. With `previous` inside the limits this never
// undoes the rate limit: clamping moves tau towards every point of the box.
bool clampTorque(const VectorX& limit, VectorX& tau);

}  // namespace crisp::control
