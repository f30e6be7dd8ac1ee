#include "sim_camera_feed.hpp"

#include <cmath>

namespace crisp::python {
namespace {

std::vector<sim::RenderCamera> renderCameras(
    const std::vector<session::CameraDescription>& cameras) {
  std::vector<sim::RenderCamera> render;
  for (const session::CameraDescription& c : cameras) render.push_back({c.name, c.width, c.height});
  return render;
}

}  // namespace

SimCameraFeed::SimCameraFeed(const sim::MujocoPlant& plant, const loop::ControlLoop& loop,
                             std::vector<session::CameraDescription> cameras)
    : loop_(loop),
      cameras_(std::move(cameras)),
      renderer_(std::make_unique<sim::CameraRenderer>(plant, renderCameras(cameras_))),
      latest_(cameras_.size()),
      due_(cameras_.size(), 0.0) {}

bool SimCameraFeed::latest(std::size_t camera, CameraFrame& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  CameraFrame& frame = latest_.at(camera);
  loop::TickRecord record;
  if (loop_.latestState(record) > 0 && (frame.frame == 0 || record.t >= due_[camera])) {
    if (record.tick != posed_tick_) {
      renderer_->pose(record);
      posed_tick_ = record.tick;
    }
    const session::CameraDescription& c = cameras_[camera];
    frame.rgb.resize(static_cast<std::size_t>(c.width) * c.height * 3);
    const bool rendered = renderer_->render(camera, frame.rgb.data());
    // Let the context go: the next read may come from another thread.
    renderer_->release();
    if (rendered) {
      frame.stamp = record.t;
      ++frame.frame;
      // Stale at the next multiple of the period, as a camera's next frame would come.
      due_[camera] = (std::floor(record.t * c.fps + 1e-9) + 1.0) / c.fps;
    }
  }
  if (frame.frame == 0) return false;
  out = frame;
  return true;
}

}  // namespace crisp::python
