#include "crisp/session/simulated_cameras.hpp"

#include <sys/resource.h>
#include <unistd.h>

namespace crisp::session {
namespace {

constexpr int kRenderNice = 10;

std::vector<sim::RenderCamera> renderCameras(const std::vector<CameraDescription>& cameras) {
  std::vector<sim::RenderCamera> render;
  for (const CameraDescription& c : cameras) render.push_back({c.name, c.width, c.height});
  return render;
}

}  // namespace

SimulatedCameras::SimulatedCameras(const sim::MujocoPlant& plant,
                                   const std::vector<CameraDescription>& cameras)
    : renderer_(std::make_unique<sim::CameraRenderer>(plant, renderCameras(cameras))) {
  for (const CameraDescription& c : cameras) streams_.push_back({c.name, c.width, c.height});
}

bool SimulatedCameras::capture(const loop::TickRecord& sample, std::uint8_t* const* images,
                               record::FrameInfo* frames) noexcept {
  // The thread that renders yields to the loop's (nice 10): frames may wait in the sample ring,
  // ticks may not.
  if (!niced_) {
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), kRenderNice);
    niced_ = true;
  }
  renderer_->pose(sample);
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    frames[i] = {sample.t, false};
    if (!renderer_->render(i, images[i])) return false;
  }
  return true;
}

}  // namespace crisp::session
