#pragma once
// Action chunks on the wire: trajectory_msgs/JointTrajectory (joint chunks) and nav_msgs/Path
// (pose chunks) read into the loop's TargetTrajectory, checked as the loop checks it
// (loop::trajectoryProblem). The stamp is the bridge's business (the header's CLOCK_REALTIME
// mapped to loop time, crisp-topics(7)); these take it already mapped.
#include <optional>
#include <string>

#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/target_validation.hpp"
#include "crisp/loop/target_trajectory.hpp"

namespace crisp::dds {

// Path poses all without a stamp are this far apart, the first one this long after the
// path's stamp (a 10 Hz policy's steps).
inline constexpr double kPathPointSpacingS = 0.1;

// stamp: the header's stamp in loop time (nullopt: the header's stamp was zero, the points count
// from the chunk's arrival); now: the loop's time (< 0: not checked). Fills out and returns
// kNone, or the reason with problem naming the message's field.
// Joint names as target_joint's: empty, the model's order; else each model joint once.
InvalidReason jointTrajectoryTarget(const JointTrajectoryValue& value, const Model& model,
                                    std::optional<double> stamp, double now,
                                    loop::TargetTrajectory& out, std::string& problem);
// Each point's time: its pose's stamp minus the path's (all poses unstamped: i + 1 times
// kPathPointSpacingS).
InvalidReason pathTarget(const PathValue& value, const Model& model, std::optional<double> stamp,
                         double now, loop::TargetTrajectory& out, std::string& problem);

}  // namespace crisp::dds
