// Cameras on the wire, through the crisp binary, with the other end written here from the
// message definitions (the generated C types and Cyclone's C API, as a ROS 2 node or camera
// driver has them; not crisp's camera classes):
//   - `crisp run --dds --camera wrist` publishes sensor_msgs/Image (rgb8, the chosen size) and
//     CameraInfo (K from the MJCF camera's fovy), stamped on the robot's clock (the stamps
//     joint_states gives its ticks);
//   - `crisp record --wire-camera` records a driver's images (an Image in bgr8, and a PNG
//     CompressedImage), each sample with the newest frame not newer than it, the frame's stamp
//     in image_timestamps; a camera that stops is marked stale and reported.
// Discovery on a loaded machine can take seconds: generous bounds on waiting, assertions on
// what arrived.
#include <dds/dds.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "crisp/dds/participant.hpp"
#include "crisp/sanitizer_build.hpp"
#include "record_test_support.hpp"
#include "sensor_msgs.h"

namespace crisp::dds {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;
constexpr double kWaitS = 60.0;  // discovery on a loaded machine: a bound, not a goal

DdsConfig isolatedConfig(int offset, const std::string& name) {
  DdsConfig config;
  config.domain = 1 + static_cast<int>((getpid() * 13 + offset) % 200);
  config.ns = name + "_" + std::to_string(getpid());
  return config;
}

std::int64_t realtimeNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t stampNs(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}

dds_entity_t reader(const Participant& p, const dds_topic_descriptor_t* type,
                    const std::string& topic, bool reliable) {
  const dds_entity_t t = dds_create_topic(p.entity(), type, topic.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  if (reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 8);
  const dds_entity_t r = dds_create_reader(p.entity(), t, qos, nullptr);
  dds_delete_qos(qos);
  if (t < 0 || r < 0) throw std::runtime_error("test: DDS refused a reader of " + topic);
  return r;
}

dds_entity_t writer(const Participant& p, const dds_topic_descriptor_t* type,
                    const std::string& topic) {
  const dds_entity_t t = dds_create_topic(p.entity(), type, topic.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds_create_qos();
  // A camera driver's sensor-data QoS.
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  const dds_entity_t w = dds_create_writer(p.entity(), t, qos, nullptr);
  dds_delete_qos(qos);
  if (t < 0 || w < 0) throw std::runtime_error("test: DDS refused a writer of " + topic);
  return w;
}

template <class Visit>
void takeAll(dds_entity_t reader, Visit&& visit) {
  for (;;) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
    if (n <= 0) return;
    if (info.valid_data) visit(samples[0]);
    dds_return_loan(reader, samples, n);
  }
}

// The summary's JSON object: the last thing on stdout.
json summaryOf(const std::string& out) {
  const std::size_t brace = out.find("{\n");
  if (brace == std::string::npos) throw std::runtime_error("no JSON summary in: " + out);
  return json::parse(out.substr(brace));
}

TEST(WireCameras, RunDdsPublishesTheSimulatedWristCameraWithItsIntrinsicsOnTheRobotsClock) {
  const DdsConfig config = isolatedConfig(3, "cam");
  cli::ChildProcess run({CRISP_BINARY, "run", "--robot", "fr3", "--dds", "--domain",
                         std::to_string(config.domain), "--namespace", config.ns, "--camera",
                         "wrist:64x48", "--duration", "40", "--json", "--no-status"});
  Participant participant(config);
  const std::string root = "rt/" + config.ns + "/";
  const dds_entity_t images = reader(participant, &sensor_msgs_msg_dds__Image__desc,
                                     root + "camera/wrist/color/image_rect_raw", false);
  const dds_entity_t infos = reader(participant, &sensor_msgs_msg_dds__CameraInfo__desc,
                                    root + "camera/wrist/color/camera_info", true);
  const dds_entity_t joints =
      reader(participant, &sensor_msgs_msg_dds__JointState__desc, root + "joint_states", true);

  struct Image {
    std::uint32_t width, height, step;
    std::string encoding, frame_id;
    std::uint8_t big_endian;
    std::vector<std::uint8_t> data;
    std::int64_t stamp;
  };
  std::vector<Image> got;
  std::map<std::int64_t, std::vector<double>> k_by_stamp;
  std::map<std::int64_t, std::pair<std::uint32_t, std::uint32_t>> info_size;
  std::vector<std::int64_t> joint_stamps;
  const auto deadline = Clock::now() + std::chrono::duration<double>(kWaitS);
  while (Clock::now() < deadline &&
         (got.size() < 5 || k_by_stamp.size() < 5 || joint_stamps.empty())) {
    takeAll(images, [&](const void* sample) {
      const auto* m = static_cast<const sensor_msgs_msg_dds__Image_*>(sample);
      got.push_back({m->width, m->height, m->step, m->encoding, m->header.frame_id, m->is_bigendian,
                     std::vector<std::uint8_t>(m->data._buffer, m->data._buffer + m->data._length),
                     stampNs(m->header.stamp)});
    });
    takeAll(infos, [&](const void* sample) {
      const auto* m = static_cast<const sensor_msgs_msg_dds__CameraInfo_*>(sample);
      k_by_stamp[stampNs(m->header.stamp)] = std::vector<double>(m->k, m->k + 9);
      info_size[stampNs(m->header.stamp)] = {m->width, m->height};
      EXPECT_STREQ(m->distortion_model, "plumb_bob");
      EXPECT_DOUBLE_EQ(m->p[0], m->k[0]);
      EXPECT_DOUBLE_EQ(m->p[2], m->k[2]);
      EXPECT_DOUBLE_EQ(m->p[5], m->k[4]);
      EXPECT_DOUBLE_EQ(m->p[10], 1.0);
    });
    takeAll(joints, [&](const void* sample) {
      joint_stamps.push_back(
          stampNs(static_cast<const sensor_msgs_msg_dds__JointState_*>(sample)->header.stamp));
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.signal(SIGINT);
  const int code = run.wait();
  ASSERT_GE(got.size(), 5u) << "images never arrived; " << run.out();
  ASSERT_GE(k_by_stamp.size(), 5u) << "camera_info never arrived";
  ASSERT_FALSE(joint_stamps.empty());
  EXPECT_EQ(code, 0) << run.out();

  // fr3.xml: <camera name="wrist" ... fovy="60">: fy = 24 / tan(30 deg), square pixels.
  const double fy = 24.0 / std::tan(30.0 * M_PI / 180.0);
  const std::vector<double> k = {fy, 0, 32, 0, fy, 24, 0, 0, 1};
  int paired = 0;
  for (const Image& image : got) {
    EXPECT_EQ(image.encoding, "rgb8");
    EXPECT_EQ(image.width, 64u);
    EXPECT_EQ(image.height, 48u);
    EXPECT_EQ(image.step, 64u * 3);
    EXPECT_EQ(image.big_endian, 0);
    EXPECT_EQ(image.frame_id, "wrist_color_optical_frame");
    ASSERT_EQ(image.data.size(), 64u * 48 * 3);
    int lit = 0;
    for (std::uint8_t v : image.data) lit += v > 0;
    EXPECT_GT(lit, 64 * 48) << "a black image";
    // On the robot's clock: a whole number of 1 ms ticks from a joint_states stamp.
    EXPECT_EQ((image.stamp - joint_stamps.front()) % 1'000'000, 0)
        << "image stamp " << image.stamp << " is not on the tick grid of " << joint_stamps.front();
    EXPECT_LT(std::llabs(image.stamp - realtimeNs()), 120'000'000'000LL);
    if (const auto it = k_by_stamp.find(image.stamp); it != k_by_stamp.end()) {
      ++paired;
      for (int i = 0; i < 9; ++i) EXPECT_NEAR(it->second[i], k[i], 1e-9) << "K[" << i << "]";
      EXPECT_EQ(info_size[image.stamp], std::make_pair(64u, 48u));
    }
  }
  EXPECT_GT(paired, 0) << "no camera_info with an image's stamp";
  const json cameras = summaryOf(run.out()).at("dds").at("cameras");
  ASSERT_EQ(cameras.size(), 1u);
  EXPECT_EQ(cameras[0]["image_topic"], root + "camera/wrist/color/image_rect_raw");
  EXPECT_DOUBLE_EQ(cameras[0]["fovy_deg"].get<double>(), 60.0);
  EXPECT_GE(cameras[0]["frames_published"].get<int>(), static_cast<int>(got.size()));
}

// A PNG of an RGB image (the test's CompressedImage), by libpng.
std::vector<std::uint8_t> encodePng(int width, int height, const std::vector<std::uint8_t>& rgb) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr))
    throw std::runtime_error("png size");
  std::vector<std::uint8_t> png(size);
  if (!png_image_write_to_memory(&image, png.data(), &size, 0, rgb.data(), 0, nullptr))
    throw std::runtime_error("png write");
  png.resize(size);
  return png;
}

// Frame i of camera c, as RGB: red and green hold i, blue names the camera; a gradient across
// the image so that a swapped channel or row shows.
std::vector<std::uint8_t> framePixels(int width, int height, int i, int camera) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * width * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      p[0] = static_cast<std::uint8_t>(i & 0xff);
      p[1] = static_cast<std::uint8_t>(i >> 8);
      p[2] = static_cast<std::uint8_t>(camera * 100 + x + y);
    }
  return rgb;
}

// Three drivers: "wrist" sends sensor_msgs/Image in bgr8 (32x24) at 30 Hz all along; "front"
// sends PNG CompressedImages (40x30) at 30 Hz and stops 1 s after the robot's first
// joint_states; "ahead" sends wrist's images stamped 9 s in the future. Each frame's stamp is
// kept by its number.
class Drivers {
 public:
  explicit Drivers(const DdsConfig& config) : participant_(config) {
    const std::string root = "rt/" + config.ns + "/camera/";
    wrist_ = writer(participant_, &sensor_msgs_msg_dds__Image__desc,
                    root + "wrist/color/image_rect_raw");
    front_ = writer(participant_, &sensor_msgs_msg_dds__CompressedImage__desc,
                    root + "front/color/image_rect_raw/compressed");
    ahead_ = writer(participant_, &sensor_msgs_msg_dds__Image__desc,
                    root + "ahead/color/image_rect_raw");
    joints_ = reader(participant_, &sensor_msgs_msg_dds__JointState__desc,
                     "rt/" + config.ns + "/joint_states", true);
    thread_ = std::thread([this] { run(); });
  }
  ~Drivers() {
    stop_ = true;
    thread_.join();
  }
  std::map<int, std::int64_t> stamps(int camera) {
    std::lock_guard<std::mutex> lock(mutex_);
    return stamps_[camera];
  }
  std::optional<std::int64_t> frontStoppedAt() {
    std::lock_guard<std::mutex> lock(mutex_);
    return front_stopped_;
  }

