#include "crisp/dds/robot_bridge.hpp"

#include <fmt/core.h>
#include <time.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/gripper_wire.hpp"
#include "crisp/dds/participant.hpp"
#include "crisp/dds/robot_instance.hpp"
#include "crisp/dds/ros_values.hpp"
#include "crisp/dds/target_validation.hpp"
#include "crisp/dds/tick_clock.hpp"
#include "crisp/dds/trajectory_wire.hpp"

namespace crisp::dds {
namespace {

std::int64_t monotonicNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// CLOCK_REALTIME minus CLOCK_MONOTONIC now: maps the loop's clock to the stamps' clock.
std::int64_t realtimeOffsetNs() noexcept { return stampNanoseconds(stampNow()) - monotonicNs(); }

// A stamp further than this from now is from another clock (or no stamp at all).
constexpr std::int64_t kUsableStampNs = 10'000'000'000;
// How often the bridge looks at the loop's state while a latency probe waits for its tick.
constexpr std::int64_t kProbePollNs = 50'000;
// Retry interval when a state topic is due but the loop has not ticked since.
constexpr std::int64_t kStaleRetryNs = 100'000;

// A state topic group's publication schedule: absolute due times on a grid.
struct StateSchedule {
  std::int64_t period_ns = 0;  // 0: off
  std::int64_t next_due_ns = 0;
  std::int64_t retry_ns = 0;  // earlier than next_due_ns while waiting for a fresh tick
  std::uint64_t last_tick = 0;
  bool published_any = false;
  bool at_loop_rate = false;

  bool enabled() const noexcept { return period_ns > 0; }
  std::int64_t wakeAt() const noexcept { return retry_ns != 0 ? retry_ns : next_due_ns; }
};

// A pose target on its way to the loop, to time the first tick that uses it.
struct LatencyProbe {
  bool pending = false;
  std::int64_t stamp_ns = 0;  // CLOCK_REALTIME
  std::uint64_t first_possible_tick = 0;
  std::uint64_t last_mismatch_tick = 0;
  bool seen_mismatch = false;
  Transform pose;
};

bool sameTarget(const loop::TickRecord& r, const Transform& pose) {
  if (r.target_position[0] != pose.translation[0] || r.target_position[1] != pose.translation[1] ||
      r.target_position[2] != pose.translation[2])
    return false;
  const Eigen::Quaterniond q(pose.rotation);
  const double dot = std::abs(q.x() * r.target_quaternion[0] + q.y() * r.target_quaternion[1] +
                              q.z() * r.target_quaternion[2] + q.w() * r.target_quaternion[3]);
  return dot > 1.0 - 1e-9;
}

// How often the bridge asks its readers about publishers they cannot match.
constexpr std::int64_t kQosCheckNs = 100'000'000;

const char* policyName(dds_qos_policy_id_t policy) {
  switch (policy) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "reliability";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "durability";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "deadline";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "liveliness";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "ownership";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "presentation";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "destination order";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "latency budget";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "data representation";
    default:
      return "a QoS policy";
  }
}

// One robot per domain and namespace: refuses (before this bridge publishes anything) when
// another already publishes joint_states there.
bool refuseAnotherRobot(const Participant& participant, const BridgeConfig& config) {
  const std::string topic = participant.topic("joint_states");
  if (const std::optional<OtherPublisher> other =
          findOtherPublisher(participant, topic, config.other_robot_wait_s))
    throw std::runtime_error(
        "--dds: another robot already publishes " + topic + " on domain " +
        std::to_string(config.dds.domain) + ": " + other->who +
        "; stop it, or give this one another --namespace or --domain (two robots on one "
        "namespace would interleave their joint states)");
  return true;
}

}  // namespace

void validateBridgeConfig(const BridgeConfig& config) {
  validateConfig(config.dds);
  const auto check = [](double rate, const char* option) {
    if (!(rate >= 0.0 && rate <= 10000.0))
      throw std::invalid_argument(
          fmt::format("{} must be within 0..10000 Hz (0: off), got {}", option, rate));
  };
  check(config.pose_rate_hz, "--dds-pose-rate");
  check(config.joint_rate_hz, "--dds-joint-rate");
  check(config.gripper_rate_hz, "the gripper's state rate");
}

