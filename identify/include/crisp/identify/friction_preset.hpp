#pragma once
// Friction parameters in preset files, under the original CRISP controllers' names:
// friction.fp1, friction.fp2, friction.fp3 (one value per joint), and crisp's optional
// friction.viscous and friction.offset.
//
// Read from any YAML file that carries them, nested (`friction: {fp1: [...]}`) or dotted
// (`friction.fp1: [...]`): a robot description (datasets/robots/NAME/NAME.yaml), a crisp
// preset, the original's flat files, or a ROS 2 parameter file (under ros__parameters).
#include <stdexcept>
#include <string>
#include <vector>

#include "crisp/identify/friction_model.hpp"

namespace crisp::identify {

class FrictionPresetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One JointFriction per joint; throws FrictionPresetError naming the file, line and key
// when the parameters are missing, ambiguous (several controllers with different ones),
// of the wrong length or out of range (fp1 >= 0, fp2 >= 0, viscous >= 0).
std::vector<JointFriction> readFrictionPreset(const std::string& path, int dof);
std::vector<JointFriction> parseFrictionPreset(const std::string& yaml_text,
                                               const std::string& source, int dof);
// Whether the file has friction parameters at all (no error for a file without).
bool hasFrictionPreset(const std::string& path);

// A preset fragment: `friction:` with fp1, fp2, fp3 (and viscous, offset when asked),
// preceded by the comment lines given (without '#').
std::string frictionPresetYaml(const std::vector<JointFriction>& joints, bool with_viscous,
                               const std::vector<std::string>& comments);

}  // namespace crisp::identify
