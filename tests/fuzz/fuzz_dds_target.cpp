// DDS target messages as the bridge of `crisp run --dds` converts them: the generated C
// structs (what Cyclone hands the reader) built from the input, then ros_values' toValue()
// and target_validation's checks, then the loop's mailboxes, as RobotBridge::takeTargets
// does. Whatever validation admits, the loop must accept (finite, the robot's sizes).
//
// The loop has the FR3's gripper (the Franka Hand of its robot preset), so the gripper's
// command topic goes the same way (gripper_wire's gripperTarget, then the gripper mailbox).
//
// Input: messages one after another, each a topic byte (% 5: 0 target_pose, 1
// target_joint, 2 target_wrench, 3 target_stiffness, 4
// gripper/gripper_position_controller/commands) and its fields in IDL order, in the
// encoding of fuzz_support.hpp's ByteReader: integers and doubles little-endian as they are,
// a string as a length byte and its bytes (length 255: a null pointer), a sequence as a
// count byte (% 16; 15: a null buffer) and its elements. A joint name whose length byte is
// 254 is the model's joint (next byte % dof), so valid names are one byte away.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <string>
#include <vector>

#include "crisp/dds/gripper_wire.hpp"
#include "crisp/dds/message_types.hpp"
#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/target_validation.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/control_loop.hpp"
#include "fr3_gripper.hpp"
#include "fuzz_support.hpp"
#include "idle_loop.hpp"

namespace {

using namespace crisp::dds;

// Owns what the C structs point into for one message.
class Arena {
 public:
  char* string(crisp::fuzz::ByteReader& in) {
    const std::uint8_t length = in.byte();
    if (length == 255) return nullptr;
    std::string text;
    if (length == 254) {
      const crisp::Model& model = crisp::fuzz::fr3Model();
      text = model.joints[in.byte() % model.dof()].name;
    } else {
      for (int i = 0; i < length && in.remaining() > 0; ++i)
        text.push_back(static_cast<char>(in.byte()));
    }
    strings_.push_back(text);  // NUL-terminated by std::string, as Cyclone's are
    return strings_.back().data();
  }

  dds_sequence_double doubles(crisp::fuzz::ByteReader& in) {
    dds_sequence_double sequence{};
    const int count = in.byte() % 16;
    if (count == 15) return sequence;  // _buffer null, _length 0
    doubles_.emplace_back();
    for (int i = 0; i < count; ++i) doubles_.back().push_back(in.number());
    sequence._maximum = sequence._length = static_cast<std::uint32_t>(count);
    sequence._buffer = doubles_.back().data();
    return sequence;
  }

  dds_sequence_string strings(crisp::fuzz::ByteReader& in) {
    dds_sequence_string sequence{};
    const int count = in.byte() % 16;
    if (count == 15) return sequence;
    pointers_.emplace_back();
    for (int i = 0; i < count; ++i) pointers_.back().push_back(string(in));
    sequence._maximum = sequence._length = static_cast<std::uint32_t>(count);
    sequence._buffer = pointers_.back().data();
    return sequence;
  }

  std::vector<std_msgs_msg_dds__MultiArrayDimension_>& dimensions() {
    dimensions_.emplace_back();
    return dimensions_.back();
  }

