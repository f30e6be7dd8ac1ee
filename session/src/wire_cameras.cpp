#ifdef CRISP_WITH_DDS
#include "crisp/session/wire_cameras.hpp"

#include <fmt/core.h>
#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "crisp/dds/camera_wire.hpp"
#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/image_decoding.hpp"
#include "crisp/dds/participant.hpp"
#include "crisp/dds/reader_waitset.hpp"
#include "crisp/dds/tick_grid.hpp"

namespace crisp::session {
namespace {

std::int64_t clockNs(clockid_t clock) noexcept {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// How long a capture waits after its sample's time for frames stamped before it that are
// still on their way (transport and decoding).
constexpr std::int64_t kArrivalGraceNs = 50'000'000;
// How long a capture waits for the thread to have seen a tick (it polls every millisecond).
constexpr auto kClockWait = std::chrono::seconds(1);
// Frames kept for samples the recorder has not reached (while it writes an episode): at most
// this many bytes over all cameras, and at least kMinHeldFrames a camera.
constexpr std::size_t kHeldBytes = std::size_t{256} << 20;
constexpr std::size_t kMinHeldFrames = 8;
// A stamp this far from the clock here is from another clock (simulated time, none at all).
constexpr std::int64_t kUsableStampNs = 10'000'000'000;
// The thread's longest wait for data: it also watches the loop's ticks meanwhile.
constexpr dds_duration_t kPollNs = DDS_MSECS(1);

struct Frame {
  std::int64_t stamp_ns = 0;  // CLOCK_REALTIME
  std::vector<std::uint8_t> pixels;
};

struct Camera {
  WireCameraChoice choice;
  std::string topic, compressed_topic;  // DDS names
  std::unique_ptr<dds::Reader<dds::ImageMsg>> image;
  std::unique_ptr<dds::Reader<dds::CompressedImageMsg>> compressed;
  record::ImageStream stream;
  std::size_t max_held = kMinHeldFrames;
  // Guarded by Impl::mutex.
  std::deque<Frame> held;    // oldest first
  std::vector<Frame> spare;  // reused buffers
  bool has_size = false;
  bool stale = false;
  std::uint64_t received = 0, invalid = 0, stamps_replaced = 0;
  std::uint64_t captured = 0, stale_samples = 0, without_frame = 0, dropped_unseen = 0;
  std::string invalid_reason;
};

}  // namespace

struct WireCameras::Impl {
  const loop::ControlLoop& loop;
  dds::Participant participant;
  double max_delay_s;
  std::vector<Camera> cameras;
  std::vector<record::ImageStream> streams;
  mutable std::mutex mutex;
  dds::TickGrid clock;  // guarded by mutex
  std::atomic<bool> stop_requested{false};
  std::thread thread;
  dds::RgbImage decoded;  // the thread's

