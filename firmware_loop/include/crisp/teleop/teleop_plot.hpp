#pragma once
// The teleop figure of the CRISP paper as an SVG file (--plot): for x, y and z, the follower's
// streamed target and its end-effector position over time; below them the force reflected
// to the leader and the follower's contact force. Outside the loop (it allocates, does I/O).
#include <string>
#include <vector>

#include "crisp/teleop/teleop_record.hpp"

namespace crisp::teleop {

// Throws std::runtime_error naming the file if it cannot be written.
void writeTeleopPlot(const std::string& path, const std::vector<TeleopRecord>& rows);

}  // namespace crisp::teleop
