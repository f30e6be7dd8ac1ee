#pragma once
// The episode-recording options of crisp run and crisp teleop (crisp-record(1)) and the
// recording's lines in their summaries.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "crisp/session/episode_recording.hpp"

namespace crisp::cli {

// --record-episodes, --fps, --commands, --episode-length, --episodes, --camera, --image-size.
void addRecordingOptions(CLI::App& command, session::RecordingOptions& options);
// --camera NAME[:WIDTHxHEIGHT], repeatable (crisp record's own, handed to run and teleop).
CLI::Option* addCameraOption(CLI::App& command, session::RecordingOptions& options);
// --image-size WIDTHxHEIGHT (crisp record's own too).
CLI::Option* addImageSizeOption(CLI::App& command, session::RecordingOptions& options);

void printRecordingSummary(const nlohmann::json& recording);

}  // namespace crisp::cli
