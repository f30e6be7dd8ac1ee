// URDF text into the crisp model (libcrisp's loader: tinyxml, urdfdom, then crisp's own
// checks): any input either gives a model every algorithm can run on or throws ModelError.
// The chain is the root link to the link "tcp", as in the seed corpus.
#include <cmath>
#include <cstdint>
#include <string>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/model/data.hpp"
#include "fuzz_support.hpp"

namespace {

bool finite(const crisp::Transform& t) {
  return t.rotation.allFinite() && t.translation.allFinite();
}

void checkModel(const crisp::Model& model) {
  CRISP_FUZZ_CHECK(model.dof() <= crisp::kMaxDof);
  CRISP_FUZZ_CHECK(model.end_effector >= 0 &&
                   model.end_effector < static_cast<int>(model.frames.size()));
  for (const crisp::Joint& joint : model.joints) {
    CRISP_FUZZ_CHECK(finite(joint.placement));
    CRISP_FUZZ_CHECK(std::isfinite(joint.body.mass) && joint.body.mass > 0.0);
    CRISP_FUZZ_CHECK(joint.body.com.allFinite() && joint.body.inertia_com.allFinite());
    const crisp::JointLimits& l = joint.limits;
    CRISP_FUZZ_CHECK(std::isfinite(l.velocity) && l.velocity >= 0.0);
    CRISP_FUZZ_CHECK(std::isfinite(l.effort) && l.effort >= 0.0);
    if (!l.continuous) CRISP_FUZZ_CHECK(std::isfinite(l.lower) && l.lower <= l.upper);
  }
  for (const crisp::Frame& frame : model.frames) {
    CRISP_FUZZ_CHECK(frame.joint >= -1 && frame.joint < model.dof());
    CRISP_FUZZ_CHECK(finite(frame.placement));
  }
  // A model that loads is one the 1 kHz algorithms can use: at the middle of the limits
  // every result is finite.
  crisp::Data data(model);
  crisp::VectorX q = crisp::VectorX::Zero(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    const crisp::JointLimits& l = model.joints[i].limits;
    if (!l.continuous) q[i] = 0.5 * l.lower + 0.5 * l.upper;
  }
  const crisp::VectorX qd = crisp::VectorX::Ones(model.dof());
  CRISP_FUZZ_CHECK(finite(crisp::framePose(model, data, q, model.end_effector)));
  CRISP_FUZZ_CHECK(
      crisp::frameJacobian(model, data, q, model.end_effector, crisp::ReferenceFrame::kWorld)
          .allFinite());
  CRISP_FUZZ_CHECK(crisp::rnea(model, data, q, qd, qd).allFinite());
  CRISP_FUZZ_CHECK(crisp::crba(model, data, q).allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    checkModel(crisp::parseUrdfModel(xml, "fuzz.urdf", "", "tcp"));
  } catch (const crisp::ModelError& error) {
    CRISP_FUZZ_CHECK(std::string(error.what()).rfind("fuzz.urdf", 0) == 0);  // names the file
  }
  return 0;
}
