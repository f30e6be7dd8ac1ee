#pragma once
// An in-process simulated robot for the Python module: the MuJoCo plant, the controller in
// its 1 kHz loop and the DDS bridge of `crisp run --dds`, so that a Python client talks to
// it over the same topics as to a robot in another process.
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace crisp::python {

struct SimRobotOptions {
  std::string robot = "fr3";
  std::string preset;  // empty: cartesian_impedance (or the defaults without shipped presets)
  std::string ns;
  int domain = 0;
  double rate_hz = 1000.0;
  double pose_rate_hz = 500.0;
  double joint_rate_hz = 1000.0;
  std::string scene = "none";
  double payload = 0.0;
  bool plant_friction = true;
  std::string data_dir;  // empty: crisp's usual search (CRISP_DATA_DIR, source tree, share/)
  bool report_to_stderr = true;
  // The simulator's cameras to render (NAME or NAME:WIDTHxHEIGHT, as --camera), each at most
  // at its preset fps, for SimRobot::cameraFeed().
  std::vector<std::string> cameras;
};

// A robot's gripper as its preset declares it (gripper:), in crisp's units.
struct GripperInfo {
  std::vector<std::string> joints;
  double opening_min = 0.0, opening_max = 0.0;      // m
  double max_speed = 0.0, default_speed = 0.0;      // m/s of the opening
  double force_continuous = 0.0, force_peak = 0.0;  // N
  std::string source;
};

// The robot's description as a client needs it: joint names, home, limits, its gripper.
struct RobotInfo {
  std::string name;
  std::vector<std::string> joints;
  std::vector<double> home, lower, upper;
  std::string base_frame, end_effector_frame;
  std::vector<std::string> presets;
  std::optional<GripperInfo> gripper;
};

// Throws std::invalid_argument for an unknown robot, std::runtime_error for a broken file.
RobotInfo robotInfo(const std::string& robot, const std::string& data_dir);

class SimCameraFeed;

class SimRobot {
 public:
  // Loads everything (throws std::invalid_argument for bad options, std::runtime_error for
  // files and DDS); start() runs it.
  explicit SimRobot(const SimRobotOptions& options);
  ~SimRobot();  // stops
  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  void start();
  void stop();  // idempotent; the loop's statistics are final after it
  bool running() const;
  bool faulted() const;         // the loop is in its safe state
  double time() const;          // simulated seconds of the newest tick
  std::string summary() const;  // JSON: ticks, faults (after stop()), DDS statistics
  const RobotInfo& info() const;
  const SimRobotOptions& options() const;
  // The cameras of SimRobotOptions::cameras (rendered when read); null without.
  SimCameraFeed* cameraFeed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::python
