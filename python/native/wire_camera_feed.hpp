#pragma once
// Cameras on the wire for a Python client: ROS 2 camera drivers' sensor_msgs/Image (and
// CompressedImage on TOPIC/compressed), read by one thread on a participant of the robot's
// domain, namespace and interface, best effort (matching sensor-data and reliable drivers).
// Each camera keeps its newest decoded frame, resized to the size asked for (else the first
// frame's), with its header stamp (CLOCK_REALTIME s, as robot.time).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "crisp/dds/dds_config.hpp"

namespace crisp::python {

struct WireCameraSpec {
  std::string name;
  std::string topic;  // relative: under the namespace; '/' first: absolute
  int width = 0;      // 0: the first frame's size
  int height = 0;
};

struct WireFrame {
  std::vector<std::uint8_t> rgb;  // height x width x 3, rows from the top
  int width = 0;
  int height = 0;
  double stamp = 0.0;       // header stamp (s, CLOCK_REALTIME); arrival time if unusable
  std::uint64_t frame = 0;  // frames received so far, this one included
};

struct WireCameraStatus {
  std::string topic, compressed_topic;  // the DDS names
  int width = 0, height = 0;            // 0 until known
  double fps = 0.0;                     // measured from the recent arrivals; 0 before two
  std::uint64_t received = 0, invalid = 0;
  std::string invalid_reason;  // the last refused message's problem
};

class WireCameraFeed {
 public:
  // Throws std::runtime_error when DDS refuses the participant or a reader.
  WireCameraFeed(const dds::DdsConfig& network, const std::vector<WireCameraSpec>& cameras);
  ~WireCameraFeed();
  WireCameraFeed(const WireCameraFeed&) = delete;
  WireCameraFeed& operator=(const WireCameraFeed&) = delete;

  void stop();
  std::size_t size() const noexcept;
  // Camera i's newest frame; false before the first.
  bool latest(std::size_t camera, WireFrame& out) const;
  WireCameraStatus status(std::size_t camera) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::python