struct RobotBridge::Impl {
  Impl(loop::ControlLoop& l, const BridgeConfig& c)
      : loop(l),
        model(l.model()),
        config(c),
        data(l.model()),
        publisher(l.claimTargets(kSource, c.targets)),  // first: refused before DDS starts
        participant(c.dds),
        alone(refuseAnotherRobot(participant, c)),
        // The gripper's writers before the arm's: discovery announces a participant's
        // endpoints in the order they are made, so a client that has the arm's state has seen
        // these too and knows whether the robot has a gripper.
        gripper_states(l.gripper() ? std::make_unique<Writer<JointStateMsg>>(
                                         participant, participant.topic(kGripperStateTopic))
                                   : nullptr),
        gripper_status(l.gripper() ? std::make_unique<Writer<StringMsg>>(
                                         participant, participant.topic(kGripperStatusTopic))
                                   : nullptr),
        current_pose(participant, participant.topic("current_pose")),
        current_twist(participant, participant.topic("current_twist")),
        external_wrench(participant, participant.topic("external_wrench")),
        joint_states(participant, participant.topic("joint_states"),
                     EndpointQos{true, 1, false, thisInstance()}),
        tick_clock(l.period()) {
    const auto subscribe = [&](auto& reader, loop::TargetKind kind, const std::string& name,
                               const EndpointQos& qos = {}) {
      if (!c.targets.contains(kind)) return;
      reader.emplace(participant, participant.topic(name), qos);
      statistics_index[static_cast<int>(kind)] = static_cast<int>(statistics.targets.size());
      statistics.targets.push_back({participant.topic(name)});
    };
    // The gripper's reader first, for the same reason as its writers.
    if (l.gripper()) subscribe(target_gripper, loop::TargetKind::kGripper, c.topics.gripper);
    subscribe(target_pose, loop::TargetKind::kPose, c.topics.pose);
    subscribe(target_joint, loop::TargetKind::kJoint, c.topics.joint);
    subscribe(target_wrench, loop::TargetKind::kWrench, c.topics.wrench);
    subscribe(target_stiffness, loop::TargetKind::kStiffness, c.topics.stiffness);
    // Both chunk topics write the trajectory mailbox; the path has a statistics slot of its own.
    // A few chunks queue (none lost between two takes: each one is checked and counted in
    // order, the newest wins); the match with a client's QoS is the single targets'.
    const EndpointQos chunks{true, 8};
    subscribe(target_joint_trajectory, loop::TargetKind::kTrajectory, c.topics.joint_trajectory,
              chunks);
    if (c.targets.contains(loop::TargetKind::kTrajectory)) {
      target_pose_path.emplace(participant, participant.topic(c.topics.pose_path), chunks);
      statistics_index[kPathSlot] = static_cast<int>(statistics.targets.size());
      statistics.targets.push_back({participant.topic(c.topics.pose_path)});
    }
    // Parameter requests: may queue a few (a client's load then switch), each answered.
    const EndpointQos requests{true, 8};
    const loop::ParameterRequests& r = c.parameter_requests;
    if (r.load_file)
      load_parameters.emplace(participant, participant.topic("load_parameters"), requests);
    if (r.switch_preset)
      switch_preset.emplace(participant, participant.topic("switch_preset"), requests);
    if (r.set) set_parameters.emplace(participant, participant.topic("set_parameters"), requests);
    if (r.load_file || r.switch_preset || r.set)
      parameter_result.emplace(participant, participant.topic("parameter_result"), requests);
    const double loop_rate = 1.0 / l.period();
    for (const char* name : {"current_pose", "current_twist", "external_wrench"})
      statistics.states.push_back({participant.topic(name), c.pose_rate_hz});
    statistics.states.push_back({participant.topic("joint_states"), c.joint_rate_hz});
    if (gripper_states) {
      statistics.states.push_back({participant.topic(kGripperStateTopic), c.gripper_rate_hz});
      statistics.states.push_back({participant.topic(kGripperStatusTopic), c.gripper_rate_hz});
      gripper_schedule.period_ns =
          c.gripper_rate_hz > 0 ? static_cast<std::int64_t>(1e9 / c.gripper_rate_hz) : 0;
      gripper_schedule.at_loop_rate = c.gripper_rate_hz >= loop_rate * 0.999;
      gripper_value.name = c.gripper_joints;
      if (gripper_value.name.empty()) gripper_value.name = {"finger_joint1", "finger_joint2"};
    }
    pose_schedule.period_ns =
        c.pose_rate_hz > 0 ? static_cast<std::int64_t>(1e9 / c.pose_rate_hz) : 0;
    pose_schedule.at_loop_rate = c.pose_rate_hz >= loop_rate * 0.999;
    joint_schedule.period_ns =
        c.joint_rate_hz > 0 ? static_cast<std::int64_t>(1e9 / c.joint_rate_hz) : 0;
    joint_schedule.at_loop_rate = c.joint_rate_hz >= loop_rate * 0.999;
    for (const Joint& j : model.joints) joint_value.name.push_back(j.name);
    joint_value.position.resize(model.dof());
    joint_value.velocity.resize(model.dof());
    joint_value.effort.resize(model.dof());

    waitset = dds_create_waitset(participant.entity());
    wake = dds_create_guardcondition(participant.entity());
    if (waitset < 0 || wake < 0) throw std::runtime_error("DDS waitset: " + ddsError(waitset));
    dds_waitset_attach(waitset, wake, 0);
    const auto attach = [&](const auto& reader) {
      if (!reader) return;
      dds_set_status_mask(reader->entity(), DDS_DATA_AVAILABLE_STATUS);
      dds_waitset_attach(waitset, reader->entity(), reader->entity());
    };
    attach(target_pose);
    attach(target_joint);
    attach(target_wrench);
    attach(target_stiffness);
    attach(target_gripper);
    attach(target_joint_trajectory);
    attach(target_pose_path);
    attach(load_parameters);
    attach(switch_preset);
    attach(set_parameters);
  }

