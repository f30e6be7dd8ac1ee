#pragma once
// The simulator's cameras for a Python client, as a camera driver delivers them: each camera
// rendered at its frame rate (in loop time) from the loop's newest state, on a thread of its own
// (crisp-camera, nice 10, never the loop's), and its newest frame kept with the loop time of the
// state it shows (the stamp a real camera's message carries).
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/sim/camera_renderer.hpp"

namespace crisp::python {

struct CameraFrame {
  std::vector<std::uint8_t> rgb;  // height x width x 3, rows from the top
  double stamp = 0.0;             // loop time of the state shown (s)
  std::uint64_t frame = 0;        // frames rendered so far, this one included
};

class SimCameraFeed {
 public:
  // Throws std::runtime_error naming the camera the MJCF lacks, or why no offscreen GL
  // context could be made. plant and loop must outlive the feed.
  SimCameraFeed(const sim::MujocoPlant& plant, const loop::ControlLoop& loop,
                std::vector<session::CameraDescription> cameras);
  ~SimCameraFeed();  // stops
  SimCameraFeed(const SimCameraFeed&) = delete;
  SimCameraFeed& operator=(const SimCameraFeed&) = delete;

  void start();
  void stop();
  const std::vector<session::CameraDescription>& cameras() const noexcept { return cameras_; }
  // Camera i's newest frame; false before its first.
  bool latest(std::size_t camera, CameraFrame& out) const;

 private:
  void run();

  const loop::ControlLoop& loop_;
  std::vector<session::CameraDescription> cameras_;
  std::unique_ptr<sim::CameraRenderer> renderer_;
  mutable std::mutex mutex_;  // latest_ (the render thread writes, readers copy)
  std::vector<CameraFrame> latest_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::python
