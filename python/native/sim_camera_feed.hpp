#pragma once
// The simulator's cameras for a Python client, as a camera driver at the camera's frame rate
// gives them: the newest frame, and the loop time of the state it shows (the stamp a real
// camera's message carries). Rendered when read and only then, from the loop's newest state,
// on the reader's thread (never the loop's): a frame stands for 1/fps of loop time, and a read
// after that renders the next one, so nothing is rendered that nobody reads.
#include <cstdint>
#include <memory>
#include <mutex>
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

  const std::vector<session::CameraDescription>& cameras() const noexcept { return cameras_; }
  // Camera i's newest frame: the one rendered last while it is less than 1/fps older than the
  // loop's newest state, else one rendered now. False before the loop's first tick, or when
  // the GL context cannot be had on this thread.
  bool latest(std::size_t camera, CameraFrame& out);

 private:
  const loop::ControlLoop& loop_;
  std::vector<session::CameraDescription> cameras_;
  std::mutex mutex_;  // one reader renders at a time (the renderer, the frames)
  std::unique_ptr<sim::CameraRenderer> renderer_;
  std::vector<CameraFrame> latest_;
  std::vector<double> due_;  // loop time from which camera i's frame is stale
  std::uint64_t posed_tick_ = ~std::uint64_t{0};
};

}  // namespace crisp::python