  ~Impl() {
    dds_delete(waitset);
    dds_delete(wake);
  }

  void run() noexcept;
  // The one-publisher rule, then validation; returns true if the message may go on.
  // problem: what validation found beyond the reason's name, kept in the statistics.
  bool admit(int topic, int publishers, InvalidReason reason, const std::string& problem = {});
  void takeTargets();
  // A chunk: its header stamp (CLOCK_REALTIME) to loop time (zero: nullopt, from arrival), then
  // read(stamp, now, problem) fills `chunk`; through admit() to the loop.
  template <class Read>
  void offerTrajectory(int slot, int publishers, const Stamp& header, Read&& read);
  void takeParameterRequests();
  // Answers on parameter_result and counts; problem empty: applied.
  void answer(const char* request, const nlohmann::json& id, const std::string& problem,
              bool malformed);
  void observeState();
  void publishDue(std::int64_t now);
  // The tick's own time (its deadline, loop time r.t) on CLOCK_REALTIME: the state messages'
  // stamp, which a client may send back as a chunk's stamp; now until a tick was observed.
  Stamp tickStamp(const loop::TickRecord& r) const noexcept;
  void publishPoseGroup(const loop::TickRecord& r);
  void publishJointStates(const loop::TickRecord& r);
  void publishGripper(const loop::TickRecord& r);
  void countPublication(int state_index, bool ok, bool matched);
  void checkIncompatibleQos();

  static constexpr const char* kSource = "DDS topics";
  // Per-topic slots are the target kinds, and one more for the pose path (kTrajectory's slot
  // is the joint trajectory's).
  static constexpr int kPathSlot = loop::kTargetKinds;
  static constexpr int kTopicSlots = loop::kTargetKinds + 1;

  loop::ControlLoop& loop;
  const Model& model;
  BridgeConfig config;
  Data data;
  loop::TargetPublisher publisher;
  Participant participant;
  bool alone;  // no other robot on the domain and namespace: checked before publishing
  // The subscribed ones (config.targets) and their entries in statistics.targets.
  std::optional<Reader<PoseStampedMsg>> target_pose;
  std::optional<Reader<JointStateMsg>> target_joint;
  std::optional<Reader<WrenchStampedMsg>> target_wrench;
  std::optional<Reader<Float64MultiArrayMsg>> target_stiffness;
  std::optional<Reader<Float64MultiArrayMsg>> target_gripper;  // a gripper and its kind claimed
  std::optional<Reader<JointTrajectoryMsg>> target_joint_trajectory;
  std::optional<Reader<PathMsg>> target_pose_path;
  std::array<int, kTopicSlots> statistics_index{-1, -1, -1, -1, -1, -1, -1};
  loop::TargetTrajectory chunk;  // ~25 KB: read into here, not onto the stack
  // Parameter requests (config.parameter_requests' kinds) and their answers.
  std::optional<Reader<StringMsg>> load_parameters, switch_preset, set_parameters;
  std::optional<Writer<StringMsg>> parameter_result;

  // The gripper's state (a loop with a gripper); statistics.states[4] and [5].
  std::unique_ptr<Writer<JointStateMsg>> gripper_states;
  std::unique_ptr<Writer<StringMsg>> gripper_status;
  Writer<PoseStampedMsg> current_pose;
  Writer<TwistStampedMsg> current_twist;
  Writer<WrenchStampedMsg> external_wrench;
  Writer<JointStateMsg> joint_states;
  dds_entity_t waitset = 0;
  dds_entity_t wake = 0;

