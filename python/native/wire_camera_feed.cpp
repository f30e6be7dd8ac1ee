#include "wire_camera_feed.hpp"

#include <dds/dds.h>
#include <fmt/core.h>
#include <pthread.h>
#include <time.h>

#include <atomic>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <thread>

#include "crisp/dds/camera_wire.hpp"
#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/image_decoding.hpp"
#include "crisp/dds/participant.hpp"
#include "crisp/dds/reader_waitset.hpp"

namespace crisp::python {
namespace {

// A header stamp this far from the clock here is from another clock (or none): the frame is
// timed by its arrival instead, as crisp record --wire-camera does.
constexpr std::int64_t kUsableStampNs = 10'000'000'000;
// The thread's longest wait for data (how soon stop() is seen).
constexpr dds_duration_t kWaitNs = DDS_MSECS(50);
// Arrivals the measured frame rate is taken over.
constexpr std::size_t kRateWindow = 30;

std::int64_t realtimeNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Camera {
  WireCameraSpec spec;
  std::unique_ptr<dds::Reader<dds::ImageMsg>> image;
  std::unique_ptr<dds::Reader<dds::CompressedImageMsg>> compressed;
  // Guarded by Impl::mutex.
  WireFrame newest;
  WireCameraStatus status;
  std::deque<std::int64_t> arrivals;  // the last kRateWindow arrival times (ns)
  // The topic read (0 Image, 1 CompressedImage): the first to deliver. A driver publishing
  // both sends the same stream twice, which would count each frame twice.
  int source = -1;
};

}  // namespace

struct WireCameraFeed::Impl {
  dds::Participant participant;
  std::vector<Camera> cameras;
  mutable std::mutex mutex;
  std::atomic<bool> stop_requested{false};
  std::thread thread;
  dds::RgbImage decoded;  // the thread's

  explicit Impl(const dds::DdsConfig& network) : participant(network) {}
  void run();
  void store(Camera& camera, int source, const dds::Stamp& stamp, const std::string& problem);
};

void WireCameraFeed::Impl::store(Camera& c, int source, const dds::Stamp& stamp,
                                 const std::string& problem) {
  const std::int64_t arrived = realtimeNs();
  std::lock_guard<std::mutex> lock(mutex);
  if (c.source != -1 && c.source != source) return;
  if (!problem.empty()) {
    if (c.status.invalid++ == 0)
      fmt::print(stderr, "crisp: camera {}: an image on {} is not read: {}\n", c.spec.name,
                 c.status.topic, problem);
    c.status.invalid_reason = problem;
    return;
  }
  c.source = source;
  if (c.status.width == 0) {  // the first image gives the size when none was asked for
    c.status.width = decoded.width;
    c.status.height = decoded.height;
  }
  std::int64_t stamp_ns = dds::stampNanoseconds(stamp);
  if ((stamp.sec == 0 && stamp.nanosec == 0) || std::llabs(stamp_ns - arrived) > kUsableStampNs)
    stamp_ns = arrived;
  WireFrame& f = c.newest;
  f.width = c.status.width;
  f.height = c.status.height;
  f.rgb.resize(static_cast<std::size_t>(f.width) * static_cast<std::size_t>(f.height) * 3);
  dds::resizeRgb(decoded, f.width, f.height, f.rgb.data());
  f.stamp = static_cast<double>(stamp_ns) * 1e-9;
  f.frame = ++c.status.received;
  c.arrivals.push_back(arrived);
  if (c.arrivals.size() > kRateWindow) c.arrivals.pop_front();
  if (c.arrivals.size() >= 2 && c.arrivals.back() > c.arrivals.front())
    c.status.fps = static_cast<double>(c.arrivals.size() - 1) * 1e9 /
                   static_cast<double>(c.arrivals.back() - c.arrivals.front());
}

void WireCameraFeed::Impl::run() {
  pthread_setname_np(pthread_self(), "crisp-pycam");
  dds::ReaderWaitset waitset(participant);
  for (Camera& c : cameras) waitset.attach({c.image->entity(), c.compressed->entity()});
  while (!stop_requested.load(std::memory_order_acquire)) {
    waitset.wait(kWaitNs);
    for (Camera& c : cameras) {
      c.image->takeEach([&](const dds::ImageMsg& m) {
        store(c, 0, {m.header.stamp.sec, m.header.stamp.nanosec}, dds::decodeImage(m, decoded));
      });
      c.compressed->takeEach([&](const dds::CompressedImageMsg& m) {
        store(c, 1, {m.header.stamp.sec, m.header.stamp.nanosec},
              dds::decodeCompressedImage(m, decoded));
      });
    }
  }
}

WireCameraFeed::WireCameraFeed(const dds::DdsConfig& network,
                               const std::vector<WireCameraSpec>& cameras)
    : impl_(std::make_unique<Impl>(network)) {
  Impl& s = *impl_;
  const dds::EndpointQos qos{false, 4};  // best effort: matches sensor-data and reliable drivers
  for (const WireCameraSpec& spec : cameras) {
    Camera c;
    c.spec = spec;
    c.status.topic = s.participant.topic(spec.topic);
    c.status.compressed_topic = s.participant.topic(dds::cameraCompressedTopic(spec.topic));
    c.status.width = spec.width > 0 && spec.height > 0 ? spec.width : 0;
    c.status.height = spec.width > 0 && spec.height > 0 ? spec.height : 0;
    c.image = std::make_unique<dds::Reader<dds::ImageMsg>>(s.participant, c.status.topic, qos);
    c.compressed = std::make_unique<dds::Reader<dds::CompressedImageMsg>>(
        s.participant, c.status.compressed_topic, qos);
    s.cameras.push_back(std::move(c));
  }
  s.thread = std::thread([&s] { s.run(); });
}

WireCameraFeed::~WireCameraFeed() { stop(); }

void WireCameraFeed::stop() {
  impl_->stop_requested.store(true, std::memory_order_release);
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::size_t WireCameraFeed::size() const noexcept { return impl_->cameras.size(); }

bool WireCameraFeed::latest(std::size_t camera, WireFrame& out) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const WireFrame& f = impl_->cameras.at(camera).newest;
  if (f.frame == 0) return false;
  out = f;
  return true;
}

WireCameraStatus WireCameraFeed::status(std::size_t camera) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->cameras.at(camera).status;
}

}  // namespace crisp::python
