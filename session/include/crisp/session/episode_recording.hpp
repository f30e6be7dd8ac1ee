#pragma once
// Episode recording for crisp run and crisp teleop (--record-episodes DIR) and crisp record:
// the options (registered by cli/), the loop's sample ring, the HDF5 file, the recorder thread and
// the command sources (terminal keys, --commands), and the summary. See crisp-record(1).
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crisp/control/parameters.hpp"
#include "crisp/dds/dds_config.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/model/model.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/sim/mujoco_plant.hpp"

namespace crisp::session {

struct RecordingOptions {
  std::string directory;  // --record-episodes DIR; empty: no recording
  double fps = 30.0;
  std::string commands;  // --commands FILE|-
  double episode_length = 0.0;
  int episodes = 0;
  // --camera NAME[:WIDTHxHEIGHT], repeatable: the simulator's cameras rendered into each
  // sample (obs/<NAME>_image), chosen from the robot's (chooseCameras).
  std::vector<std::string> cameras;
  // --wire-camera NAME[:WIDTHxHEIGHT][=TOPIC], repeatable (crisp record): a ROS 2 camera
  // driver's images over DDS into every sample (chooseWireCameras, WireCameras), stale beyond
  // --max-image-delay seconds.
  std::vector<std::string> wire_cameras;
  double max_image_delay = 0.1;
  // Where wire cameras are subscribed: the run's --domain, --namespace and --dds-interface
  // (given with or without --dds).
  dds::DdsConfig wire_network;
  // --image-size WIDTHxHEIGHT: every camera's frames stored at this size (resampled by area
  // averaging on the recorder thread); empty: as rendered.
  std::string image_size;
};

// Before the loop is made: its sample ring at --fps.
void configureRecording(const RecordingOptions& options, loop::LoopConfig& config);

// What the file's env_args tell about the run.
struct RecordingMetadata {
  std::string command;  // run, teleop
  std::string robot, preset, backend;
  double rate_hz = 1000.0;
  const control::ControllerParameters* parameters = nullptr;
  const Model* model = nullptr;
  nlohmann::json extra = nlohmann::json::object();  // e.g. the leader of a teleop
  // The simulator's scene has an object (obs/object_pose); the gripper comes from the loop.
  bool object = false;
  // The robot's cameras (its preset's) and the simulator that renders them: --camera chooses
  // among these; a run without a simulator has no cameras to render.
  std::vector<CameraDescription> robot_cameras;
  const sim::MujocoPlant* plant = nullptr;
  bool free_running = false;  // --fast: loop time is not the cameras' time
};

class EpisodeRecording {
 public:
  // nullptr without --record-episodes. Throws SpecError for bad options and
  // std::runtime_error naming DIR or the file when it cannot be written; call before the
  // robot moves. stdin_taken: stdin carries targets, so --commands - is refused. on_quit
  // stops the run.
  static std::unique_ptr<EpisodeRecording> open(const RecordingOptions& options,
                                                loop::ControlLoop& loop,
                                                const RecordingMetadata& metadata, bool stdin_taken,
                                                std::function<void()> on_quit);
  ~EpisodeRecording();
  void start();  // the recorder and the command readers (with signals blocked)
  // After the loop has stopped: the recording's summary (crisp-record(1), JSON).
  nlohmann::json finish();
  // The quit command (or --episodes reached) stopped the run.
  bool quitRequested() const noexcept;
  // After finish(): an episode, samples or the file were lost.
  bool failed() const noexcept { return failed_; }

 private:
  struct Parts;
  explicit EpisodeRecording(std::unique_ptr<Parts> parts);
  std::unique_ptr<Parts> parts_;
  bool failed_ = false;
};

}  // namespace crisp::session