  TickClock tick_clock;
  // The robot's clock on the wire: CLOCK_REALTIME of tick 0's deadline, fixed at the first
  // tick seen, so that a stamp is the tick's loop time plus a constant whichever tick it came
  // from. (tick_clock re-anchors when the loop skips deadlines; a stamp made before that and
  // read back after would be off by the skipped ticks.)
  bool stamp_epoch_set = false;
  std::int64_t stamp_epoch_ns = 0;
  // The same epoch for other threads (tickStamp()): stored once, then the flag released.
  std::atomic<std::int64_t> shared_epoch_ns{0};
  std::atomic<bool> shared_epoch_set{false};
  std::int64_t period_ns = 0;
  loop::TickRecord record;
  std::uint64_t records_seen = 0;  // latestState()'s count at the last look
  std::uint64_t observed_tick = 0;
  LatencyProbe probe;
  StateSchedule pose_schedule, joint_schedule, gripper_schedule;
  JointStateValue joint_value, gripper_value;
  std::array<bool, kTopicSlots> rule_reported{};
  std::int64_t next_qos_check_ns = 0;
  std::array<std::array<bool, kInvalidReasons>, kTopicSlots> invalid_reported{};
  BridgeStatistics statistics;

  std::thread thread;
  std::atomic<bool> stop_requested{false};
};

bool RobotBridge::Impl::admit(int topic, int publishers, InvalidReason reason,
                              const std::string& problem) {
  TargetTopicStatistics& s = statistics.targets[statistics_index[topic]];
  ++s.received;
  s.max_publishers = std::max(s.max_publishers, publishers);
  if (publishers > 1) {
    ++s.ignored_multiple_publishers;
    if (config.report_to_stderr && !rule_reported[topic])
      fmt::print(stderr,
                 "crisp run: dds: {} has {} publishers: its targets are ignored while more than "
                 "one publishes\n",
                 s.topic, publishers);
    rule_reported[topic] = true;
    return false;
  }
  if (rule_reported[topic] && config.report_to_stderr)
    fmt::print(stderr, "crisp run: dds: {} has one publisher again: its targets are accepted\n",
               s.topic);
  rule_reported[topic] = false;
  if (reason != InvalidReason::kNone) {
    ++s.invalid[static_cast<int>(reason)];
    if (!problem.empty() && s.refusals.size() < TargetTopicStatistics::kMaxRefusalsKept &&
        std::find(s.refusals.begin(), s.refusals.end(), problem) == s.refusals.end())
      s.refusals.push_back(problem);
    bool& reported = invalid_reported[topic][static_cast<int>(reason)];
    if (config.report_to_stderr && !reported)
      fmt::print(stderr,
                 "crisp run: dds: {}: invalid message ({}{}{}) ignored; further ones are counted "
                 "in the summary\n",
                 s.topic, invalidReasonName(reason), problem.empty() ? "" : ": ", problem);
    reported = true;
    return false;
  }
  ++s.accepted;
  return true;
}

void RobotBridge::Impl::takeTargets() {
  int publishers = 0;
  if (target_pose) {
    publishers = target_pose->matchedWriters();
    target_pose->takeEach([&](const PoseStampedMsg& message) {
      const PoseValue value = toValue(message);
      Transform pose;
      if (!admit(0, publishers, poseTarget(value, pose))) return;
      const std::int64_t taken = stampNanoseconds(stampNow());
      const std::uint64_t ticks_before = loop.ticks();
      publisher.publishPose(pose);
      if (probe.pending) ++statistics.latency_unmeasured;  // superseded
      probe.pending = false;
      const std::int64_t stamp = stampNanoseconds(value.stamp);
      if (std::llabs(taken - stamp) > kUsableStampNs) {
        ++statistics.latency_unmeasured;
        return;
      }
      statistics.transport_latency.record(std::max<std::int64_t>(0, taken - stamp));
      probe = {true, stamp, ticks_before, 0, false, pose};
    });
  }
  if (target_joint) {
    publishers = target_joint->matchedWriters();
    target_joint->takeEach([&](const JointStateMsg& message) {
      loop::JointTarget target;
      if (admit(1, publishers, jointTarget(toValue(message), model, target, loop.safety().hard)))
        publisher.publishJoint(target);
    });
  }
  if (target_wrench) {
    publishers = target_wrench->matchedWriters();
    target_wrench->takeEach([&](const WrenchStampedMsg& message) {
      Vector6 wrench;
      if (admit(2, publishers, wrenchTarget(toValue(message), wrench, loop.safety().hard)))
        publisher.publishWrench(wrench);
    });
  }
  if (target_stiffness) {
    publishers = target_stiffness->matchedWriters();
    target_stiffness->takeEach([&](const Float64MultiArrayMsg& message) {
      Matrix6 stiffness;
      if (admit(3, publishers, stiffnessTarget(toValue(message), stiffness)))
        publisher.publishStiffness(stiffness);
    });
  }
  if (target_gripper) {
    publishers = target_gripper->matchedWriters();
    const int topic = static_cast<int>(loop::TargetKind::kGripper);
    target_gripper->takeEach([&](const Float64MultiArrayMsg& message) {
      control::GripperCommand command;
      std::string problem;
      const InvalidReason reason =
          gripperTarget(toValue(message), *loop.gripper(), command, problem);
      if (admit(topic, publishers, reason, problem)) publisher.publishGripper(command);
    });
  }
  if (target_joint_trajectory) {
    publishers = target_joint_trajectory->matchedWriters();
    target_joint_trajectory->takeEach([&](const JointTrajectoryMsg& message) {
      const JointTrajectoryValue value = toValue(message);
      offerTrajectory(static_cast<int>(loop::TargetKind::kTrajectory), publishers, value.stamp,
                      [&](std::optional<double> stamp, double now, std::string& problem) {
                        return jointTrajectoryTarget(value, model, stamp, now, chunk, problem);
                      });
    });
  }
  if (target_pose_path) {
    publishers = target_pose_path->matchedWriters();
    target_pose_path->takeEach([&](const PathMsg& message) {
      const PathValue value = toValue(message);
      offerTrajectory(kPathSlot, publishers, value.stamp,
                      [&](std::optional<double> stamp, double now, std::string& problem) {
                        return pathTarget(value, model, stamp, now, chunk, problem);
                      });
    });
  }
}

