#ifdef CRISP_WITH_DDS
#include "crisp/session/camera_broadcast.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "crisp/dds/camera_wire.hpp"
#include "crisp/dds/endpoint.hpp"
#include "crisp/sim/camera_renderer.hpp"

namespace crisp::session {
namespace {

constexpr int kBroadcastNice = 10;  // as the recorder's cameras: frames may wait, ticks may not
// How long the thread sleeps when nothing is due or the loop has not ticked (wall time; in a
// --fast run loop time outruns it, so never longer).
constexpr auto kBroadcastIdle = std::chrono::milliseconds(2);

struct Camera {
  CameraDescription description;
  dds::CameraIntrinsics intrinsics;
  std::string frame_id;
  std::unique_ptr<dds::Writer<dds::ImageMsg>> image;
  std::unique_ptr<dds::Writer<dds::CameraInfoMsg>> info;
  std::vector<std::uint8_t> rgb;
  double fovy_deg = 0.0;
  double period_s = 0.0;
  std::optional<double> next_due;  // loop time
  std::uint64_t published = 0, skipped = 0, write_failures = 0;
  double render_ms_total = 0.0, render_ms_max = 0.0;
};

}  // namespace

struct CameraBroadcast::Impl {
  const loop::ControlLoop& loop;
  dds::RobotBridge& bridge;
  std::unique_ptr<sim::CameraRenderer> renderer;
  std::vector<Camera> cameras;
  std::thread thread;
  std::atomic<bool> stop_requested{false};

  Impl(const loop::ControlLoop& l, dds::RobotBridge& b) : loop(l), bridge(b) {}
  void run();
};

CameraBroadcast::CameraBroadcast(const loop::ControlLoop& loop, const sim::MujocoPlant& plant,
                                 dds::RobotBridge& bridge,
                                 const std::vector<CameraDescription>& cameras)
    : impl_(std::make_unique<Impl>(loop, bridge)) {
  std::vector<sim::RenderCamera> render;
  for (const CameraDescription& c : cameras) render.push_back({c.name, c.width, c.height});
  impl_->renderer = std::make_unique<sim::CameraRenderer>(plant, render);
  const dds::Participant& participant = bridge.participant();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    Camera camera;
    camera.description = cameras[i];
    camera.fovy_deg = impl_->renderer->fovyDegrees(i);
    camera.intrinsics =
        dds::pinholeIntrinsics(cameras[i].width, cameras[i].height, camera.fovy_deg);
    camera.frame_id = dds::cameraFrameId(cameras[i].name);
    camera.image = std::make_unique<dds::Writer<dds::ImageMsg>>(
        participant, participant.topic(dds::cameraImageTopic(cameras[i].name)));
    camera.info = std::make_unique<dds::Writer<dds::CameraInfoMsg>>(
        participant, participant.topic(dds::cameraInfoTopic(cameras[i].name)));
    camera.rgb.resize(static_cast<std::size_t>(3) * cameras[i].width * cameras[i].height);
    camera.period_s = 1.0 / cameras[i].fps;
    impl_->cameras.push_back(std::move(camera));
  }
}

CameraBroadcast::~CameraBroadcast() { stop(); }

void CameraBroadcast::start() {
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
}

void CameraBroadcast::stop() {
  impl_->stop_requested.store(true, std::memory_order_release);
  if (impl_->thread.joinable()) impl_->thread.join();
}

void CameraBroadcast::Impl::run() {
  setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kBroadcastNice);
  loop::TickRecord record;
  std::uint64_t seen = 0;
  while (!stop_requested.load(std::memory_order_acquire)) {
    const std::uint64_t count = loop.latestState(record);
    const std::optional<dds::Stamp> stamp =
        count > seen ? bridge.tickStamp(record.tick) : std::nullopt;
    bool posed = false;
    if (stamp) {
      seen = count;
      for (Camera& c : cameras) {
        if (!c.next_due) c.next_due = record.t;  // the first frame at the first tick seen
        if (record.t + 1e-9 < *c.next_due) continue;
        // Due: this record's frame; the slots since the last one that went by unrendered are
        // skipped frames.
        const double behind = std::floor((record.t - *c.next_due) / c.period_s + 1e-9);
        c.skipped += static_cast<std::uint64_t>(behind);
        c.next_due = *c.next_due + (behind + 1.0) * c.period_s;
        const auto begin = std::chrono::steady_clock::now();
        if (!posed) renderer->pose(record);
        posed = true;
        const std::size_t index = static_cast<std::size_t>(&c - cameras.data());
        if (!renderer->render(index, c.rgb.data())) {
          ++c.write_failures;
          continue;
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
                .count();
        c.render_ms_total += ms;
        c.render_ms_max = std::max(c.render_ms_max, ms);
        const bool image = dds::writeRgbImage(*c.image, *stamp, c.frame_id, c.description.width,
                                              c.description.height, c.rgb.data());
        const bool info = dds::writeCameraInfo(*c.info, *stamp, c.frame_id, c.intrinsics);
        if (image && info) {
          ++c.published;
        } else {
          ++c.write_failures;
        }
      }
    }
    if (!posed) std::this_thread::sleep_for(kBroadcastIdle);
  }
  renderer->release();
}

nlohmann::json CameraBroadcast::statistics() const {
  nlohmann::json cameras = nlohmann::json::array();
  const dds::Participant& participant = impl_->bridge.participant();
  for (const Camera& c : impl_->cameras) {
    const CameraDescription& d = c.description;
    cameras.push_back({{"name", d.name},
                       {"image_topic", participant.topic(dds::cameraImageTopic(d.name))},
                       {"info_topic", participant.topic(dds::cameraInfoTopic(d.name))},
                       {"width", d.width},
                       {"height", d.height},
                       {"fps", d.fps},
                       {"fovy_deg", c.fovy_deg},
                       {"frames_published", c.published},
                       {"frames_skipped", c.skipped},
                       {"write_failures", c.write_failures},
                       {"render_ms_mean", c.published > 0 ? c.render_ms_total / c.published : 0.0},
                       {"render_ms_max", c.render_ms_max}});
  }
  return cameras;
}

}  // namespace crisp::session
#endif
