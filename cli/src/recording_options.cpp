#include "recording_options.hpp"

#include <fmt/core.h>

namespace crisp::cli {

void addRecordingOptions(CLI::App& command, session::RecordingOptions& options) {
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
  addCameraOption(command, options)->needs(directory);
  addImageSizeOption(command, options)->needs(directory);
}

CLI::Option* addImageSizeOption(CLI::App& command, session::RecordingOptions& options) {
  return command
      .add_option("--image-size", options.image_size,
                  "Store every camera's frames at this size (the policy's input), resampled by "
                  "area averaging from the rendered size; default: as rendered")
      ->type_name("WIDTHxHEIGHT");
}

CLI::Option* addCameraOption(CLI::App& command, session::RecordingOptions& options) {
  return command
      .add_option("--camera", options.cameras,
                  "Render the simulator's camera NAME into every sample (obs/NAME_image), at the "
                  "robot preset's size or WIDTHxHEIGHT; repeatable (see crisp info)")
      ->type_name("NAME[:WIDTHxHEIGHT]")
      ->allow_extra_args(false);
}

void printRecordingSummary(const json& r) {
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
}

}  // namespace crisp::cli