template <class Read>
void RobotBridge::Impl::offerTrajectory(int slot, int publishers, const Stamp& header,
                                        Read&& read) {
  std::string problem;
  InvalidReason reason = InvalidReason::kBadTrajectory;
  const bool unstamped = header.sec == 0 && header.nanosec == 0;
  if (tick_clock.calibrated() && stamp_epoch_set) {
    const double now = record.t;  // the newest tick seen: the robot's clock now
    const std::optional<double> stamp =
        unstamped ? std::nullopt
                  : std::optional<double>(
                        1e-9 * static_cast<double>(stampNanoseconds(header) - stamp_epoch_ns));
    reason = read(stamp, now, problem);
  } else if (unstamped) {
    reason = read(std::nullopt, -1.0, problem);
  } else {
    problem = "header.stamp: the robot's clock is not known yet (no loop tick seen)";
  }
  if (admit(slot, publishers, reason, problem)) publisher.publishTrajectory(chunk);
}

void RobotBridge::Impl::answer(const char* request, const nlohmann::json& id,
                               const std::string& problem, bool malformed) {
  ParameterRequestStatistics& s = statistics.parameter_requests;
  if (problem.empty()) {
    ++s.applied;
  } else {
    ++(malformed ? s.malformed : s.refused);
    const std::string reason =
        fmt::format("dds: {}: {} refused: {}; the running parameters are kept",
                    participant.topic(request), request, problem);
    if (s.refusals.size() < ParameterRequestStatistics::kMaxRefusalsKept)
      s.refusals.push_back(reason);
    if (config.report_to_stderr) fmt::print(stderr, "crisp run: {}\n", reason);
  }
  if (!parameter_result) return;
  const nlohmann::json result = {
      {"id", id},
      {"request", request},
      {"accepted", problem.empty()},
      {"reason", problem},
      {"running",
       config.parameter_requests.running ? config.parameter_requests.running() : std::string()}};
  write(*parameter_result, result.dump());
}

namespace {

// A request's JSON text (an object), or nullopt if the text is not a JSON object.
std::optional<nlohmann::json> requestObject(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') return std::nullopt;
  nlohmann::json parsed = nlohmann::json::parse(text, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object()) return nlohmann::json();  // null: malformed
  return parsed;
}

// A request's optional string member; throws std::runtime_error naming it.
std::string member(const nlohmann::json& object, const char* key) {
  if (!object.contains(key)) return {};
  if (!object[key].is_string())
    throw std::runtime_error(fmt::format("\"{}\" must be a string", key));
  return object[key].get<std::string>();
}

void onlyKeys(const nlohmann::json& object, std::initializer_list<const char*> known) {
  for (const auto& [key, value] : object.items()) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) throw std::runtime_error(fmt::format("unknown key \"{}\" (known: {})", key, list));
  }
}

}  // namespace

