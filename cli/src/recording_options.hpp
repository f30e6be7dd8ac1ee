#pragma once
// The episode-recording options of crisp run and crisp teleop (crisp-record(1)) and the
// recording's lines in their summaries.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "crisp/session/episode_recording.hpp"

namespace crisp::cli {

// --record-episodes, --fps, --commands, --episode-length, --episodes, --camera, --image-size,
// --wire-camera, --max-image-delay. camera_needs_directory false: the command checks --camera
// itself (crisp run: it also publishes the cameras with --dds).
void addRecordingOptions(CLI::App& command, session::RecordingOptions& options,
                         bool camera_needs_directory = true);
// --camera NAME[:WIDTHxHEIGHT], repeatable (crisp record's own, handed to run and teleop).
CLI::Option* addCameraOption(CLI::App& command, session::RecordingOptions& options);
// --image-size WIDTHxHEIGHT (crisp record's own too).
CLI::Option* addImageSizeOption(CLI::App& command, session::RecordingOptions& options);
// --wire-camera NAME[:WIDTHxHEIGHT][=TOPIC] (repeatable) and --max-image-delay SECONDS.
std::vector<CLI::Option*> addWireCameraOptions(CLI::App& command,
                                               session::RecordingOptions& options);

void printRecordingSummary(const nlohmann::json& recording);

}  // namespace crisp::cli