 private:
  void run() {
    char bgr8[] = "bgr8";
    char png[] = "png";
    char frame_id[] = "camera_color_optical_frame";
    std::optional<Clock::time_point> robot_seen;
    for (int i = 1; !stop_; ++i) {
      const std::int64_t now = realtimeNs();
      const builtin_interfaces_msg_dds__Time_ stamp{
          static_cast<std::int32_t>(now / 1'000'000'000),
          static_cast<std::uint32_t>(now % 1'000'000'000)};
      std::vector<std::uint8_t> wrist = framePixels(32, 24, i, 0);
      for (std::size_t p = 0; p < wrist.size(); p += 3) std::swap(wrist[p], wrist[p + 2]);
      sensor_msgs_msg_dds__Image_ image{};
      image.header = {stamp, frame_id};
      image.height = 24;
      image.width = 32;
      image.encoding = bgr8;
      image.step = 32 * 3;
      image.data._length = image.data._maximum = static_cast<std::uint32_t>(wrist.size());
      image.data._buffer = wrist.data();
      dds_write(wrist_, &image);
      // "ahead": a driver whose clock runs 9 s ahead of this computer's (within the 10 s a
      // stamp may be off before it counts as no clock at all).
      image.header.stamp.sec += 9;
      dds_write(ahead_, &image);
      takeAll(joints_, [&](const void*) {
        if (!robot_seen) robot_seen = Clock::now();
      });
      const bool front_on = !robot_seen || Clock::now() - *robot_seen < std::chrono::seconds(1);
      if (front_on) {
        std::vector<std::uint8_t> encoded = encodePng(40, 30, framePixels(40, 30, i, 1));
        sensor_msgs_msg_dds__CompressedImage_ compressed{};
        compressed.header = {stamp, frame_id};
        compressed.format = png;
        compressed.data._length = compressed.data._maximum =
            static_cast<std::uint32_t>(encoded.size());
        compressed.data._buffer = encoded.data();
        dds_write(front_, &compressed);
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        stamps_[0][i] = now;
        if (front_on) stamps_[1][i] = now;
        if (!front_on && !front_stopped_) front_stopped_ = now;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(33'333));
    }
  }

  Participant participant_;
  dds_entity_t wrist_ = 0, front_ = 0, ahead_ = 0, joints_ = 0;
  std::mutex mutex_;
  std::map<int, std::int64_t> stamps_[2];
  std::optional<std::int64_t> front_stopped_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// What the episode holds, read back by h5py: per camera its frames' numbers (decoded from the
// pixels), image_timestamps and stale marks; the samples' timestamps.
json readEpisode(const std::string& path) {
  const std::string script = R"(
import h5py, json, numpy as np, sys
f = h5py.File(sys.argv[1], "r")
d = f["data/demo_0"]
out = {"timestamps": d["timestamps"][()].tolist(), "num_samples": int(d.attrs["num_samples"])}
for name, camera in (("wrist", 0), ("front", 1)):
    images = d["obs"][name + "_image"]
    frames = images[()].astype(int)
    h, w = frames.shape[1], frames.shape[2]
    gradient = camera * 100 + np.arange(w)[None, :] + np.arange(h)[:, None]
    exact = [bool((fr[:, :, 2] == gradient).all() and (fr[:, :, 0] == fr[0, 0, 0]).all()
                  and (fr[:, :, 1] == fr[0, 0, 1]).all()) for fr in frames]
    black = [bool((fr == 0).all()) for fr in frames]
    stamps = d["image_timestamps"][name][()]
    out[name] = {"shape": list(images.shape), "dtype": str(images.dtype),
                 "number": [int(fr[0, 0, 0] + 256 * fr[0, 0, 1]) for fr in frames],
                 "exact": exact, "black": black,
                 "t": [None if np.isnan(s) else float(s) for s in stamps],
                 "stale": d["obs"][name + "_image_stale"][()].astype(int).tolist(),
                 "stale_attribute": int(images.attrs["stale_samples"]),
                 "delay_attribute": float(images.attrs["max_image_delay_s"]),
                 "source": images.attrs["source"]}
print(json.dumps(out))
)";
  const test::CommandResult check =
      test::runShell("/usr/bin/python3 -c '" + script + "' " + path + " 2>&1");
  if (check.exit_code != 0) throw std::runtime_error(check.out);
  return json::parse(check.out);
}

TEST(WireCameras, RecordTakesTheNewestFrameNotNewerThanEachSampleAndMarksAStoppedCamera) {
  const DdsConfig config = isolatedConfig(5, "rec");
  const std::string dir = test::freshDirectory("wire_cameras").string();
  Drivers drivers(config);
  const std::string err = dir + "_stderr.txt";
  // --dds as well: the drivers time front's stop from the robot's first joint_states.
  cli::ChildProcess record({CRISP_BINARY,
                            "record",
                            "--out",
                            dir,
                            "--robot",
                            "fr3",
                            "--dds",
                            "--domain",
                            std::to_string(config.domain),
                            "--namespace",
                            config.ns,
                            "--duration",
                            "5",
                            "--episode-length",
                            "3",
                            "--episodes",
                            "1",
                            "--wire-camera",
                            "wrist",
                            "--wire-camera",
                            "front:40x30",
                            "--wire-camera",
                            "ahead",
                            "--max-image-delay",
                            "0.3",
                            "--json",
                            "--no-status"},
                           err);
  const int code = record.wait();
  std::ifstream stderr_file(err);
  const std::string errors((std::istreambuf_iterator<char>(stderr_file)), {});
  ASSERT_EQ(code, 0) << record.out() << errors;
  const json summary = summaryOf(record.out());
  const json recording = summary.at("recording");
  const std::uint64_t missed_ticks = summary.at("loop").at("missed_ticks");
  const json episode = readEpisode(recording.at("path"));
  const int n = episode["num_samples"];
  EXPECT_EQ(n, 90);
  const std::vector<double> sample_t = episode["timestamps"];

  for (int camera = 0; camera < 2; ++camera) {
    const char* name = camera == 0 ? "wrist" : "front";
    SCOPED_TRACE(name);
    const json& c = episode[name];
    const std::map<int, std::int64_t> sent = drivers.stamps(camera);
    EXPECT_EQ(c["dtype"], "uint8");
    EXPECT_EQ(c["shape"], (camera == 0 ? json{n, 24, 32, 3} : json{n, 30, 40, 3}));
    EXPECT_EQ(c["source"], "rt/" + config.ns + "/camera/" + name + "/color/image_rect_raw");
    EXPECT_DOUBLE_EQ(c["delay_attribute"].get<double>(), 0.3);
    // A frame's time is its sent stamp on the loop's clock: a constant offset from the stamp
    // while the loop keeps its grid (a loop that skipped deadlines moved it: then the offset
    // changes by the time skipped), never after its sample, in the order sent; and no frame
    // sent later than the sample's was at or before it (the newest was taken).
    std::optional<double> first_offset;
    int checked = 0;
    for (int i = 0; i < n; ++i) {
      if (c["black"][i]) continue;
      ASSERT_TRUE(c["exact"][i].get<bool>()) << "sample " << i << ": not a frame as sent";
      const int number = c["number"][i];
      ASSERT_EQ(sent.count(number), 1u) << "frame " << number;
      ASSERT_FALSE(c["t"][i].is_null());
      const double t = c["t"][i];
      const double offset = 1e-9 * static_cast<double>(sent.at(number)) - t;
      if (!first_offset) first_offset = offset;
      if (missed_ticks == 0) {
        EXPECT_NEAR(offset, *first_offset, 0.002) << "sample " << i << ": frame " << number;
      }
      EXPECT_LE(t, sample_t[i] + 1e-6) << "sample " << i << ": a frame newer than the sample";
      for (int j = 0; j < n; ++j) {
        if (c["black"][j] || c["number"][j].get<int>() <= number) continue;
        EXPECT_GE(c["t"][j].get<double>(), t) << "samples " << i << ", " << j << ": out of order";
        EXPECT_GT(c["t"][j].get<double>(), sample_t[i] - 1e-3)
            << "sample " << i << " took frame " << number << ", but frame " << c["number"][j]
            << " (sample " << j << ") was not newer than the sample";
      }
      // Stale: older than 0.3 s in wall time, which is at least the loop time between them
      // (equal while the loop keeps its grid). Within 2 ms of the bound either may be right.
      const double age = sample_t[i] - t;
      if (age > 0.302) {
        EXPECT_EQ(c["stale"][i].get<int>(), 1) << "sample " << i << ": " << age;
      }
      if (missed_ticks == 0 && age < 0.298) {
        EXPECT_EQ(c["stale"][i].get<int>(), 0) << "sample " << i << ": " << age;
      }
      ++checked;
    }
    EXPECT_GT(checked, n / 2);
    int stale = 0;
    for (int s : c["stale"]) stale += s;
    EXPECT_EQ(c["stale_attribute"].get<int>(), stale);
    // ThreadSanitizer's runtime parks threads for seconds now and then (see RobotBridge's
    // other_robot_wait_s): a live camera's frames may then come late; the stopped one is still
    // stale at the end.
    const bool parked_threads = CRISP_THREAD_SANITIZER;
    if (camera == 0) {
      if (!parked_threads) {
        EXPECT_EQ(stale, 0) << "wrist streamed all along";
      }
    } else {
      // front stopped ~1 s into the run (the episode starts with it): live first, stale from
      // 0.3 s after its last frame on, to the end.
      ASSERT_TRUE(drivers.frontStoppedAt().has_value());
      if (!parked_threads) {
        EXPECT_EQ(c["stale"][0].get<int>(), 0);
      }
      EXPECT_EQ(c["stale"][n - 1].get<int>(), 1);
      EXPECT_GT(stale, n / 3);
      EXPECT_LT(stale, n);
    }
  }
  if (!CRISP_THREAD_SANITIZER) {
    EXPECT_EQ(recording["stale_cameras"], json::array({"front", "ahead"}));
  }
  EXPECT_GT(recording["wire_cameras"][1]["samples_stale"].get<int>(), 0);
  if (!CRISP_THREAD_SANITIZER) {
    EXPECT_EQ(recording["wire_cameras"][0]["samples_stale"].get<int>(), 0);
  }
  EXPECT_EQ(recording["cameras"][1]["stale_samples"], episode["front"]["stale_attribute"]);
  EXPECT_THAT(errors, HasSubstr("camera front is stale at t = "));
  // Frames from a clock 9 s ahead are not "not newer" than a sample until 9 s after the
  // driver began (after this 3 s episode, unless starting up took over 6 s): none is taken,
  // every sample is stale, and stderr says why.
  ASSERT_EQ(recording["wire_cameras"].size(), 3u);
  const json& ahead = recording["wire_cameras"][2];
  EXPECT_GT(ahead["frames_received"].get<int>(), 0);
  EXPECT_GT(ahead["samples_without_frame"].get<int>(), 0);
  if (!CRISP_THREAD_SANITIZER) {
    EXPECT_EQ(ahead["samples_without_frame"], ahead["samples_captured"]);
    EXPECT_EQ(ahead["samples_stale"], ahead["samples_captured"]);
    EXPECT_EQ(recording["cameras"][2]["stale_samples"], n);
  }
  EXPECT_THAT(errors, HasSubstr("camera ahead is stale at t = 0.000 s: its frames are stamped "
                                "after the sample (the oldest kept by "));
}

TEST(WireCameras, BadChoicesAreBadUsageNamingTheOption) {
  const std::string dir = test::freshDirectory("wire_bad").string();
  const std::string record = std::string(CRISP_BINARY) + " record --out " + dir +
                             " --robot fr3 --duration 0.5 --episode-length 0.2 ";
  test::CommandResult r = test::runShell(record + "--wire-camera wr-ist 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--wire-camera wr-ist: the name must be letters, digits and _"));
  r = test::runShell(record + "--wire-camera wrist:64by48 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("expected NAME[:WIDTHxHEIGHT][=TOPIC]"));
  r = test::runShell(record + "--wire-camera wrist --fast 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--wire-camera: a camera on the wire delivers its frames in real "
                               "time; not with --fast"));
  r = test::runShell(record + "--wire-camera wrist --camera front 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--wire-camera with --camera"));
  r = test::runShell(record + "--wire-camera wrist:32x24 --max-image-delay 0 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--max-image-delay: expected seconds > 0"));
  // --domain and --namespace are where wire cameras are subscribed, else they need --dds.
  r = test::runShell(std::string(CRISP_BINARY) + " run --robot fr3 --duration 0.1 --domain 3 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--domain requires --dds or --wire-camera"));
  // No camera driver: the size cannot be learnt, and the message says how to give it. The
  // topics are under --namespace, given without --dds.
  r = test::runShell(record + "--domain 211 --namespace nowhere --wire-camera side 2>&1");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--wire-camera side: no image on "
                               "rt/nowhere/camera/side/color/image_rect_raw (sensor_msgs/Image)"));
  EXPECT_THAT(r.out, HasSubstr("give the size as side:WIDTHxHEIGHT"));
}

}  // namespace
}  // namespace crisp::dds