void RobotBridge::Impl::takeParameterRequests() {
  const loop::ParameterRequests& r = config.parameter_requests;
  // Each request: parse (a malformed one is answered and counted), then hand it on.
  const auto handle = [&](const char* request, const std::string& text, auto&& parse) {
    ++statistics.parameter_requests.received;
    nlohmann::json id;
    std::function<std::string()> call;
    try {
      call = parse(text, id);
    } catch (const std::exception& e) {
      answer(request, id, e.what(), true);
      return;
    }
    std::string problem;
    try {
      problem = call();
    } catch (const std::exception& e) {  // the owner's functions return reasons; to be sure
      problem = e.what();
    }
    answer(request, id, problem, false);
  };
  if (load_parameters)
    load_parameters->takeEach([&](const StringMsg& message) {
      handle("load_parameters", toValue(message),
             [&](const std::string& text, nlohmann::json& id) -> std::function<std::string()> {
               std::string path = text, controller, prefix;
               if (const std::optional<nlohmann::json> object = requestObject(text)) {
                 if (!object->is_object())
                   throw std::runtime_error(
                       "not a JSON object; send a file's path or {\"path\": ..., \"controller\": "
                       "..., \"joint_prefix\": ..., \"id\": ...}");
                 if (object->contains("id")) id = (*object)["id"];
                 onlyKeys(*object, {"path", "controller", "joint_prefix", "id"});
                 path = member(*object, "path");
                 controller = member(*object, "controller");
                 prefix = member(*object, "joint_prefix");
               }
               if (path.empty())
                 throw std::runtime_error("no path: send the parameter file's path");
               return
                   [&r, path, controller, prefix] { return r.load_file(path, controller, prefix); };
             });
    });
  if (switch_preset)
    switch_preset->takeEach([&](const StringMsg& message) {
      handle("switch_preset", toValue(message),
             [&](const std::string& text, nlohmann::json& id) -> std::function<std::string()> {
               std::string name = text;
               if (const std::optional<nlohmann::json> object = requestObject(text)) {
                 if (!object->is_object())
                   throw std::runtime_error(
                       "not a JSON object; send a preset's name or {\"name\": ..., \"id\": ...}");
                 if (object->contains("id")) id = (*object)["id"];
                 onlyKeys(*object, {"name", "id"});
                 name = member(*object, "name");
               }
               if (name.empty())
                 throw std::runtime_error("no name: send one of the robot's presets");
               return [&r, name] { return r.switch_preset(name); };
             });
    });
  if (set_parameters)
    set_parameters->takeEach([&](const StringMsg& message) {
      handle("set_parameters", toValue(message),
             [&](const std::string& text, nlohmann::json& id) -> std::function<std::string()> {
               const std::optional<nlohmann::json> object = requestObject(text);
               if (!object || !object->is_object())
                 throw std::runtime_error(
                     "not a JSON object; send {\"key\": value, ...} or {\"parameters\": {...}, "
                     "\"id\": ...}");
               const nlohmann::json* parameters = &*object;
               if (object->contains("parameters")) {
                 if (object->contains("id")) id = (*object)["id"];
                 onlyKeys(*object, {"parameters", "id"});
                 parameters = &(*object)["parameters"];
                 if (!parameters->is_object())
                   throw std::runtime_error("\"parameters\" must be an object of preset keys");
               }
               loop::ParameterRequests::Changes changes;
               for (const auto& [key, value] : parameters->items())
                 changes.emplace_back(key, value.dump());
               if (changes.empty()) throw std::runtime_error("no parameters given");
               return [&r, changes = std::move(changes)] { return r.set(changes); };
             });
    });
}

void RobotBridge::Impl::checkIncompatibleQos() {
  const auto check = [&](const auto& reader, int topic) {
    if (!reader) return;
    dds_qos_policy_id_t policy = DDS_INVALID_QOS_POLICY_ID;
    const int count = reader->incompatiblePublishers(&policy);
    TargetTopicStatistics& s = statistics.targets[statistics_index[topic]];
    if (count <= s.incompatible_qos_publishers) return;
    s.incompatible_qos_publishers = count;
    s.incompatible_qos_policy = policyName(policy);
    if (config.report_to_stderr)
      fmt::print(stderr,
                 "crisp run: warning: dds: {}: a publisher's QoS cannot match the robot's reader "
                 "({}; the target readers are reliable, volatile, keep-last 1, as the original "
                 "controllers'): its targets never arrive ({} such publisher(s) so far)\n",
                 s.topic, s.incompatible_qos_policy, count);
  };
  check(target_pose, 0);
  check(target_joint, 1);
  check(target_wrench, 2);
  check(target_stiffness, 3);
  check(target_gripper, static_cast<int>(loop::TargetKind::kGripper));
  check(target_joint_trajectory, static_cast<int>(loop::TargetKind::kTrajectory));
  check(target_pose_path, kPathSlot);
}

