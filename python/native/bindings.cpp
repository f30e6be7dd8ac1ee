// crisp._crisp: the C++ behind the Python package crisp. Thin on purpose: the client of
// `crisp run --dds` (with a thread that repeats the newest targets, as the original
// crisp_py's timers do, so that the loop's watchdog keeps them), the in-process simulated
// robot, and the robots' descriptions. Checks of shapes and values, and the Python API
// itself, live in the pure-Python package.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>

#include "crisp/dds/robot_client.hpp"
#include "sim_camera_feed.hpp"
#include "sim_robot.hpp"
#include "wire_camera_feed.hpp"

namespace py = pybind11;

namespace crisp::python {
namespace {

using Array = py::array_t<double>;

template <std::size_t N>
Array toArray(const std::array<double, N>& values) {
  Array result(N);
  std::copy(values.begin(), values.end(), result.mutable_data());
  return result;
}

Array toArray(const std::vector<double>& values) {
  Array result(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), result.mutable_data());
  return result;
}

double stampSeconds(const dds::Stamp& stamp) {
  return static_cast<double>(dds::stampNanoseconds(stamp)) * 1e-9;
}

dds::Stamp stampFromSeconds(double seconds) {
  return dds::stampFromNanoseconds(static_cast<std::int64_t>(std::llround(seconds * 1e9)));
}

// A chunk's header stamp: a state's stamp sent back (CLOCK_REALTIME seconds), or none (zero:
// the points count from the chunk's arrival at the robot).
dds::Stamp headerStamp(const std::optional<double>& stamp_s) {
  return stamp_s ? stampFromSeconds(*stamp_s) : dds::Stamp{};
}

// The DDS client and its repeater. Every target set is published at once and then again at
// repeat_rate_hz (refreshing its stamp) until cleared: the robot's watchdog holds the
// measured pose when a target goes silent for longer than its timeout (0.5 s by default).
class Client {
 public:
  Client(const dds::DdsConfig& config, const dds::ClientOptions& options, double repeat_rate_hz)
      : config_(config), client_(config, options), repeat_rate_hz_(repeat_rate_hz) {
    if (repeat_rate_hz_ > 0.0) repeater_ = std::thread([this] { repeat(); });
  }
  ~Client() { close(); }

  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (repeater_.joinable()) repeater_.join();
  }

  bool setPose(const dds::PoseValue& pose) {
    remember(pose_, pose);
    return client_.setTargetPose(pose);
  }
  bool setJoint(const dds::JointStateValue& joints) {
    remember(joints_, joints);
    return client_.setTargetJoint(joints);
  }
  bool setWrench(const dds::WrenchValue& wrench) {
    remember(wrench_, wrench);
    return client_.setTargetWrench(wrench);
  }
  // 6 values (the diagonal) or 36 (a row-major 6x6 matrix); the package checks them.
  bool setStiffness(const std::vector<double>& stiffness) {
    if (stiffness.size() != 6 && stiffness.size() != 36)
      throw std::invalid_argument("stiffness: 6 or 36 values, got " +
                                  std::to_string(stiffness.size()));
    remember(stiffness_, stiffness);
    return client_.sendStiffnessArray({stiffness});
  }
  // The gripper's command as the wire has it (crisp-topics(1)): [finger position m], or with
  // the finger speed (m/s) and the force (N); the package converts and checks.
  bool setGripper(const std::vector<double>& data) {
    if (data.empty() || data.size() > 3)
      throw std::invalid_argument("gripper command: 1 to 3 values, got " +
                                  std::to_string(data.size()));
    remember(gripper_, data);
    return client_.setGripper({data});
  }
  // A chunk replaces the repeated single target of its space: repeating that one would stop
  // the chunk in the loop (a single target takes over from a trajectory).
  bool setPosePath(const dds::PathValue& path) {
    forget(pose_);
    return client_.setPosePath(path);
  }
  bool setJointTrajectory(const dds::JointTrajectoryValue& trajectory) {
    forget(joints_);
    return client_.setJointTrajectory(trajectory);
  }
  void clearTargets() {
    std::lock_guard<std::mutex> lock(mutex_);
    pose_.reset();
    joints_.reset();
    wrench_.reset();
    stiffness_.reset();
    gripper_.reset();
  }
  void clearGripper() {
    std::lock_guard<std::mutex> lock(mutex_);
    gripper_.reset();
  }

