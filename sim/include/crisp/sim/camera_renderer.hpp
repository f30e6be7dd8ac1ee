#pragma once
// The simulator's cameras, rendered by MuJoCo (mjr_*) offscreen (OffscreenGl: EGL surfaceless or
// OSMesa) from a tick record: the arm at the record's q, the fingers at its gripper opening and
// the scene's object at its pose, on a copy of the plant's model (the plant's own mjData belongs to
// the loop thread and is never read). An image rendered from the record of tick k shows the state
// of tick k, the one stored beside it. With measurement noise (noise_q) the arm is drawn where it
// was measured.
//
// Made on any thread (the model is copied and the cameras checked there, so bad names fail
// before the robot moves); render() moves the GL context to the calling thread, and every later
// render() must come from that thread. Not for the loop thread: it allocates nothing per frame
// but takes milliseconds.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crisp/loop/tick_record.hpp"
#include "crisp/sim/mujoco_plant.hpp"

namespace crisp::sim {

struct RenderCamera {
  std::string name;  // a <camera> of the plant's MJCF
  int width = 0;
  int height = 0;
};

class CameraRenderer {
 public:
  // Throws std::runtime_error naming the MJCF and the camera when it has no such <camera>
  // (listing those it has), or saying why no offscreen context could be made.
  CameraRenderer(const MujocoPlant& plant, const std::vector<RenderCamera>& cameras);
  ~CameraRenderer();
  CameraRenderer(const CameraRenderer&) = delete;
  CameraRenderer& operator=(const CameraRenderer&) = delete;

  const std::vector<RenderCamera>& cameras() const noexcept;
  // Camera i's vertical field of view in the MJCF (<camera fovy>, degrees): with the image size,
  // its pinhole intrinsics.
  double fovyDegrees(std::size_t camera) const noexcept;
  // Poses the model as `record` shows it (once per record; every camera then renders it).
  void pose(const loop::TickRecord& record) noexcept;
  // Renders camera i of the last pose() into rgb: height x width x 3 bytes, rows from the top.
  // False if the GL context cannot be made current on this thread.
  bool render(std::size_t camera, std::uint8_t* rgb) noexcept;
  // Lets the GL context go from the calling thread (another thread may render next).
  void release() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
