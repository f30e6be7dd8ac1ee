#pragma once
// What gives the images an episode stores with each sample (obs/<name>_image): the simulator's
// cameras, rendered from the sample's own tick record. Called on the recorder thread (never the
// loop's), one capture per sample taken into an episode.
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
  std::size_t bytes() const { return static_cast<std::size_t>(3) * width * height; }
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const std::vector<ImageStream>& streams() const = 0;
  // Writes each stream's image of `sample` to images[i] (height x width x 3 bytes, RGB, rows
  // from the top). False when it could not (the images are then undefined).
  virtual bool capture(const loop::TickRecord& sample, std::uint8_t* const* images) noexcept = 0;
  // The recorder thread ends: what belongs to it (a GL context) is let go.
  virtual void release() noexcept {}
};

}  // namespace crisp::record