 private:
  std::deque<std::string> strings_;
  std::deque<std::vector<double>> doubles_;
  std::deque<std::vector<char*>> pointers_;
  std::deque<std::vector<std_msgs_msg_dds__MultiArrayDimension_>> dimensions_;
};

void header(crisp::fuzz::ByteReader& in, Arena& arena, std_msgs_msg_dds__Header_& out) {
  out.stamp.sec = in.integral<std::int32_t>();
  out.stamp.nanosec = in.integral<std::uint32_t>();
  out.frame_id = arena.string(in);
}

void vector3(crisp::fuzz::ByteReader& in, geometry_msgs_msg_dds__Vector3_& out) {
  out.x = in.number();
  out.y = in.number();
  out.z = in.number();
}

void checkStamp(const Stamp& stamp) {
  // The bridge's latency measurement: the distance of a stamp from now, in ns.
  const std::int64_t ns = stampNanoseconds(stamp);
  const std::int64_t taken = stampNanoseconds(stampNow());
  CRISP_FUZZ_CHECK(std::llabs(taken - ns) >= 0);
}

void pose(crisp::fuzz::ByteReader& in, Arena& arena, crisp::loop::TargetPublisher& targets) {
  PoseStampedMsg message{};
  header(in, arena, message.header);
  message.pose.position.x = in.number();
  message.pose.position.y = in.number();
  message.pose.position.z = in.number();
  message.pose.orientation.x = in.number();
  message.pose.orientation.y = in.number();
  message.pose.orientation.z = in.number();
  message.pose.orientation.w = in.number();
  const PoseValue value = toValue(message);
  crisp::Transform target;
  if (poseTarget(value, target) != InvalidReason::kNone) return;
  const crisp::Matrix3d r = target.rotation;
  CRISP_FUZZ_CHECK((r * r.transpose() - crisp::Matrix3d::Identity()).norm() < 1e-9);
  CRISP_FUZZ_CHECK(targets.publishPose(target));
  checkStamp(value.stamp);
}

void joint(crisp::fuzz::ByteReader& in, Arena& arena, crisp::loop::TargetPublisher& targets) {
  JointStateMsg message{};
  header(in, arena, message.header);
  message.name = arena.strings(in);
  message.position = arena.doubles(in);
  message.velocity = arena.doubles(in);
  message.effort = arena.doubles(in);
  const crisp::Model& model = crisp::fuzz::fr3Model();
  crisp::loop::JointTarget target;
  if (jointTarget(toValue(message), model, target) != InvalidReason::kNone) return;
  CRISP_FUZZ_CHECK(target.q.size() == model.dof() && target.q.allFinite());
  CRISP_FUZZ_CHECK(target.qd.size() == 0 || target.qd.size() == model.dof());
  CRISP_FUZZ_CHECK(targets.publishJoint(target));
}

void wrench(crisp::fuzz::ByteReader& in, Arena& arena, crisp::loop::TargetPublisher& targets) {
  WrenchStampedMsg message{};
  header(in, arena, message.header);
  vector3(in, message.wrench.force);
  vector3(in, message.wrench.torque);
  crisp::Vector6 target;
  if (wrenchTarget(toValue(message), target) != InvalidReason::kNone) return;
  CRISP_FUZZ_CHECK(targets.publishWrench(target));
}

// A std_msgs/Float64MultiArray: its layout (dimensions, offset), then its data.
void multiArray(crisp::fuzz::ByteReader& in, Arena& arena, Float64MultiArrayMsg& message) {
  const int dimensions = in.byte() % 4;
  auto& dims = arena.dimensions();
  for (int i = 0; i < dimensions; ++i) {
    std_msgs_msg_dds__MultiArrayDimension_ dimension{};
    dimension.label = arena.string(in);
    dimension.size = in.integral<std::uint32_t>();
    dimension.stride = in.integral<std::uint32_t>();
    dims.push_back(dimension);
  }
  message.layout.dim._maximum = message.layout.dim._length = static_cast<std::uint32_t>(dimensions);
  message.layout.dim._buffer = dims.empty() ? nullptr : dims.data();
  message.layout.data_offset = in.integral<std::uint32_t>();
  message.data = arena.doubles(in);
}

void stiffness(crisp::fuzz::ByteReader& in, Arena& arena, crisp::loop::TargetPublisher& targets) {
  Float64MultiArrayMsg message{};
  multiArray(in, arena, message);
  crisp::Matrix6 target;
  if (stiffnessTarget(toValue(message), target) != InvalidReason::kNone) return;
  CRISP_FUZZ_CHECK(target.allFinite() && target.diagonal().minCoeff() >= 0.0 &&
                   (target - target.transpose()).cwiseAbs().maxCoeff() <= 1e-6);
  CRISP_FUZZ_CHECK(targets.publishStiffness(target));
}

// Whatever the check admits is a command within the gripper's figures (what the loop's
// clamps then leave as it is), and a refusal says why.
void gripper(crisp::fuzz::ByteReader& in, Arena& arena, crisp::loop::TargetPublisher& targets) {
  Float64MultiArrayMsg message{};
  multiArray(in, arena, message);
  const crisp::control::GripperParameters& p = crisp::fuzz::fr3Gripper();
  crisp::control::GripperCommand command;
  std::string problem;
  const InvalidReason reason = gripperTarget(toValue(message), p, command, problem);
  CRISP_FUZZ_CHECK((reason == InvalidReason::kNone) == problem.empty());
  if (reason != InvalidReason::kNone) return;
  constexpr double kSlack = 1e-9;
  CRISP_FUZZ_CHECK(std::isfinite(command.opening) && std::isfinite(command.speed) &&
                   std::isfinite(command.force));
  CRISP_FUZZ_CHECK(command.opening >= p.opening_min - kSlack &&
                   command.opening <= p.opening_max + kSlack);
  CRISP_FUZZ_CHECK(command.speed >= 0.0 && command.speed <= p.max_speed + kSlack);
  CRISP_FUZZ_CHECK(command.force >= 0.0 && command.force <= p.force_peak + kSlack);
  CRISP_FUZZ_CHECK(targets.publishGripper(command));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto* fixture = new crisp::fuzz::IdleLoop(
      crisp::fuzz::fr3Model(),
      crisp::fuzz::fr3Gripper());  // never destroyed: no thread to join at exit
  static auto* targets = new crisp::loop::TargetPublisher(
      fixture->loop.claimTargets("fuzz", crisp::loop::TargetKinds::all()));
  crisp::fuzz::ByteReader in(data, size);
  Arena arena;
  for (int message = 0; message < 64 && in.remaining() > 0; ++message) {
    switch (in.byte() % 5) {
      case 0:
        pose(in, arena, *targets);
        break;
      case 1:
        joint(in, arena, *targets);
        break;
      case 2:
        wrench(in, arena, *targets);
        break;
      case 3:
        stiffness(in, arena, *targets);
        break;
      default:
        gripper(in, arena, *targets);
        break;
    }
  }
  return 0;
}
