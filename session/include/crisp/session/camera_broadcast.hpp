#pragma once
// `crisp run --dds --camera NAME`: the simulator's cameras published as a ROS 2 camera driver
// publishes them (dds/camera_wire.hpp): camera/<name>/color/image_rect_raw (sensor_msgs/Image,
// rgb8) and camera/<name>/color/camera_info (sensor_msgs/CameraInfo, the MJCF camera's
// pinhole), each camera at its fps of loop time. A thread of its own (nice 10, never the
// loop's) renders the newest tick record it reads from the state mailbox and stamps both
// messages with that tick's stamp on the robot's clock (RobotBridge::tickStamp), the stamp
// joint_states gave the same tick: an image and the state it shows pair up by stamp. A frame
// that is due while the previous one still renders is skipped and counted.
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "crisp/dds/robot_bridge.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/sim/mujoco_plant.hpp"

namespace crisp::session {

class CameraBroadcast {
 public:
  // Before the loop starts: the cameras are checked against the MJCF (std::runtime_error naming
  // it) and the writers made on the bridge's participant. loop, plant and bridge outlive this.
  CameraBroadcast(const loop::ControlLoop& loop, const sim::MujocoPlant& plant,
                  dds::RobotBridge& bridge, const std::vector<CameraDescription>& cameras);
  ~CameraBroadcast();  // stops
  CameraBroadcast(const CameraBroadcast&) = delete;
  CameraBroadcast& operator=(const CameraBroadcast&) = delete;

  void start();  // after the bridge's start()
  void stop();
  // After stop(): per camera {"name", "image_topic", "info_topic", "width", "height", "fps",
  // "fovy_deg", "frames_published", "frames_skipped", "write_failures", "render_ms_mean",
  // "render_ms_max"}.
  nlohmann::json statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::session
