#include "video_options.hpp"

#include <fmt/core.h>

namespace crisp::cli {

void addVideoOptions(CLI::App& command, VideoOptions& options) {
  auto* path = command.add_option(
      "--video", options.path,
      "Write a simulator camera's video of the run (H.264 in MP4, at the camera's fps); the "
      "robot's first camera unless --video-camera");
  path->type_name("FILE.mp4");
  command
      .add_option("--video-camera", options.camera,
                  "The camera of --video, at the robot preset's size or WIDTHxHEIGHT (see crisp "
                  "info)")
      ->type_name("NAME[:WIDTHxHEIGHT]")
      ->needs(path);
}

std::optional<session::VideoChoice> videoChoice(const VideoOptions& options) {
  if (options.path.empty()) return std::nullopt;
  session::VideoChoice choice;
  choice.path = options.path;
  choice.camera = options.camera;
  return choice;
}

void printVideoSummary(const nlohmann::json& v) {
  fmt::print("  video      {} frames of {} ({}x{}) at {} fps, {} dropped -> {}\n",
             v["frames"].get<std::uint64_t>(), v["camera"].get<std::string>(),
             v["width"].get<int>(), v["height"].get<int>(), v["fps"].get<double>(),
             v["dropped"].get<std::uint64_t>(), v["path"].get<std::string>());
  if (!v["error"].is_null()) fmt::print("             error: {}\n", v["error"].get<std::string>());
}

}  // namespace crisp::cli
