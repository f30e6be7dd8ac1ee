#include "sim_camera_feed.hpp"

#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace crisp::python {
namespace {

constexpr int kRenderNice = 10;  // frames may wait, ticks may not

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
      latest_(cameras_.size()) {}

SimCameraFeed::~SimCameraFeed() { stop(); }

void SimCameraFeed::start() {
  if (thread_.joinable() || cameras_.empty()) return;
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
}

void SimCameraFeed::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void SimCameraFeed::run() {
  pthread_setname_np(pthread_self(), "crisp-camera");
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kRenderNice);
  std::vector<double> due(cameras_.size(), 0.0);  // loop time of each camera's next frame
  std::vector<std::uint8_t> rgb;
  std::uint64_t posed_tick = std::numeric_limits<std::uint64_t>::max();
  while (!stop_.load()) {
    loop::TickRecord record;
    if (loop_.latestState(record) > 0) {
      for (std::size_t i = 0; i < cameras_.size(); ++i) {
        if (record.t < due[i]) continue;
        if (record.tick != posed_tick) {
          renderer_->pose(record);
          posed_tick = record.tick;
        }
        const session::CameraDescription& c = cameras_[i];
        rgb.resize(static_cast<std::size_t>(c.width) * c.height * 3);
        if (!renderer_->render(i, rgb.data())) continue;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_[i].rgb.swap(rgb);
          latest_[i].stamp = record.t;
          ++latest_[i].frame;
        }
        // The next frame at the next multiple of the period (a slow render skips, never
        // bunches).
        due[i] = (std::floor(record.t * c.fps + 1e-9) + 1.0) / c.fps;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  renderer_->release();
}

bool SimCameraFeed::latest(std::size_t camera, CameraFrame& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const CameraFrame& frame = latest_.at(camera);
  if (frame.frame == 0) return false;
  out = frame;
  return true;
}

}  // namespace crisp::python
