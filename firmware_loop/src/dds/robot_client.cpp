#include "crisp/dds/robot_client.hpp"

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/participant.hpp"

namespace crisp::dds {

struct RobotClient::Impl {
  Impl(const DdsConfig& config, const ClientOptions& options)
      : participant(config),
        target_pose(participant, participant.topic(options.topics.pose)),
        target_joint(participant, participant.topic(options.topics.joint)),
        target_wrench(participant, participant.topic(options.topics.wrench)),
        target_stiffness(participant, participant.topic(options.topics.stiffness)),
        target_gripper(participant, participant.topic(options.topics.gripper)),
        target_joint_trajectory(participant, participant.topic(options.topics.joint_trajectory)),
        target_pose_path(participant, participant.topic(options.topics.pose_path)),
        current_pose(participant, participant.topic("current_pose"), stateQos(options)),
        current_twist(participant, participant.topic("current_twist"), stateQos(options)),
        external_wrench(participant, participant.topic("external_wrench"), stateQos(options)),
        joint_states(participant, participant.topic("joint_states"), stateQos(options)),
        gripper_states(participant, participant.topic(kGripperStateTopic), stateQos(options)),
        gripper_status(participant, participant.topic(kGripperStatusTopic), stateQos(options)),
        load_parameters(participant, participant.topic("load_parameters"), EndpointQos{true, 8}),
        switch_preset(participant, participant.topic("switch_preset"), EndpointQos{true, 8}),
        set_parameters(participant, participant.topic("set_parameters"), EndpointQos{true, 8}),
        parameter_result(participant, participant.topic("parameter_result"), EndpointQos{true, 8}) {
  }

  static EndpointQos stateQos(const ClientOptions& options) {
    EndpointQos qos;
    qos.keep_all = options.keep_all_states;
    return qos;
  }

  Participant participant;
  Writer<PoseStampedMsg> target_pose;
  Writer<JointStateMsg> target_joint;
  Writer<WrenchStampedMsg> target_wrench;
  Writer<Float64MultiArrayMsg> target_stiffness;
  Writer<Float64MultiArrayMsg> target_gripper;
  Writer<JointTrajectoryMsg> target_joint_trajectory;
  Writer<PathMsg> target_pose_path;
  Reader<PoseStampedMsg> current_pose;
  Reader<TwistStampedMsg> current_twist;
  Reader<WrenchStampedMsg> external_wrench;
  Reader<JointStateMsg> joint_states;
  Reader<JointStateMsg> gripper_states;
  Reader<StringMsg> gripper_status;
  Writer<StringMsg> load_parameters;
  Writer<StringMsg> switch_preset;
  Writer<StringMsg> set_parameters;
  Reader<StringMsg> parameter_result;
  std::mutex request_mutex;  // one request at a time, answered before the next

  std::optional<PoseValue> pose;
  std::optional<TwistValue> twist;
  std::optional<WrenchValue> wrench;
  std::optional<JointStateValue> joints;
  std::optional<JointStateValue> gripper_joints;
  std::string gripper_status_text;
  std::chrono::steady_clock::time_point gripper_arrived{};
  ClientCounts counts;
};

namespace {

template <class Value>
void stampIfUnset(Value& value) {
  if (value.stamp.sec == 0 && value.stamp.nanosec == 0) value.stamp = stampNow();
}

// Request ids: random per process, then counted, so that two clients' answers do not mix.
std::uint64_t nextRequestId() {
  static std::atomic<std::uint64_t> next{[] {
    std::random_device device;
    return (static_cast<std::uint64_t>(device()) << 20) & ((std::uint64_t{1} << 52) - 1);
  }()};
  return next.fetch_add(1);  // below 2^53: exact as a JSON number anywhere
}

}  // namespace

RobotClient::RobotClient(const DdsConfig& config, const ClientOptions& options)
    : impl_(std::make_unique<Impl>(config, options)) {}

RobotClient::~RobotClient() = default;

bool RobotClient::setTargetPose(PoseValue pose) {
  stampIfUnset(pose);
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_pose, pose);
}

bool RobotClient::setTargetJoint(JointStateValue joints) {
  stampIfUnset(joints);
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_joint, joints);
}

bool RobotClient::setTargetWrench(WrenchValue wrench) {
  stampIfUnset(wrench);
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_wrench, wrench);
}

bool RobotClient::setTargetStiffness(const std::array<double, 6>& stiffness) {
  return sendStiffnessArray({std::vector<double>(stiffness.begin(), stiffness.end())});
}

bool RobotClient::setTargetStiffness(const std::array<double, 36>& row_major) {
  return sendStiffnessArray({std::vector<double>(row_major.begin(), row_major.end())});
}

bool RobotClient::sendStiffnessArray(const ArrayValue& values) {
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_stiffness, values);
}

bool RobotClient::setGripper(const ArrayValue& data) {
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_gripper, data);
}

bool RobotClient::setJointTrajectory(const JointTrajectoryValue& trajectory) {
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_joint_trajectory, trajectory);
}

bool RobotClient::setPosePath(const PathValue& path) {
  std::lock_guard<std::mutex> lock(mutex_);
  return write(impl_->target_pose_path, path);
}

