// Controller presets (libcrisp/presets), every file shape: crisp's own presets (nested or
// dotted keys), the original's flat dotted files and ROS 2 parameter files, against the FR3.
// Any input either loads into parameters that pass control::validateParameters or throws
// PresetError; a loaded preset written back with presetYaml() loads to the same parameters,
// and applies as an override onto a shipped preset.
#include <cstdint>
#include <string>

#include "crisp/control/controller.hpp"
#include "crisp/presets/presets.hpp"
#include "fuzz_support.hpp"

namespace {

using crisp::presets::PresetError;

const crisp::presets::LoadedPreset& shippedPreset() {
  static const crisp::presets::LoadedPreset preset = crisp::presets::loadRobotPreset(
      std::string(CRISP_DATA_DIR) + "/robots/fr3", "cartesian_impedance", crisp::fuzz::fr3Model());
  return preset;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const crisp::Model& model = crisp::fuzz::fr3Model();
  const crisp::presets::LoadedPreset& base = shippedPreset();
  const std::string text(reinterpret_cast<const char*>(data), size);
  crisp::presets::LoadOptions options;
  // The dual-arm files of the corpus name joints with a namespace prefix.
  if (text.find("right_") != std::string::npos) options.joint_prefix = "right_";
  try {
    const crisp::presets::LoadedPreset loaded =
        crisp::presets::loadPresetText(text, "fuzz.yaml", model, options);
    crisp::control::validateParameters(loaded.parameters, model);  // must not throw
    const std::string written = crisp::presets::presetYaml(loaded.parameters, model);
    const crisp::presets::LoadedPreset again =
        crisp::presets::loadPresetText(written, "written.yaml", model);
    CRISP_FUZZ_CHECK(
        crisp::presets::parameterDifferences(loaded.parameters, again.parameters).empty());
  } catch (const PresetError& error) {
    CRISP_FUZZ_CHECK(std::string(error.what()).rfind("fuzz.yaml", 0) == 0);  // names the file
  }
  try {
    crisp::presets::applyOverridesText(base, text, "override.yaml", model, options);
  } catch (const PresetError&) {
  }
  return 0;
}