  dds::RobotClient& client() { return client_; }
  const dds::DdsConfig& config() const { return config_; }
  double repeatRate() const { return repeat_rate_hz_; }

 private:
  template <class Slot>
  void forget(Slot& slot) {
    std::lock_guard<std::mutex> lock(mutex_);
    slot.reset();
  }

  template <class Slot, class Value>
  void remember(Slot& slot, const Value& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    slot = value;
  }

  void repeat() {
    const auto period = std::chrono::duration<double>(1.0 / repeat_rate_hz_);
    auto next = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      if (wake_.wait_until(lock, next, [this] { return stop_; })) break;
      // Copies, so that publishing runs without the lock the setters take.
      std::optional<dds::PoseValue> pose = pose_;
      std::optional<dds::JointStateValue> joints = joints_;
      std::optional<dds::WrenchValue> wrench = wrench_;
      std::optional<std::vector<double>> stiffness = stiffness_;
      std::optional<std::vector<double>> gripper = gripper_;
      lock.unlock();
      // The slots hold zero stamps: each publication is stamped now.
      if (pose) client_.setTargetPose(*pose);
      if (joints) client_.setTargetJoint(*joints);
      if (wrench) client_.setTargetWrench(*wrench);
      if (stiffness) client_.sendStiffnessArray({*stiffness});
      if (gripper) client_.setGripper({*gripper});
      lock.lock();
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // late (a loaded machine): no burst to catch up
    }
  }

  dds::DdsConfig config_;
  dds::RobotClient client_;
  double repeat_rate_hz_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::optional<dds::PoseValue> pose_;
  std::optional<dds::JointStateValue> joints_;
  std::optional<dds::WrenchValue> wrench_;
  std::optional<std::vector<double>> stiffness_;
  std::optional<std::vector<double>> gripper_;
  std::thread repeater_;
};

py::object resultObject(const std::optional<dds::ParameterResult>& result) {
  if (!result) return py::none();
  py::dict d;
  d["request"] = result->request;
  d["accepted"] = result->accepted;
  d["reason"] = result->reason;
  d["running"] = result->running;
  return d;
}

py::dict infoDict(const RobotInfo& info) {
  py::dict d;
  d["name"] = info.name;
  d["joints"] = info.joints;
  d["home"] = toArray(info.home);
  d["lower"] = toArray(info.lower);
  d["upper"] = toArray(info.upper);
  d["base_frame"] = info.base_frame;
  d["end_effector_frame"] = info.end_effector_frame;
  d["presets"] = info.presets;
  if (info.gripper) {
    const GripperInfo& g = *info.gripper;
    py::dict gripper;
    gripper["joints"] = g.joints;
    gripper["opening_range"] = py::make_tuple(g.opening_min, g.opening_max);
    gripper["max_speed"] = g.max_speed;
    gripper["default_speed"] = g.default_speed;
    gripper["force_continuous"] = g.force_continuous;
    gripper["force_peak"] = g.force_peak;
    gripper["source"] = g.source;
    d["gripper"] = gripper;
  } else {
    d["gripper"] = py::none();
  }
  return d;
}

}  // namespace
}  // namespace crisp::python

