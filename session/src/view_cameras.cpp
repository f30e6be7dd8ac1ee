#include "crisp/session/view_cameras.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>

namespace crisp::session {
namespace {

constexpr int kViewRenderNice = 10;  // as the recorder's renders

std::vector<sim::RenderCamera> viewSizes(const std::vector<CameraDescription>& cameras) {
  std::vector<sim::RenderCamera> sizes;
  for (const CameraDescription& c : cameras) {
    const double scale =
        c.width > kMaxViewCameraWidth ? static_cast<double>(kMaxViewCameraWidth) / c.width : 1.0;
    sizes.push_back({c.name, static_cast<int>(c.width * scale),
                     std::max(1, static_cast<int>(c.height * scale))});
  }
  return sizes;
}

}  // namespace

std::string cameraImageMessage(std::size_t camera, const std::string& name, int width, int height,
                               double t, const std::uint8_t* rgb) {
  const std::string header = nlohmann::json{
      {"camera", camera},
      {"name", name},
      {"width", width},
      {"height", height},
      {"t", t}}.dump();
  std::string message(4, '\0');
  const auto length = static_cast<std::uint32_t>(header.size());
  for (int b = 0; b < 4; ++b) message[b] = static_cast<char>((length >> (8 * b)) & 0xff);
  message += header;
  message.append(reinterpret_cast<const char*>(rgb), static_cast<std::size_t>(3) * width * height);
  return message;
}

ViewCameras::ViewCameras(const sim::MujocoPlant& plant,
                         const std::vector<CameraDescription>& cameras,
                         const loop::ControlLoop& loop)
    : loop_(loop),
      cameras_(viewSizes(cameras)),
      renderer_(std::make_unique<sim::CameraRenderer>(plant, cameras_)) {
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-view-cam");
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kViewRenderNice);
    run();
    renderer_->release();
  });
}

ViewCameras::~ViewCameras() {
  stop_ = true;
  thread_.join();
}

void ViewCameras::run() {
  const auto period = std::chrono::duration<double>(1.0 / kViewCameraRateHz);
  loop::TickRecord record;
  std::uint64_t last_ticks = 0;
  std::vector<std::uint8_t> rgb;
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
    const std::uint64_t ticks = loop_.latestState(record);
    if (ticks == 0 || ticks == last_ticks) continue;
    last_ticks = ticks;
    renderer_->pose(record);
    std::vector<std::string> messages;
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      const sim::RenderCamera& c = cameras_[i];
      rgb.resize(static_cast<std::size_t>(3) * c.width * c.height);
      if (!renderer_->render(i, rgb.data())) return;  // no GL context on this thread: no images
      messages.push_back(cameraImageMessage(i, c.name, c.width, c.height, record.t, rgb.data()));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    latest_.messages = std::move(messages);
    ++latest_.number;
  }
}

bool ViewCameras::newest(view::ViewImages& images) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (latest_.number == images.number) return false;
  images = latest_;
  return true;
}

nlohmann::json ViewCameras::description() const {
  nlohmann::json cameras = nlohmann::json::array();
  for (const sim::RenderCamera& c : cameras_)
    cameras.push_back({{"name", c.name}, {"width", c.width}, {"height", c.height}});
  return cameras;
}

}  // namespace crisp::session
