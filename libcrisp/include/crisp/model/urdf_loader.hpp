#pragma once
// Builds a Model from a URDF file through urdfdom.
#include <stdexcept>
#include <string>

#include "crisp/model/model.hpp"

namespace crisp {

// Configuration-time error with a message that names the file, element and rule.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The serial chain from base_frame to end_effector_frame (URDF link names).
// An empty base_frame means the URDF's root link. Throws ModelError.
Model loadUrdfModel(const std::string& urdf_path, const std::string& base_frame,
                    const std::string& end_effector_frame);
// Same, from XML text; source names it in messages.
Model parseUrdfModel(const std::string& urdf_xml, const std::string& source,
                     const std::string& base_frame, const std::string& end_effector_frame);

}  // namespace crisp