PYBIND11_MODULE(_crisp, m) {
  using namespace crisp;
  using namespace crisp::python;
  using Release = py::call_guard<py::gil_scoped_release>;
  m.doc() = "crisp's native part: the DDS client and the in-process simulated robot";

  py::class_<Client>(m, "Client")
      .def(py::init([](const std::string& ns, int domain, const std::string& interface,
                       double repeat_rate_hz, const std::map<std::string, std::string>& topics) {
             dds::DdsConfig config;
             config.ns = ns;
             config.domain = domain;
             config.interface = interface;
             dds::validateConfig(config);  // std::invalid_argument: ValueError
             // The robot preset's topics.* names (keys as there: target_pose, ...).
             dds::ClientOptions options;
             for (const auto& [kind, name] : topics) {
               std::string* field = kind == "target_pose"        ? &options.topics.pose
                                    : kind == "target_joint"     ? &options.topics.joint
                                    : kind == "target_wrench"    ? &options.topics.wrench
                                    : kind == "target_stiffness" ? &options.topics.stiffness
                                                                 : nullptr;
               if (field == nullptr) {
                 throw std::invalid_argument("topics: unknown target '" + kind +
                                             "' (known: target_pose, target_joint, "
                                             "target_wrench, target_stiffness)");
               }
               if (name.empty() || name.find_first_of(" \t#*?") != std::string::npos) {
                 throw std::invalid_argument("topics['" + kind + "'] = '" + name +
                                             "': expected a topic name");
               }
               *field = name;
             }
             py::gil_scoped_release release;
             return std::make_unique<Client>(config, options, repeat_rate_hz);
           }),
           py::arg("namespace"), py::arg("domain"), py::arg("interface"), py::arg("repeat_rate_hz"),
           py::arg("topics") = std::map<std::string, std::string>{})
      .def("close", &Client::close, Release())
      .def(
          "wait_for_robot",
          [](Client& c, double timeout_s) { return c.client().waitForRobot(timeout_s); },
          py::arg("timeout_s"), Release())
      .def(
          "set_pose",
          [](Client& c, const std::array<double, 3>& position,
             const std::array<double, 4>& quaternion, const std::string& frame_id) {
            dds::PoseValue pose;
            pose.position = position;
            pose.quaternion = quaternion;
            pose.frame_id = frame_id;
            return c.setPose(pose);
          },
          py::arg("position"), py::arg("quaternion"), py::arg("frame_id"), Release())
      .def(
          "set_joint",
          [](Client& c, const std::vector<double>& position, const std::vector<double>& velocity,
             const std::vector<std::string>& names) {
            dds::JointStateValue joints;
            joints.position = position;
            joints.velocity = velocity;
            joints.name = names;
            return c.setJoint(joints);
          },
          py::arg("position"), py::arg("velocity"), py::arg("names"), Release())
      .def(
          "set_wrench",
          [](Client& c, const std::array<double, 3>& force, const std::array<double, 3>& torque,
             const std::string& frame_id) {
            dds::WrenchValue wrench;
            wrench.force = force;
            wrench.torque = torque;
            wrench.frame_id = frame_id;
            return c.setWrench(wrench);
          },
          py::arg("force"), py::arg("torque"), py::arg("frame_id"), Release())
      .def("set_stiffness", &Client::setStiffness, py::arg("stiffness"), Release())
      .def("set_gripper", &Client::setGripper, py::arg("data"), Release())
      .def(
          "set_pose_path",
          // Each pose stamped at the header's stamp plus its time: nav_msgs/Path's way of
          // timing a chunk (trajectory_wire.hpp).
          [](Client& c, const std::vector<std::array<double, 3>>& positions,
             const std::vector<std::array<double, 4>>& quaternions,
             const std::vector<double>& times_s, std::optional<double> stamp_s,
             const std::string& frame_id) {
            if (positions.size() != quaternions.size() || positions.size() != times_s.size())
              throw std::invalid_argument(
                  "set_pose_path: positions, quaternions and times differ "
                  "in length");
            dds::PathValue path;
            path.stamp = headerStamp(stamp_s);
            path.frame_id = frame_id;
            const std::int64_t header_ns = dds::stampNanoseconds(path.stamp);
            for (std::size_t i = 0; i < positions.size(); ++i) {
              dds::PoseValue pose;
              pose.stamp = dds::stampFromNanoseconds(
                  header_ns + static_cast<std::int64_t>(std::llround(times_s[i] * 1e9)));
              pose.frame_id = frame_id;
              pose.position = positions[i];
              pose.quaternion = quaternions[i];
              path.poses.push_back(pose);
            }
            return c.setPosePath(path);
          },
          py::arg("positions"), py::arg("quaternions"), py::arg("times_s"), py::arg("stamp_s"),
          py::arg("frame_id"), Release())
      .def(
          "set_joint_trajectory",
          [](Client& c, const std::vector<std::vector<double>>& positions,
             const std::vector<std::vector<double>>& velocities, const std::vector<double>& times_s,
             std::optional<double> stamp_s, const std::vector<std::string>& names) {
            if (positions.size() != times_s.size() ||
                (!velocities.empty() && velocities.size() != positions.size()))
              throw std::invalid_argument(
                  "set_joint_trajectory: positions, velocities and times "
                  "differ in length");
            dds::JointTrajectoryValue trajectory;
            trajectory.stamp = headerStamp(stamp_s);
            trajectory.joint_names = names;
            for (std::size_t i = 0; i < positions.size(); ++i) {
              dds::JointTrajectoryPointValue point;
              point.positions = positions[i];
              if (!velocities.empty()) point.velocities = velocities[i];
              point.time_from_start_s = times_s[i];
              trajectory.points.push_back(point);
            }
            return c.setJointTrajectory(trajectory);
          },
          py::arg("positions"), py::arg("velocities"), py::arg("times_s"), py::arg("stamp_s"),
          py::arg("names"), Release())
      .def("trajectory_readers",
           [](Client& c) {
             return py::make_tuple(c.client().posePathReaders(),
                                   c.client().jointTrajectoryReaders());
           })
      .def("clear_targets", &Client::clearTargets, Release())
      .def("clear_gripper", &Client::clearGripper, Release())
      .def(
          "load_parameters",
          [](Client& c, const std::string& path, const std::string& controller,
             const std::string& joint_prefix, double timeout_s) {
            std::optional<dds::ParameterResult> result;
            {
              py::gil_scoped_release release;
              result = c.client().loadParameters(path, controller, joint_prefix, timeout_s);
            }
            return resultObject(result);
          },
          py::arg("path"), py::arg("controller"), py::arg("joint_prefix"), py::arg("timeout_s"))
      .def(
          "switch_preset",
          [](Client& c, const std::string& name, double timeout_s) {
            std::optional<dds::ParameterResult> result;
            {
              py::gil_scoped_release release;
              result = c.client().switchPreset(name, timeout_s);
            }
            return resultObject(result);
          },
          py::arg("name"), py::arg("timeout_s"))
      .def(
          "set_parameters",
          [](Client& c, const std::vector<std::pair<std::string, std::string>>& values,
             double timeout_s) {
            std::optional<dds::ParameterResult> result;
            {
              py::gil_scoped_release release;
              result = c.client().setParameters(values, timeout_s);
            }
            return resultObject(result);
          },
          py::arg("values"), py::arg("timeout_s"))
      .def("current_pose",
           [](Client& c) -> py::object {
             std::optional<dds::PoseValue> pose;
             {
               py::gil_scoped_release release;
               pose = c.client().currentPose();
             }
             if (!pose) return py::none();
             return py::make_tuple(toArray(pose->position), toArray(pose->quaternion),
                                   stampSeconds(pose->stamp), pose->frame_id);
           })
      .def("current_twist",
           [](Client& c) -> py::object {
             std::optional<dds::TwistValue> twist;
             {
               py::gil_scoped_release release;
               twist = c.client().currentTwist();
             }
             if (!twist) return py::none();
             return py::make_tuple(toArray(twist->linear), toArray(twist->angular),
                                   stampSeconds(twist->stamp));
           })
      .def("external_wrench",
           [](Client& c) -> py::object {
             std::optional<dds::WrenchValue> wrench;
             {
               py::gil_scoped_release release;
               wrench = c.client().externalWrench();
             }
             if (!wrench) return py::none();
             return py::make_tuple(toArray(wrench->force), toArray(wrench->torque),
                                   stampSeconds(wrench->stamp));
           })
      .def("joint_states",
           [](Client& c) -> py::object {
             std::optional<dds::JointStateValue> joints;
             {
               py::gil_scoped_release release;
               joints = c.client().jointStates();
             }
             if (!joints) return py::none();
             return py::make_tuple(joints->name, toArray(joints->position),
                                   toArray(joints->velocity), toArray(joints->effort),
                                   stampSeconds(joints->stamp));
           })
      .def("gripper_state",
           [](Client& c) -> py::object {
             std::optional<dds::GripperStateValue> state;
             {
               py::gil_scoped_release release;
               state = c.client().gripperState();
             }
             if (!state) return py::none();
             const dds::JointStateValue& j = state->joints;
             return py::make_tuple(j.name, toArray(j.position), toArray(j.velocity),
                                   toArray(j.effort), stampSeconds(j.stamp), state->status,
                                   state->age_s);
           })
      .def(
          "gripper_state_writers", [](Client& c) { return c.client().gripperStateWriters(); },
          Release())
      .def(
          "gripper_command_readers", [](Client& c) { return c.client().gripperCommandReaders(); },
          Release())
      .def("counts",
           [](Client& c) {
             dds::ClientCounts counts;
             {
               py::gil_scoped_release release;
               counts = c.client().counts();
             }
             py::dict d;
             d["current_pose"] = counts.current_pose;
             d["current_twist"] = counts.current_twist;
             d["external_wrench"] = counts.external_wrench;
             d["joint_states"] = counts.joint_states;
             d["gripper_joint_states"] = counts.gripper_joint_states;
             d["gripper_status"] = counts.gripper_status;
             return d;
           })
      .def(
          "target_pose_readers", [](Client& c) { return c.client().targetPoseReaders(); },
          Release())
      .def(
          "joint_states_writers", [](Client& c) { return c.client().jointStatesWriters(); },
          Release())
      .def_property_readonly("namespace", [](const Client& c) { return c.config().ns; })
      .def_property_readonly("domain", [](const Client& c) { return c.config().domain; })
      .def_property_readonly("repeat_rate_hz", &Client::repeatRate);

  py::class_<SimRobot>(m, "SimRobot")
      .def(py::init([](const std::string& robot, const std::string& preset, const std::string& ns,
                       int domain, double rate_hz, double pose_rate_hz, double joint_rate_hz,
                       const std::string& scene, double payload, bool plant_friction,
                       const std::string& data_dir, bool report_to_stderr,
                       const std::vector<std::string>& cameras) {
             SimRobotOptions o;
             o.cameras = cameras;
             o.robot = robot;
             o.preset = preset;
             o.ns = ns;
             o.domain = domain;
             o.rate_hz = rate_hz;
             o.pose_rate_hz = pose_rate_hz;
             o.joint_rate_hz = joint_rate_hz;
             o.scene = scene;
             o.payload = payload;
             o.plant_friction = plant_friction;
             o.data_dir = data_dir;
             o.report_to_stderr = report_to_stderr;
             py::gil_scoped_release release;
             return std::make_unique<SimRobot>(o);
           }),
           py::arg("robot"), py::arg("preset"), py::arg("namespace"), py::arg("domain"),
           py::arg("rate_hz"), py::arg("pose_rate_hz"), py::arg("joint_rate_hz"), py::arg("scene"),
           py::arg("payload"), py::arg("plant_friction"), py::arg("data_dir"),
           py::arg("report_to_stderr"), py::arg("cameras") = std::vector<std::string>{})
      .def("start", &SimRobot::start, Release())
      .def("stop", &SimRobot::stop, Release())
      .def_property_readonly("running", &SimRobot::running)
      .def_property_readonly("faulted", &SimRobot::faulted)
      .def_property_readonly("time", &SimRobot::time)
      .def("summary", &SimRobot::summary)
      .def_property_readonly("info", [](const SimRobot& s) { return infoDict(s.info()); })
      .def_property_readonly(
          "cameras",
          [](const SimRobot& s) {
            py::list cameras;
            if (SimCameraFeed* feed = s.cameraFeed())
              for (const session::CameraDescription& c : feed->cameras())
                cameras.append(py::dict(py::arg("name") = c.name, py::arg("width") = c.width,
                                        py::arg("height") = c.height, py::arg("fps") = c.fps));
            return cameras;
          })
      .def(
          "camera_frame",
          [](const SimRobot& s, std::size_t camera) -> py::object {
            SimCameraFeed* feed = s.cameraFeed();
            if (feed == nullptr || camera >= feed->cameras().size())
              throw py::index_error("no camera " + std::to_string(camera));
            CameraFrame frame;
            {
              py::gil_scoped_release release;
              if (!feed->latest(camera, frame)) return py::none();
            }
            const session::CameraDescription& c = feed->cameras()[camera];
            py::array_t<std::uint8_t> image({c.height, c.width, 3});
            std::memcpy(image.mutable_data(), frame.rgb.data(), frame.rgb.size());
            return py::make_tuple(image, frame.stamp, frame.frame);
          },
          py::arg("camera"),
          "(image (H, W, 3) uint8, loop time of the state shown, frame count), or None before "
          "the loop's first tick; renders when the newest frame is 1/fps old");

  py::class_<WireCameraFeed>(m, "WireCameras")
      .def(py::init([](const std::string& ns, int domain, const std::string& interface,
                       const std::vector<std::tuple<std::string, std::string, int, int>>& specs) {
             dds::DdsConfig config;
             config.ns = ns;
             config.domain = domain;
             config.interface = interface;
             dds::validateConfig(config);  // std::invalid_argument: ValueError
             std::vector<WireCameraSpec> cameras;
             for (const auto& [name, topic, width, height] : specs)
               cameras.push_back({name, topic, width, height});
             py::gil_scoped_release release;
             return std::make_unique<WireCameraFeed>(config, cameras);
           }),
           py::arg("namespace"), py::arg("domain"), py::arg("interface"), py::arg("cameras"),
           "Subscribes to each (name, topic, width, height) (0 x 0: the first frame's size) on "
           "TOPIC (sensor_msgs/Image) and TOPIC/compressed (sensor_msgs/CompressedImage)")
      .def("stop", &WireCameraFeed::stop, Release())
      .def(
          "frame",
          [](const WireCameraFeed& feed, std::size_t camera) -> py::object {
            if (camera >= feed.size()) throw py::index_error("no camera " + std::to_string(camera));
            WireFrame frame;
            {
              py::gil_scoped_release release;
              if (!feed.latest(camera, frame)) return py::none();
            }
            py::array_t<std::uint8_t> image({frame.height, frame.width, 3});
            std::memcpy(image.mutable_data(), frame.rgb.data(), frame.rgb.size());
            return py::make_tuple(image, frame.stamp, frame.frame);
          },
          py::arg("camera"),
          "(image (H, W, 3) uint8, header stamp (s, CLOCK_REALTIME), frames received), or None "
          "before the first frame")
      .def(
          "status",
          [](const WireCameraFeed& feed, std::size_t camera) {
            if (camera >= feed.size()) throw py::index_error("no camera " + std::to_string(camera));
            const WireCameraStatus s = feed.status(camera);
            py::dict d;
            d["topic"] = s.topic;
            d["compressed_topic"] = s.compressed_topic;
            d["width"] = s.width;
            d["height"] = s.height;
            d["fps"] = s.fps;
            d["received"] = s.received;
            d["invalid"] = s.invalid;
            d["invalid_reason"] = s.invalid_reason;
            return d;
          },
          py::arg("camera"));

  m.def(
      "robot_info",
      [](const std::string& robot, const std::string& data_dir) {
        RobotInfo info;
        {
          py::gil_scoped_release release;
          info = robotInfo(robot, data_dir);
        }
        return infoDict(info);
      },
      py::arg("robot"), py::arg("data_dir") = "");
}