void RobotClient::pollLocked() {
  Impl& i = *impl_;
  // Two robots on one namespace and domain (an older crisp, another program): their joint
  // states would interleave, names and all, and targets would reach both. Refuse to guess.
  if (const int writers = i.joint_states.matchedWriters(); writers > 1)
    throw std::runtime_error(std::to_string(writers) + " robots publish " + i.joint_states.name() +
                             ": their states would interleave and both would take the targets; "
                             "stop all but one (crisp run --dds refuses to start a second robot "
                             "on the same namespace and domain)");
  i.counts.current_pose +=
      i.current_pose.takeEach([&](const PoseStampedMsg& m) { i.pose = toValue(m); });
  i.counts.current_twist +=
      i.current_twist.takeEach([&](const TwistStampedMsg& m) { i.twist = toValue(m); });
  i.counts.external_wrench +=
      i.external_wrench.takeEach([&](const WrenchStampedMsg& m) { i.wrench = toValue(m); });
  i.counts.joint_states +=
      i.joint_states.takeEach([&](const JointStateMsg& m) { i.joints = toValue(m); });
  const int gripper_states =
      i.gripper_states.takeEach([&](const JointStateMsg& m) { i.gripper_joints = toValue(m); });
  if (gripper_states > 0) i.gripper_arrived = std::chrono::steady_clock::now();
  i.counts.gripper_joint_states += gripper_states;
  i.counts.gripper_status +=
      i.gripper_status.takeEach([&](const StringMsg& m) { i.gripper_status_text = toValue(m); });
}

std::optional<PoseValue> RobotClient::currentPose() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  return impl_->pose;
}

std::optional<TwistValue> RobotClient::currentTwist() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  return impl_->twist;
}

std::optional<WrenchValue> RobotClient::externalWrench() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  return impl_->wrench;
}

std::optional<JointStateValue> RobotClient::jointStates() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  return impl_->joints;
}

std::optional<GripperStateValue> RobotClient::gripperState() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  const Impl& i = *impl_;
  if (!i.gripper_joints) return std::nullopt;
  GripperStateValue value;
  value.joints = *i.gripper_joints;
  value.status = i.gripper_status_text;
  value.age_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - i.gripper_arrived).count();
  return value;
}

ClientCounts RobotClient::counts() {
  std::lock_guard<std::mutex> lock(mutex_);
  pollLocked();
  return impl_->counts;
}

bool RobotClient::waitForRobot(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pollLocked();
      const Impl& i = *impl_;
      const bool targets_heard =
          i.target_pose.matchedReaders() > 0 && i.target_joint.matchedReaders() > 0 &&
          i.target_wrench.matchedReaders() > 0 && i.target_stiffness.matchedReaders() > 0;
      if (targets_heard && i.pose && i.joints) return true;
    }
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::optional<ParameterResult> RobotClient::request(int topic, const std::string& json_text,
                                                    std::uint64_t id, double timeout_s) {
  Impl& i = *impl_;
  std::lock_guard<std::mutex> one_at_a_time(i.request_mutex);
  Writer<StringMsg>& writer = topic == 0   ? i.load_parameters
                              : topic == 1 ? i.switch_preset
                                           : i.set_parameters;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  // The robot must read the request and we its answer: wait for both matches first.
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (writer.matchedReaders() > 0 && i.parameter_result.matchedWriters() > 0) break;
    }
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    i.parameter_result.takeEach([](const StringMsg&) {});  // stale answers
    if (!write(writer, json_text)) return std::nullopt;
  }
  for (;;) {
    std::optional<ParameterResult> result;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      i.parameter_result.takeEach([&](const StringMsg& message) {
        const nlohmann::json answer = nlohmann::json::parse(toValue(message), nullptr, false);
        if (!answer.is_object() || !answer.contains("id") || !answer["id"].is_number_unsigned() ||
            answer["id"].get<std::uint64_t>() != id)
          return;  // another client's
        ParameterResult r;
        r.request = answer.value("request", std::string());
        r.accepted = answer.value("accepted", false);
        r.reason = answer.value("reason", std::string());
        r.running = answer.value("running", std::string());
        result = r;
      });
    }
    if (result) return result;
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<ParameterResult> RobotClient::loadParameters(const std::string& path,
                                                           const std::string& controller,
                                                           const std::string& joint_prefix,
                                                           double timeout_s) {
  const std::uint64_t id = nextRequestId();
  nlohmann::json request = {{"id", id}, {"path", path}};
  if (!controller.empty()) request["controller"] = controller;
  if (!joint_prefix.empty()) request["joint_prefix"] = joint_prefix;
  return this->request(0, request.dump(), id, timeout_s);
}

std::optional<ParameterResult> RobotClient::switchPreset(const std::string& name,
                                                         double timeout_s) {
  const std::uint64_t id = nextRequestId();
  return request(1, nlohmann::json{{"id", id}, {"name", name}}.dump(), id, timeout_s);
}

std::optional<ParameterResult> RobotClient::setParameters(
    const std::vector<std::pair<std::string, std::string>>& json_values, double timeout_s) {
  const std::uint64_t id = nextRequestId();
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [key, value] : json_values) {
    const nlohmann::json parsed = nlohmann::json::parse(value, nullptr, false);
    if (parsed.is_discarded())
      throw std::invalid_argument("parameter " + key + ": '" + value + "' is not JSON");
    parameters[key] = parsed;
  }
  return request(2, nlohmann::json{{"id", id}, {"parameters", parameters}}.dump(), id, timeout_s);
}

int RobotClient::targetPoseReaders() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->target_pose.matchedReaders();
}

int RobotClient::jointTrajectoryReaders() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->target_joint_trajectory.matchedReaders();
}

int RobotClient::posePathReaders() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->target_pose_path.matchedReaders();
}

int RobotClient::jointStatesWriters() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->joint_states.matchedWriters();
}

int RobotClient::gripperStateWriters() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->gripper_states.matchedWriters();
}

int RobotClient::gripperCommandReaders() {
  std::lock_guard<std::mutex> lock(mutex_);
  return impl_->target_gripper.matchedReaders();
}

}  // namespace crisp::dds
