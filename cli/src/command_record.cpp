// crisp record: the data-collection entry point. crisp run (or, with --teleop, crisp teleop)
// with its episodes recorded into DIR: every option other than record's own goes to that
// command unchanged, so a recording run is the run that would be deployed.
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "recording_options.hpp"

namespace crisp::cli {
namespace {

struct RecordOptions {
  std::string out;
  std::vector<std::string> teleop;  // LEADER FOLLOWER
  session::RecordingOptions recording;
};

int recordCommand(const RecordOptions& options, const std::vector<std::string>& rest) {
  std::vector<std::string> args = {"crisp"};
  if (options.teleop.empty()) {
    args.push_back("run");
  } else {
    args.insert(args.end(), {"teleop", options.teleop[0], options.teleop[1]});
  }
  args.insert(args.end(), rest.begin(), rest.end());
  session::RecordingOptions recording = options.recording;
  recording.directory = options.out;
  // The command's own options parsed by its own registration; the recording choices are
  // handed over as they are.
  CLI::App app{"crisp", "crisp"};
  int exit_code = 0;
  addRunCommand(app, exit_code, &recording);
  addTeleopCommand(app, exit_code, &recording);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return exit_code;
}

}  // namespace

void addRecordCommand(CLI::App& app, int& exit_code) {
  auto* command = app.add_subcommand(
      "record",
      "Collect episodes (HDF5, robomimic layout): crisp run, or crisp teleop with --teleop, "
      "recording into --out DIR");
  auto options = std::make_shared<RecordOptions>();
  command->allow_extras();
  command->add_option("--out", options->out, "Folder of the episode file (made if missing)")
      ->required()
      ->type_name("DIR");
  command
      ->add_option("--teleop", options->teleop,
                   "Teleoperate: LEADER FOLLOWER as for crisp teleop (the follower is recorded)")
      ->expected(2)
      ->type_name("LEADER FOLLOWER");
  session::RecordingOptions& r = options->recording;
  command->add_option("--fps", r.fps, "Samples per second (default 30)");
  command
      ->add_option("--commands", r.commands,
                   "Episode commands, one a line (start, save, discard, quit, wait SECONDS): a "
                   "file, a named pipe, or - for stdin")
      ->type_name("FILE|-");
  command->add_option("--episode-length", r.episode_length,
                      "Record episodes of this many seconds one after another, each saved");
  command->add_option("--episodes", r.episodes,
                      "With --episode-length: stop after this many episodes");
  addCameraOption(*command, r);
  addWireCameraOptions(*command, r);
  addImageSizeOption(*command, r);
  command->footer(
      "Every other option goes to crisp run (or crisp teleop with --teleop), e.g. --robot, "
      "--preset, --demo, --targets, --duration, --fast, --json. On a terminal: r start, s save, "
      "d discard, q quit. See crisp-record(1).");
  command->callback([command, options, &exit_code] {
    exit_code = recordCommand(*options, command->remaining());
  });
}

}  // namespace crisp::cli
