#include "recording_options.hpp"

#include <fmt/core.h>

namespace crisp::cli {

void addRecordingOptions(CLI::App& command, session::RecordingOptions& options,
                         bool camera_needs_directory) {
  auto* directory = command.add_option(
      "--record-episodes", options.directory,
      "Record episodes (HDF5, robomimic layout) into a new file in DIR; keys r s d q on a "
      "terminal, or --commands (crisp-record(1))");
  directory->type_name("DIR");
  command.add_option("--fps", options.fps, "Episode samples per second (default 30)")
      ->needs(directory);
  command
      .add_option("--commands", options.commands,
                  "Episode commands, one a line (start, save, discard, quit, wait SECONDS): a "
                  "file, a named pipe, or - for stdin")
      ->type_name("FILE|-")
      ->needs(directory);
  command
      .add_option("--episode-length", options.episode_length,
                  "Record episodes of this many seconds one after another, each saved")
      ->needs(directory);
  command
      .add_option("--episodes", options.episodes,
                  "With --episode-length: stop the run after this many episodes")
      ->needs(directory);
  CLI::Option* camera = addCameraOption(command, options);
  if (camera_needs_directory) camera->needs(directory);
  addImageSizeOption(command, options)->needs(directory);
  for (CLI::Option* wire : addWireCameraOptions(command, options)) wire->needs(directory);
}

CLI::Option* addImageSizeOption(CLI::App& command, session::RecordingOptions& options) {
  return command
      .add_option("--image-size", options.image_size,
                  "Store every camera's frames at this size (the policy's input), resampled by "
                  "area averaging from the rendered size; default: as rendered")
      ->type_name("WIDTHxHEIGHT");
}

std::vector<CLI::Option*> addWireCameraOptions(CLI::App& command,
                                               session::RecordingOptions& options) {
  CLI::Option* wire =
      command
          .add_option("--wire-camera", options.wire_cameras,
                      "Record a ROS 2 camera driver's images over DDS into every sample "
                      "(obs/NAME_image): sensor_msgs/Image on TOPIC (default "
                      "camera/NAME/color/image_rect_raw) or CompressedImage on TOPIC/compressed, "
                      "at WIDTHxHEIGHT (default: its first image's); repeatable")
          ->type_name("NAME[:WIDTHxHEIGHT][=TOPIC]")
          ->allow_extra_args(false);
  CLI::Option* delay =
      command
          .add_option("--max-image-delay", options.max_image_delay,
                      "A wire camera's frame older than this before its sample is stale "
                      "(obs/NAME_image_stale; s, default 0.1)")
          ->type_name("SECONDS")
          ->needs(wire);
  return {wire, delay};
}

CLI::Option* addCameraOption(CLI::App& command, session::RecordingOptions& options) {
  return command
      .add_option("--camera", options.cameras,
                  "Render the simulator's camera NAME into every sample (obs/NAME_image), at the "
                  "robot preset's size or WIDTHxHEIGHT; repeatable (see crisp info)")
      ->type_name("NAME[:WIDTHxHEIGHT]")
      ->allow_extra_args(false);
}

void printRecordingSummary(const nlohmann::json& r) {
  fmt::print("  recording  {} episodes saved, {} discarded, {} lost, {} unsaved at exit -> {}\n",
             r["episodes_saved"].get<int>(), r["episodes_discarded"].get<int>(),
             r["episodes_lost"].size(), r["episodes_unsaved_at_exit"].get<int>(),
             r["path"].get<std::string>());
  fmt::print("             samples {} written of {} expected at {} fps, {} lost\n",
             r["samples_written"].get<std::uint64_t>(), r["samples_expected"].get<std::uint64_t>(),
             r["fps"].get<double>(), r["samples_lost"].get<std::uint64_t>());
  fmt::print("             control rows {} written (every tick of the demos), {} lost\n",
             r["control_rows_written"].get<std::uint64_t>(),
             r["control_rows_lost"].get<std::uint64_t>());
  if (!r["wire_cameras"].is_array()) return;
  for (const nlohmann::json& c : r["wire_cameras"])
    fmt::print(
        "             camera {} from {}: {} frames received, {} of {} samples stale (older "
        "than --max-image-delay), {} without a frame\n",
        c["name"].get<std::string>(), c["topic"].get<std::string>(),
        c["frames_received"].get<std::uint64_t>(), c["samples_stale"].get<std::uint64_t>(),
        c["samples_captured"].get<std::uint64_t>(),
        c["samples_without_frame"].get<std::uint64_t>());
}

}  // namespace crisp::cli
