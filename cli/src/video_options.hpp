#pragma once
// --video FILE.mp4 and --video-camera NAME[:WIDTHxHEIGHT], as run, teleop, record and bench
// grasp take them (crisp-run(1), VIDEO), and the video's line in their summaries.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "crisp/session/video_recording.hpp"

namespace crisp::cli {

struct VideoOptions {
  std::string path;    // --video
  std::string camera;  // --video-camera
};

void addVideoOptions(CLI::App& command, VideoOptions& options);

// The session's choice; none without --video.
std::optional<session::VideoChoice> videoChoice(const VideoOptions& options);

void printVideoSummary(const nlohmann::json& video);

}  // namespace crisp::cli
