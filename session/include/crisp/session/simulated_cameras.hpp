#pragma once
// The simulator's cameras as the recorder's frame source: each sample's images rendered from its
// own tick record (sim::CameraRenderer), so an episode's frame k shows the state of sample k.
#include <memory>
#include <vector>

#include "crisp/record/frame_source.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/sim/camera_renderer.hpp"

namespace crisp::session {

class SimulatedCameras : public record::FrameSource {
 public:
  // Throws std::runtime_error naming the MJCF when it lacks a camera, or why no offscreen GL
  // context could be made. Made before the loop starts; renders on the recorder thread.
  SimulatedCameras(const sim::MujocoPlant& plant, const std::vector<CameraDescription>& cameras);

  const std::vector<record::ImageStream>& streams() const override { return streams_; }
  bool capture(const loop::TickRecord& sample, std::uint8_t* const* images,
               record::FrameInfo* frames) noexcept override;
  void release() noexcept override { renderer_->release(); }

 private:
  std::vector<record::ImageStream> streams_;
  std::unique_ptr<sim::CameraRenderer> renderer_;
  bool niced_ = false;
};

}  // namespace crisp::session