void RobotBridge::Impl::observeState() {
  const std::uint64_t count = loop.latestState(record);
  const std::int64_t now = monotonicNs();
  if (count == 0 || count == records_seen) return;
  records_seen = count;
  tick_clock.observe(record.tick, record.wakeup_latency_us, record.compute_us, now);
  if (!stamp_epoch_set) {
    period_ns = static_cast<std::int64_t>(loop.period() * 1e9);
    stamp_epoch_ns = tick_clock.wakeTime(0, 0.0) + realtimeOffsetNs();
    stamp_epoch_set = true;
    shared_epoch_ns.store(stamp_epoch_ns, std::memory_order_relaxed);
    shared_epoch_set.store(true, std::memory_order_release);
  }
  if (probe.pending && record.tick >= probe.first_possible_tick) {
    if (!sameTarget(record, probe.pose)) {
      probe.last_mismatch_tick = record.tick;
      probe.seen_mismatch = true;
    } else {
      // Seen the tick before it without the target: this is the first tick that used it.
      // Otherwise the first possible one, at its deadline (a lower bound).
      const bool exact = record.tick == probe.first_possible_tick ||
                         (probe.seen_mismatch && probe.last_mismatch_tick + 1 == record.tick);
      const std::uint64_t first = exact
                                      ? record.tick
                                      : std::max(probe.first_possible_tick,
                                                 probe.seen_mismatch ? probe.last_mismatch_tick + 1
                                                                     : probe.first_possible_tick);
      const std::int64_t woke =
          tick_clock.wakeTime(first, exact ? record.wakeup_latency_us : 0.0) + realtimeOffsetNs();
      statistics.to_tick_latency.record(std::max<std::int64_t>(0, woke - probe.stamp_ns));
      probe.pending = false;
    }
  }
  observed_tick = record.tick;
}

void RobotBridge::Impl::countPublication(int state_index, bool ok, bool matched) {
  StateTopicStatistics& s = statistics.states[state_index];
  if (!ok) {
    ++s.write_failures;
    return;
  }
  ++s.published;
  if (matched) ++s.published_while_matched;
}

Stamp RobotBridge::Impl::tickStamp(const loop::TickRecord& r) const noexcept {
  if (!stamp_epoch_set) return stampNow();
  return stampFromNanoseconds(stamp_epoch_ns + static_cast<std::int64_t>(r.tick) * period_ns);
}

void RobotBridge::Impl::publishPoseGroup(const loop::TickRecord& r) {
  const int n = r.dof;
  const Stamp stamp = tickStamp(r);
  PoseValue pose{stamp,
                 model.base_frame,
                 {r.ee_position[0], r.ee_position[1], r.ee_position[2]},
                 {r.ee_quaternion[0], r.ee_quaternion[1], r.ee_quaternion[2], r.ee_quaternion[3]}};
  countPublication(0, write(current_pose, pose), current_pose.matchedReaders() > 0);

  const VectorX q = Eigen::Map<const Eigen::VectorXd>(r.q, n);
  const VectorX qd = Eigen::Map<const Eigen::VectorXd>(r.qd, n);
  const Matrix6X& jacobian =
      frameJacobian(model, data, q, model.end_effector, ReferenceFrame::kLocalWorldAligned);
  const Vector6 twist = jacobian * qd;
  TwistValue twist_value{
      stamp, model.base_frame, {twist[0], twist[1], twist[2]}, {twist[3], twist[4], twist[5]}};
  countPublication(1, write(current_twist, twist_value), current_twist.matchedReaders() > 0);

  // The wrench that explains the measured torque beyond the commanded one: damped least
  // squares of J^T F = tau - tau_cmd (zero where the plant measures what was commanded).
  VectorX tau_ext(n);
  for (int i = 0; i < n; ++i) tau_ext[i] = r.tau[i] - r.tau_cmd[i];
  const Eigen::Matrix<double, 6, 6> jjt =
      jacobian * jacobian.transpose() + 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
  const Vector6 wrench = jjt.ldlt().solve(jacobian * tau_ext);
  WrenchValue wrench_value{stamp,
                           model.base_frame,
                           {wrench[0], wrench[1], wrench[2]},
                           {wrench[3], wrench[4], wrench[5]}};
  countPublication(2, write(external_wrench, wrench_value), external_wrench.matchedReaders() > 0);
}

void RobotBridge::Impl::publishJointStates(const loop::TickRecord& r) {
  joint_value.stamp = tickStamp(r);
  for (int i = 0; i < r.dof; ++i) {
    joint_value.position[i] = r.q[i];
    joint_value.velocity[i] = r.qd[i];
    joint_value.effort[i] = r.tau[i];
  }
  countPublication(3, write(joint_states, joint_value), joint_states.matchedReaders() > 0);
}

void RobotBridge::Impl::publishGripper(const loop::TickRecord& r) {
  if ((r.flags & loop::kLoopFlagGripper) == 0) return;  // not a gripper's record (yet)
  gripper_value.stamp = tickStamp(r);
  gripperJointState(r, gripper_value);
  countPublication(4, write(*gripper_states, gripper_value), gripper_states->matchedReaders() > 0);
  countPublication(
      5, write(*gripper_status, gripperStatusJson(r, *loop.gripper(), gripper_value.name)),
      gripper_status->matchedReaders() > 0);
}

