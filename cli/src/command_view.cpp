// crisp view FILE: a run's log CSV or an episode file's demo replayed in the live view's
// page (crisp-view(1)): the arm from the robot's geometry, the plots, play/pause and a time
// slider. The file is read and checked before the page is served; the server runs until
// SIGINT or SIGTERM.
#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "command.hpp"
#include "crisp/session/live_view.hpp"
#include "crisp/session/replay_view.hpp"
#include "crisp/session/rig.hpp"
#include "robot_options.hpp"
#include "stop_signals.hpp"
#include "view_options.hpp"

namespace crisp::cli {
namespace {

constexpr const char* kLogRobot = "fr3";  // a log does not name its robot

struct ViewOptions {
  std::string file;
  std::string demo;
  std::string scene;  // default: table-cube for a demo with the object, else none
  std::string view = "127.0.0.1:0";
  session::RobotSelection robot;
};

int viewCommand(const ViewOptions& o) {
  const session::ViewChoice choice = viewChoice(o.view, false);
  const session::ReplayFile file = session::loadReplay(o.file, o.demo, choice.frame_rate_hz);

  session::RobotSelection selection = o.robot;
  if (selection.robot.empty() && selection.urdf.empty()) {
    selection.robot = !file.robot.empty() ? file.robot : kLogRobot;
    if (file.robot.empty())
      std::cerr << "crisp view: a log does not name its robot: drawn as " << kLogRobot
                << " (--robot NAME for another)\n";
  }
  session::RigSpec spec;
  spec.robot = selection.resolve();
  spec.sim.scene = !o.scene.empty() ? o.scene : file.object ? "table-cube" : "none";
  session::Rig rig = session::buildRig(spec);
  if (rig.model->dof() != file.dof)
    throw UsageError(o.file + " has " + std::to_string(file.dof) + " joints, robot " +
                     rig.robot.name + " has " + std::to_string(rig.model->dof()) +
                     ": give the file's robot with --robot");

  nlohmann::json scene = session::viewScene(rig, choice);
  scene["backend"] = "replay";
  scene["replay"] = session::replayDescription(file);
  view::ViewConfig config;
  config.address = choice.address;
  config.frame_rate_hz = choice.frame_rate_hz;
  config.page_dir = session::viewPageDirectory();
  config.three_dir = session::threeJsDirectory();
  config.replay_messages = session::replayMessages(file);
  scene["cameras"] = nlohmann::json::array();
  for (const record::ImageStream& c : file.images)
    scene["cameras"].push_back({{"name", c.name}, {"width", c.width}, {"height", c.height}});
  config.scene_json = scene.dump();
  // A demo's camera frames, read from the file as the page asks for them.
  if (!file.images.empty())
    config.read_request = [&file](const std::string& message, std::string& reply, bool& binary) {
      return session::answerImageRequest(file, message, reply, binary);
    };
  std::unique_ptr<view::ViewServer> server;
  try {
    server = std::make_unique<view::ViewServer>(nullptr, config);
  } catch (const view::ViewError& e) {
    throw UsageError(std::string("--view: ") + e.what());
  }
  StopSignals signals;
  server->start();
  std::cerr << "crisp view: " << file.path << " (" << file.kind;
  if (file.kind == "episode") std::cerr << " " << file.demo << " of " << file.demos.size();
  std::cerr << ", " << file.rows << (file.kind == "log" ? " rows" : " samples") << ", "
            << file.frames.size() << " frames, " << file.frames.front().t << " to "
            << file.frames.back().t << " s, robot " << rig.robot.name << ") at " << server->url()
            << "\n";
  while (signals.received() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server->stop();
  const view::ViewStatistics s = server->statistics();
  std::cerr << "crisp view: stopped (" << s.refused << " WebSockets refused)\n";
  return 0;
}

}  // namespace

void addViewCommand(CLI::App& app, int& exit_code) {
  auto* command = app.add_subcommand(
      "view", "Replay a log CSV or an episode file in the live view's page (a browser)");
  auto options = std::make_shared<ViewOptions>();
  command->add_option("FILE", options->file, "A log CSV (crisp run --log) or an episode file")
      ->required()
      ->check(CLI::ExistingFile);
  command
      ->add_option("--demo", options->demo,
                   "The episode file's demo to replay (default: its first, demo_0)")
      ->type_name("NAME");
  command
      ->add_option("--scene", options->scene,
                   "The scene drawn around the arm: none, floor, table, table-cube or wall "
                   "(default: table-cube for a demo with the cube, else none)")
      ->check(CLI::IsMember({"none", "floor", "table", "table-cube", "wall"}));
  command
      ->add_option("--view", options->view,
                   "Serve the page at [ADDRESS:]PORT (default 127.0.0.1:0, a free port; the URL "
                   "is printed)")
      ->type_name("[ADDRESS:]PORT");
  addRobotOptions(*command, options->robot);
  command->footer("A log does not name its robot: fr3 unless --robot. See crisp-view(1).");
  command->callback([options, &exit_code] { exit_code = viewCommand(*options); });
}

}  // namespace crisp::cli
