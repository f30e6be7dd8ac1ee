#pragma once
// The run's cameras (--camera) on the live view's page: the simulator's cameras rendered from
// the loop's newest state (the state mailbox, never the loop's own data) on a thread of their
// own (crisp-view-cam, nice 10: the loop's ticks come first) at a few frames a second, at most
// kMaxViewCameraWidth wide, handed to the view's server as its image source. The episodes'
// frames are rendered apart, by the recorder, at their own size and rate.
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/sim/camera_renderer.hpp"
#include "crisp/view/view_server.hpp"

namespace crisp::session {

// A camera's image as the page takes it: a binary message of a little-endian uint32 header
// length, the header's JSON {"camera", "name", "width", "height", "t"}, then the RGB rows.
std::string cameraImageMessage(std::size_t camera, const std::string& name, int width, int height,
                               double t, const std::uint8_t* rgb);

inline constexpr double kViewCameraRateHz = 5.0;
inline constexpr int kMaxViewCameraWidth = 320;

class ViewCameras {
 public:
  // Throws std::runtime_error as the renderer does (no such camera, no GL context). Starts
  // rendering at once: nothing before the loop's first tick.
  ViewCameras(const sim::MujocoPlant& plant, const std::vector<CameraDescription>& cameras,
              const loop::ControlLoop& loop);
  ~ViewCameras();  // stops and joins
  ViewCameras(const ViewCameras&) = delete;
  ViewCameras& operator=(const ViewCameras&) = delete;

  // The view's ImageSource.
  bool newest(view::ViewImages& images);

  // The scene's "cameras": name, width and height of each, as the page gets them.
  nlohmann::json description() const;

 private:
  void run();

  const loop::ControlLoop& loop_;
  std::vector<sim::RenderCamera> cameras_;
  std::unique_ptr<sim::CameraRenderer> renderer_;
  std::mutex mutex_;
  view::ViewImages latest_;  // under mutex_
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::session
