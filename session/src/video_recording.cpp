#include "crisp/session/video_recording.hpp"

#include <fmt/core.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <thread>

#include "crisp/loop/signals_blocked.hpp"
#include "crisp/session/spec_error.hpp"
#include "crisp/sim/camera_renderer.hpp"

namespace crisp::session {
namespace {

using nlohmann::json;

// The thread that renders and encodes yields to the loop's (nice 10), as the recorder's does.
constexpr int kVideoNice = 10;

bool endsWithMp4(const std::string& path) {
  if (path.size() < 5) return false;
  std::string tail = path.substr(path.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return tail == ".mp4";
}

}  // namespace

CameraDescription videoCamera(const VideoChoice& choice,
                              const std::vector<CameraDescription>& robot_cameras,
                              const std::string& robot) {
  if (!endsWithMp4(choice.path))
    throw SpecError("--video " + choice.path +
                    ": expected a file name ending in .mp4 (H.264 in an MP4 file)");
  if (robot_cameras.empty())
    throw SpecError("--video: robot '" + robot +
                    "' has no cameras (crisp info lists a robot's; its preset's cameras: key)");
  CameraDescription camera = robot_cameras.front();
  if (!choice.camera.empty())
    camera = chooseCameras(robot_cameras, {choice.camera}, robot, "--video-camera").front();
  if (camera.width % 2 != 0 || camera.height % 2 != 0)
    throw SpecError(fmt::format(
        "--video-camera {}: H.264 (yuv420p) needs even image sides, the camera is {}x{}",
        choice.camera.empty() ? camera.name : choice.camera, camera.width, camera.height));
  if (choice.file && (choice.file->width() != camera.width ||
                      choice.file->height() != camera.height || choice.file->fps() != camera.fps))
    throw SpecError("--video " + choice.path + ": the file being continued has another size");
  return camera;
}

void configureVideo(const CameraDescription& camera, loop::LoopConfig& config) {
  if (!(camera.fps > 0.0 && camera.fps <= config.rate_hz))  // before the loop refuses it
    throw SpecError(
        fmt::format("--video: camera '{}' runs at {} fps; expected within 0..{} (the "
                    "loop rate)",
                    camera.name, camera.fps, config.rate_hz));
  config.frame_fps = camera.fps;
  config.frame_capacity = kVideoFrameCapacity;
}

struct VideoRecording::Parts {
  CameraDescription camera;
  loop::SpscRing<loop::TickRecord>* ring = nullptr;
  double rate_hz = 1000.0;
  std::shared_ptr<VideoFile> file;
  bool owns_file = true;  // finished here, unless a caller continues it
  std::int64_t first_pts = 0;
  std::unique_ptr<sim::CameraRenderer> renderer;
  std::vector<std::uint8_t> rgb;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::uint64_t frames = 0, render_failures = 0;
  bool write_failed = false;
  bool finished = false;
  json summary;
};

VideoRecording::VideoRecording(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}

VideoRecording::~VideoRecording() {
  if (parts_->thread.joinable()) {
    parts_->stop.store(true, std::memory_order_release);
    parts_->thread.join();
  }
}

std::unique_ptr<VideoRecording> VideoRecording::open(const VideoChoice& choice,
                                                     const CameraDescription& camera,
                                                     loop::ControlLoop& loop,
                                                     const sim::MujocoPlant* plant,
                                                     const std::string& backend) {
  if (plant == nullptr)
    throw SpecError(
        "--video: the video is rendered by the simulator (--backend sim); this run's "
        "backend is " +
        backend);
  if (loop.frameRing() == nullptr)
    throw std::logic_error("--video: the loop has no frame ring (configureVideo)");
  auto parts = std::make_unique<Parts>();
  parts->camera = camera;
  parts->ring = loop.frameRing();
  parts->rate_hz = 1.0 / loop.period();
  parts->renderer = std::make_unique<sim::CameraRenderer>(
      *plant, std::vector<sim::RenderCamera>{{camera.name, camera.width, camera.height}});
  parts->rgb.resize(static_cast<std::size_t>(3) * camera.width * camera.height);
  if (choice.file) {
    parts->file = choice.file;
    parts->owns_file = false;
  } else {
    parts->file = std::make_shared<VideoFile>(choice.path, camera.width, camera.height, camera.fps);
  }
  parts->first_pts = parts->file->nextPts();
  return std::unique_ptr<VideoRecording>(new VideoRecording(std::move(parts)));
}

void VideoRecording::start() {
  loop::SignalsBlocked blocked;  // the process's signals stay with the caller's thread
  parts_->thread = std::thread([this] { run(); });
}

void VideoRecording::run() noexcept {
  Parts& p = *parts_;
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kVideoNice);
  loop::TickRecord record;
  while (true) {
    // Read before the ring: once stop is seen, whatever the loop pushed is in the ring.
    const bool stopping = p.stop.load(std::memory_order_acquire);
    if (!p.ring->pop(record)) {
      if (stopping) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (p.write_failed) continue;  // drain the ring, so a free-running loop is not held
    p.renderer->pose(record);
    if (!p.renderer->render(0, p.rgb.data())) {
      ++p.render_failures;
      continue;
    }
    // Its place in time from its tick, so a dropped frame leaves a gap, not a shift.
    const auto index = static_cast<std::int64_t>(
        std::llround(static_cast<double>(record.tick) * p.camera.fps / p.rate_hz));
    if (p.file->write(p.rgb.data(), p.first_pts + index)) {
      ++p.frames;
    } else {
      p.write_failed = true;
    }
  }
  p.renderer->release();
}

json VideoRecording::finish() {
  Parts& p = *parts_;
  if (p.finished) return p.summary;
  p.finished = true;
  if (p.thread.joinable()) {
    p.stop.store(true, std::memory_order_release);
    p.thread.join();
  }
  if (p.owns_file) p.file->finish();
  const std::string error = p.file->error();
  p.summary = {{"path", p.file->path()},
               {"camera", p.camera.name},
               {"width", p.camera.width},
               {"height", p.camera.height},
               {"fps", p.camera.fps},
               {"frames", p.frames},
               {"dropped", p.ring->drops()},
               {"render_failures", p.render_failures},
               {"error", error.empty() ? json(nullptr) : json(error)}};
  return p.summary;
}

bool VideoRecording::failed() const noexcept {
  return parts_->render_failures > 0 || !parts_->file->error().empty();
}

}  // namespace crisp::session