  Impl(const loop::ControlLoop& l, const dds::DdsConfig& network, double delay)
      : loop(l), participant(network), max_delay_s(delay), clock(l.period()) {}
  void run();
  void store(Camera& camera, const dds::Stamp& stamp, const std::string& problem);
  // The sample's time on CLOCK_REALTIME (its tick's deadline: the sample's loop time on the
  // grid the loop ticks on); nullopt before a tick was seen.
  std::optional<std::int64_t> sampleTime(const loop::TickRecord& sample) const;
  static void dropBefore(Camera& camera, std::int64_t sample_ns);
};

void WireCameras::Impl::store(Camera& c, const dds::Stamp& stamp, const std::string& problem) {
  const std::int64_t arrived = clockNs(CLOCK_REALTIME);
  std::lock_guard<std::mutex> lock(mutex);
  if (!problem.empty()) {
    if (c.invalid++ == 0)
      fmt::print(stderr, "crisp: recording: camera {}: an image on {} is not read: {}\n",
                 c.choice.name, c.topic, problem);
    c.invalid_reason = problem;
    return;
  }
  ++c.received;
  if (!c.has_size) {  // the first image gives the stream its size
    c.stream.width = decoded.width;
    c.stream.height = decoded.height;
    c.has_size = true;
  }
  std::int64_t stamp_ns = dds::stampNanoseconds(stamp);
  if ((stamp.sec == 0 && stamp.nanosec == 0) || std::llabs(stamp_ns - arrived) > kUsableStampNs) {
    if (c.stamps_replaced++ == 0)
      fmt::print(stderr,
                 "crisp: recording: camera {}: header.stamp {}.{:09d} is not on this computer's "
                 "clock (CLOCK_REALTIME, as ROS 2 stamps); its frames are timed by arrival\n",
                 c.choice.name, stamp.sec, stamp.nanosec);
    stamp_ns = arrived;
  }
  Frame frame;
  if (!c.spare.empty()) {
    frame = std::move(c.spare.back());
    c.spare.pop_back();
  }
  frame.stamp_ns = stamp_ns;
  frame.pixels.resize(c.stream.bytes());
  dds::resizeRgb(decoded, c.stream.width, c.stream.height, frame.pixels.data());
  // Frames come in stamp order from one driver; one out of order goes where it belongs.
  auto at = c.held.end();
  while (at != c.held.begin() && std::prev(at)->stamp_ns > stamp_ns) --at;
  c.held.insert(at, std::move(frame));
  while (c.held.size() > c.max_held) {
    ++c.dropped_unseen;
    c.spare.push_back(std::move(c.held.front()));
    c.held.pop_front();
  }
}

void WireCameras::Impl::run() {
  pthread_setname_np(pthread_self(), "crisp-wirecam");
  dds::ReaderWaitset waitset(participant);
  for (Camera& c : cameras) waitset.attach({c.image->entity(), c.compressed->entity()});
  loop::TickRecord record;
  std::uint64_t seen = 0;
  while (!stop_requested.load(std::memory_order_acquire)) {
    waitset.wait(kPollNs);
    const std::uint64_t count = loop.latestState(record);
    if (count != 0 && count != seen) {
      seen = count;
      const std::int64_t now = clockNs(CLOCK_MONOTONIC);
      std::lock_guard<std::mutex> lock(mutex);
      clock.observe(record.tick, record.wakeup_latency_us, record.compute_us, now);
    }
    for (Camera& c : cameras) {
      c.image->takeEach([&](const dds::ImageMsg& m) {
        store(c, {m.header.stamp.sec, m.header.stamp.nanosec}, dds::decodeImage(m, decoded));
      });
      c.compressed->takeEach([&](const dds::CompressedImageMsg& m) {
        store(c, {m.header.stamp.sec, m.header.stamp.nanosec},
              dds::decodeCompressedImage(m, decoded));
      });
    }
  }
}

std::optional<std::int64_t> WireCameras::Impl::sampleTime(const loop::TickRecord& sample) const {
  if (!clock.calibrated()) return std::nullopt;
  const std::int64_t offset = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
  return clock.deadline(sample.tick) + offset;
}

void WireCameras::Impl::dropBefore(Camera& c, std::int64_t sample_ns) {
  // Keeps the newest frame not newer than the sample (the next sample may take it again).
  while (c.held.size() > 1 && c.held[1].stamp_ns <= sample_ns) {
    c.spare.push_back(std::move(c.held.front()));
    c.held.pop_front();
  }
}

WireCameras::WireCameras(const loop::ControlLoop& loop, const dds::DdsConfig& network,
                         const std::vector<WireCameraChoice>& cameras, double max_image_delay_s,
                         double size_wait_s)
    : impl_(std::make_unique<Impl>(loop, network, max_image_delay_s)) {
  Impl& s = *impl_;
  const dds::EndpointQos qos{false, 4};  // best effort: matches a sensor-data and a reliable driver
  for (const WireCameraChoice& choice : cameras) {
    Camera c;
    c.choice = choice;
    c.topic = s.participant.topic(choice.topic);
    c.compressed_topic = s.participant.topic(dds::cameraCompressedTopic(choice.topic));
    c.image = std::make_unique<dds::Reader<dds::ImageMsg>>(s.participant, c.topic, qos);
    c.compressed = std::make_unique<dds::Reader<dds::CompressedImageMsg>>(s.participant,
                                                                          c.compressed_topic, qos);
    c.stream.name = choice.name;
    c.stream.width = choice.width;
    c.stream.height = choice.height;
    c.stream.source = c.topic;
    c.stream.marks_stale = true;
    c.stream.max_image_delay_s = max_image_delay_s;
    c.has_size = choice.width > 0 && choice.height > 0;
    s.cameras.push_back(std::move(c));
  }
  s.thread = std::thread([&s] { s.run(); });
  // The sizes the episodes store: given, or the first image's.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(size_wait_s);
  for (Camera& c : s.cameras) {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(s.mutex);
        if (c.has_size) break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        stop();
        throw std::runtime_error(fmt::format(
            "--wire-camera {}: no image on {} (sensor_msgs/Image) or {} (CompressedImage) "
            "within {} s to learn its size; start the camera driver, or give the size as "
            "{}:WIDTHxHEIGHT",
            c.choice.name, c.topic, c.compressed_topic, size_wait_s, c.choice.name));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  std::lock_guard<std::mutex> lock(s.mutex);
  std::size_t bytes = 0;
  for (const Camera& c : s.cameras) bytes += c.stream.bytes();
  for (Camera& c : s.cameras) {
    c.max_held = std::max(kMinHeldFrames, kHeldBytes / std::max<std::size_t>(1, bytes));
    s.streams.push_back(c.stream);
  }
}

WireCameras::~WireCameras() { stop(); }

void WireCameras::stop() {
  impl_->stop_requested.store(true, std::memory_order_release);
  if (impl_->thread.joinable()) impl_->thread.join();
}

const std::vector<record::ImageStream>& WireCameras::streams() const { return impl_->streams; }

bool WireCameras::capture(const loop::TickRecord& sample, std::uint8_t* const* images,
                          record::FrameInfo* frames) noexcept {
  Impl& s = *impl_;
  std::optional<std::int64_t> sample_ns;
  const auto clock_deadline = std::chrono::steady_clock::now() + kClockWait;
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      sample_ns = s.sampleTime(sample);
    }
    if (sample_ns || std::chrono::steady_clock::now() > clock_deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  // Frames stamped before the sample may still be on their way.
  if (sample_ns)
    while (clockNs(CLOCK_REALTIME) < *sample_ns + kArrivalGraceNs &&
           !s.stop_requested.load(std::memory_order_acquire))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::lock_guard<std::mutex> lock(s.mutex);
  const auto max_delay_ns = static_cast<std::int64_t>(s.max_delay_s * 1e9);
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    Camera& c = s.cameras[i];
    ++c.captured;
    const Frame* chosen = nullptr;
    if (sample_ns)
      for (auto it = c.held.rbegin(); it != c.held.rend() && chosen == nullptr; ++it)
        if (it->stamp_ns <= *sample_ns) chosen = &*it;
    const std::size_t bytes = c.stream.bytes();
    bool stale = true;
    std::int64_t age_ns = 0;
    if (chosen != nullptr) {
      std::copy(chosen->pixels.begin(), chosen->pixels.end(), images[i]);
      age_ns = *sample_ns - chosen->stamp_ns;
      stale = age_ns > max_delay_ns;
      const std::int64_t offset = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
      frames[i] = {s.clock.loopTime(chosen->stamp_ns - offset), stale};
      Impl::dropBefore(c, *sample_ns);
    } else {
      std::fill(images[i], images[i] + bytes, 0);
      frames[i] = {std::numeric_limits<double>::quiet_NaN(), true};
      ++c.without_frame;
    }
    if (stale) ++c.stale_samples;
    if (stale != c.stale) {
      c.stale = stale;
      try {
        if (stale && chosen != nullptr)
          fmt::print(stderr,
                     "crisp: recording: camera {} is stale at t = {:.3f} s: its newest frame is "
                     "{:.3f} s old (--max-image-delay {} s)\n",
                     c.choice.name, sample.t, 1e-9 * static_cast<double>(age_ns), s.max_delay_s);
        else if (stale && sample_ns && !c.held.empty())
          // Frames there, all stamped after the sample: the driver's clock runs ahead.
          fmt::print(stderr,
                     "crisp: recording: camera {} is stale at t = {:.3f} s: its frames are "
                     "stamped after the sample (the oldest kept by {:.3f} s); is the clock of "
                     "the computer that stamps them ahead of this one's (NTP, PTP)?\n",
                     c.choice.name, sample.t,
                     1e-9 * static_cast<double>(c.held.front().stamp_ns - *sample_ns));
        else if (stale)
          fmt::print(stderr,
                     "crisp: recording: camera {} is stale at t = {:.3f} s: no frame from {} "
                     "yet\n",
                     c.choice.name, sample.t, c.topic);
        else
          fmt::print(stderr, "crisp: recording: camera {} is live again at t = {:.3f} s\n",
                     c.choice.name, sample.t);
      } catch (...) {
      }
    }
  }
  return true;
}

void WireCameras::pass(const loop::TickRecord& sample) noexcept {
  Impl& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const std::optional<std::int64_t> sample_ns = s.sampleTime(sample);
  if (!sample_ns) return;
  for (Camera& c : s.cameras) Impl::dropBefore(c, *sample_ns);
}

nlohmann::json WireCameras::statistics() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  nlohmann::json cameras = nlohmann::json::array();
  for (const Camera& c : impl_->cameras)
    cameras.push_back(
        {{"name", c.choice.name},
         {"topic", c.topic},
         {"compressed_topic", c.compressed_topic},
         {"width", c.stream.width},
         {"height", c.stream.height},
         {"frames_received", c.received},
         {"frames_invalid", c.invalid},
         {"invalid_reason",
          c.invalid_reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.invalid_reason)},
         {"stamps_replaced", c.stamps_replaced},
         {"samples_captured", c.captured},
         {"samples_stale", c.stale_samples},
         {"samples_without_frame", c.without_frame},
         {"frames_dropped_unseen", c.dropped_unseen}});
  return cameras;
}

}  // namespace crisp::session
#endif