void RobotBridge::Impl::publishDue(std::int64_t now) {
  const auto serve = [&](StateSchedule& s, auto&& publish, auto&& count_skipped) {
    if (!s.enabled() || now < s.wakeAt()) return;
    const bool fresh = records_seen > 0 && (!s.published_any || record.tick != s.last_tick);
    // Due but the loop has not ticked since the last message: wait a little for the tick
    // rather than repeat a state (up to half a period, then give the slot up).
    if (!fresh && records_seen > 0 && now < s.next_due_ns + s.period_ns / 2) {
      s.retry_ns = now + kStaleRetryNs;
      return;
    }
    if (fresh) {
      if (s.at_loop_rate && s.published_any && record.tick > s.last_tick + 1)
        count_skipped(record.tick - s.last_tick - 1);
      publish(record);
      s.last_tick = record.tick;
      s.published_any = true;
    }
    s.retry_ns = 0;
    s.next_due_ns += s.period_ns;
    if (s.next_due_ns <= now) s.next_due_ns = now + s.period_ns;  // behind: no burst
  };
  serve(
      pose_schedule, [&](const loop::TickRecord& r) { publishPoseGroup(r); },
      [&](std::uint64_t gap) {
        for (int i = 0; i < 3; ++i) statistics.states[i].ticks_skipped += gap;
      });
  serve(
      joint_schedule, [&](const loop::TickRecord& r) { publishJointStates(r); },
      [&](std::uint64_t gap) { statistics.states[3].ticks_skipped += gap; });
  if (gripper_states)
    serve(
        gripper_schedule, [&](const loop::TickRecord& r) { publishGripper(r); },
        [&](std::uint64_t gap) {
          for (int i = 4; i < 6; ++i) statistics.states[i].ticks_skipped += gap;
        });
}

void RobotBridge::Impl::run() noexcept {
  const std::int64_t start = monotonicNs();
  // Half a loop period after the grid, so that each due time finds a fresh tick.
  pose_schedule.next_due_ns = start + pose_schedule.period_ns;
  joint_schedule.next_due_ns = start + joint_schedule.period_ns;
  gripper_schedule.next_due_ns = start + gripper_schedule.period_ns;
  bool aligned = false;
  while (!stop_requested.load(std::memory_order_acquire)) {
    takeTargets();
    takeParameterRequests();
    observeState();
    if (!aligned && tick_clock.calibrated() && records_seen > 1) {
      // Put the due grid half a loop period after the loop's ticks.
      const std::int64_t loop_period = static_cast<std::int64_t>(loop.period() * 1e9);
      const std::int64_t phase = tick_clock.wakeTime(record.tick + 1, 0.0) + loop_period / 2;
      for (StateSchedule* s : {&pose_schedule, &joint_schedule, &gripper_schedule})
        if (s->enabled()) s->next_due_ns = phase;
      aligned = true;
    }
    const std::int64_t now = monotonicNs();
    if (now >= next_qos_check_ns) {
      checkIncompatibleQos();
      next_qos_check_ns = now + kQosCheckNs;
    }
    publishDue(now);
    std::int64_t wake_at = now + 100'000'000;
    for (const StateSchedule* s : {&pose_schedule, &joint_schedule, &gripper_schedule})
      if (s->enabled()) wake_at = std::min(wake_at, s->wakeAt());
    if (probe.pending) wake_at = std::min(wake_at, now + kProbePollNs);
    const std::int64_t timeout = std::max<std::int64_t>(0, wake_at - monotonicNs());
    if (timeout > 0) dds_waitset_wait(waitset, nullptr, 0, timeout);
  }
  if (probe.pending) ++statistics.latency_unmeasured;
  checkIncompatibleQos();  // a publisher that came late still makes the summary
}

RobotBridge::RobotBridge(loop::ControlLoop& loop, const BridgeConfig& config) {
  validateBridgeConfig(config);
  impl_ = std::make_unique<Impl>(loop, config);
}

RobotBridge::~RobotBridge() { stop(); }

void RobotBridge::start() {
  if (impl_->thread.joinable()) return;
  impl_->stop_requested.store(false);
  impl_->thread = std::thread([impl = impl_.get()] {
    pthread_setname_np(pthread_self(), "crisp-dds");
    impl->run();
  });
}

void RobotBridge::stop() {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->stop_requested.store(true, std::memory_order_release);
  dds_set_guardcondition(impl_->wake, true);
  impl_->thread.join();
}

const BridgeStatistics& RobotBridge::statistics() const noexcept { return impl_->statistics; }

const Participant& RobotBridge::participant() const noexcept { return impl_->participant; }

std::optional<Stamp> RobotBridge::tickStamp(std::uint64_t tick) const noexcept {
  if (!impl_->shared_epoch_set.load(std::memory_order_acquire)) return std::nullopt;
  const std::int64_t epoch = impl_->shared_epoch_ns.load(std::memory_order_relaxed);
  const auto period = static_cast<std::int64_t>(impl_->loop.period() * 1e9);  // as the bridge
  return stampFromNanoseconds(epoch + static_cast<std::int64_t>(tick) * period);
}

}  // namespace crisp::dds
