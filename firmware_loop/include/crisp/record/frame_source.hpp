#pragma once
// What gives the images an episode stores with each sample (obs/<name>_image): the simulator's
// cameras, rendered from the sample's own tick record, or cameras on the wire (ROS 2 drivers
// over DDS), the newest frame not newer than the sample. Called on the recorder thread (never
// the loop's), one capture per sample taken into an episode, pass() for every other sample.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/loop/tick_record.hpp"

namespace crisp::record {

struct ImageStream {
  std::string name;  // obs/<name>_image
  int width = 0;
  int height = 0;
  // Where the frames come from (the image dataset's attribute "source"): "simulator", or the
  // DDS topic of a wire camera.
  std::string source = "simulator";
  // A wire camera's frames may be stale (older than max_image_delay_s before the sample):
  // obs/<name>_image_stale marks each sample.
  bool marks_stale = false;
  double max_image_delay_s = 0.0;
  std::size_t bytes() const { return static_cast<std::size_t>(3) * width * height; }
};

// What one captured frame is: the loop time of the state it shows (a simulated camera's: the
// sample's; a wire camera's: its stamp on the loop's clock, NaN without a frame) and whether it
// is stale.
struct FrameInfo {
  double t = 0.0;
  bool stale = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const std::vector<ImageStream>& streams() const = 0;
  // Writes each stream's image of `sample` to images[i] (height x width x 3 bytes, RGB, rows
  // from the top) and what it is to frames[i]. False when it could not (the images are then
  // undefined).
  virtual bool capture(const loop::TickRecord& sample, std::uint8_t* const* images,
                       FrameInfo* frames) noexcept = 0;
  // A sample the recorder took outside an episode: frames held for samples to come that are
  // older than it may go.
  virtual void pass(const loop::TickRecord& /*sample*/) noexcept {}
  // The recorder thread ends: what belongs to it (a GL context) is let go.
  virtual void release() noexcept {}
};

}  // namespace crisp::record
