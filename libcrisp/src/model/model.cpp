#include "crisp/model/model.hpp"

#include "crisp/model/urdf_loader.hpp"

namespace crisp {

int Model::frameIndex(const std::string& frame_name) const {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == frame_name) return static_cast<int>(i);
  }
  return -1;
}

int Model::requireFrame(const std::string& frame_name) const {
  const int index = frameIndex(frame_name);
  if (index >= 0) return index;
  std::string known;
  for (const Frame& frame : frames) known += (known.empty() ? "" : ", ") + frame.name;
  throw ModelError("unknown frame '" + frame_name + "' in model '" + name + "' (" + source +
                   "); known frames: " + known);
}

double Model::totalMass() const {
  double total = 0.0;
  for (const Joint& joint : joints) total += joint.body.mass;
  return total;
}

}  // namespace crisp
