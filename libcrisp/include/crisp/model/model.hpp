#pragma once
// Immutable description of a serial robot arm: joints from base to end effector,
// the rigid-body inertia each joint moves, and named frames.
//
// Conventions:
// - Every joint frame is chosen so that the joint moves about (revolute) or along
//   (prismatic) its local +z axis; the loader absorbs the URDF axis into the
//   placement, so the algorithms never handle arbitrary axes.
// - Joint i's frame, in its parent joint's frame, is placement * Rz(q_i) (revolute)
//   or placement * Tz(q_i) (prismatic). Joint 0's parent is the base frame.
// - Body i is everything rigidly attached to joint i (fixed links merged); its
//   inertia is expressed in joint i's frame, about the centre of mass.
// - Gravity is a vector in the base frame (default -9.81 z).
#include <string>
#include <vector>

#include "crisp/model/types.hpp"

namespace crisp {

enum class JointType { kRevolute, kPrismatic };

struct JointLimits {
  double lower = 0.0;  // rad or m; meaningless when continuous
  double upper = 0.0;
  double velocity = 0.0;  // rad/s or m/s, 0 = not given
  double effort = 0.0;    // Nm or N, 0 = not given
  bool continuous = false;
};

struct BodyInertia {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();          // in the joint frame
  Matrix3d inertia_com = Matrix3d::Zero();  // about the com, joint-frame axes
};

struct Joint {
  std::string name;
  std::string child_link;  // URDF link moved by this joint
  JointType type = JointType::kRevolute;
  Transform placement;  // in the parent joint's frame at q = 0
  JointLimits limits;
  BodyInertia body;
};

// A named frame rigidly attached to a joint's body (or to the base when joint = -1).
struct Frame {
  std::string name;
  int joint = -1;
  Transform placement;  // in the joint frame
};

struct Model {
  std::string name;
  std::string source;  // file the model was built from
  std::string base_frame;
  std::string end_effector_frame;
  std::vector<Joint> joints;               // base to end effector
  std::vector<Frame> frames;               // every link of the chain, joint frames, extra links
  std::vector<std::string> locked_joints;  // movable joints off the chain, held at 0
  Vector3d gravity{0.0, 0.0, -9.81};
  int end_effector = -1;  // index into frames

  int dof() const { return static_cast<int>(joints.size()); }
  // Index of a frame by name, -1 when absent.
  int frameIndex(const std::string& frame_name) const;
  // Like frameIndex, but throws ModelError listing the known frames.
  int requireFrame(const std::string& frame_name) const;
  double totalMass() const;
};

}  // namespace crisp
