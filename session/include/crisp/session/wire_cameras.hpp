#pragma once
// Cameras on the wire as the recorder's frame source (crisp record --wire-camera): the images a
// ROS 2 camera driver publishes (sensor_msgs/Image on TOPIC, sensor_msgs/CompressedImage on
// TOPIC/compressed; dds/camera_wire.hpp), so a real robot with real cameras records the
// episodes a simulated one does.
//
// A thread of its own takes the messages as they come (best effort: it matches a driver's
// sensor-data QoS and a reliable one), decodes them to RGB at the stream's size and keeps them,
// by the stamp in their header (CLOCK_REALTIME, as ROS 2 stamps), until the recorder has gone
// past them. It also watches the loop's ticks (dds::TickGrid) so that a sample's time and a
// frame's stamp are on one clock: a sample is due at its tick's deadline, a frame's time in the
// episode (image_timestamps) is its stamp's loop time on the loop's grid (which moves on when
// the loop skips deadlines). The sample's frame is the newest one not newer than the
// sample (it waits kArrivalGrace after the sample for frames still in flight); a frame older
// than max_image_delay_s before the sample, or none, is stale: obs/<name>_image_stale marks
// the sample, stderr says when a camera goes stale and comes back. A stamp of zero, or more
// than 10 s from the clock here, is from no usable clock: the arrival time replaces it
// (counted).
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "crisp/dds/dds_config.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/record/frame_source.hpp"
#include "crisp/session/camera_description.hpp"

namespace crisp::session {

// crisp_py's max_image_delay for a camera that policies read at 10 to 30 Hz.
inline constexpr double kDefaultMaxImageDelay = 0.1;

class WireCameras : public record::FrameSource {
 public:
  // Subscribes (on a participant of `network`) and starts taking images. A camera without a
  // size waits up to size_wait_s for its first image; std::runtime_error naming the camera and
  // its topics when none came, or when DDS refuses.
  WireCameras(const loop::ControlLoop& loop, const dds::DdsConfig& network,
              const std::vector<WireCameraChoice>& cameras, double max_image_delay_s,
              double size_wait_s = 10.0);
  ~WireCameras() override;  // stops
  WireCameras(const WireCameras&) = delete;
  WireCameras& operator=(const WireCameras&) = delete;

  const std::vector<record::ImageStream>& streams() const override;
  bool capture(const loop::TickRecord& sample, std::uint8_t* const* images,
               record::FrameInfo* frames) noexcept override;
  void pass(const loop::TickRecord& sample) noexcept override;

  void stop();  // after the recorder has finished
  // Per camera: {"name", "topic", "compressed_topic", "width", "height", "frames_received",
  // "frames_invalid", "invalid_reason", "stamps_replaced", "samples_captured",
  // "samples_stale", "samples_without_frame", "frames_dropped_unseen"}.
  nlohmann::json statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::session
