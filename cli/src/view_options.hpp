#pragma once
// --view [ADDRESS:]PORT and --view-control, as run, record and teleop take them
// (crisp-run(1), VIEW).
#include <CLI/CLI.hpp>
#include <string>

#include "crisp/session/live_view.hpp"

namespace crisp::cli {

void addViewOptions(CLI::App& command, std::string& view, bool& view_control);

// Throws UsageError naming --view for a bad address or port.
session::ViewChoice viewChoice(const std::string& view, bool view_control);

}  // namespace crisp::cli
