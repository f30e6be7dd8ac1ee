#include "crisp/loop/target_stream.hpp"

#include <poll.h>
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/control/controller.hpp"
#include "crisp/loop/gripper_target.hpp"
#include "crisp/loop/hard_limits.hpp"

namespace crisp::loop {
namespace {

using nlohmann::json;

// Targets nest two levels ({"parameters": {"task": {...}}}); nlohmann's dump() and
// yaml-cpp recurse per level, so a hostile line nested 100000 deep overflowed the stack.
constexpr int kMaxJsonDepth = 16;
// A line is one JSON object: a stream that never sends a newline must not grow the buffer
// without bound.
constexpr std::size_t kMaxLineBytes = 1 << 20;

// A JSON array of exactly n finite numbers; throws std::runtime_error naming the key.
std::vector<double> numbers(const json& value, const std::string& key, std::size_t n) {
  if (!value.is_array() || value.size() != n)
    throw std::runtime_error("\"" + key + "\" must be an array of " + std::to_string(n) +
                             " numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!value[i].is_number())
      throw std::runtime_error("\"" + key + "\"[" + std::to_string(i) + "] is not a number");
    const double v = value[i].get<double>();
    if (!std::isfinite(v))
      throw std::runtime_error("\"" + key + "\"[" + std::to_string(i) + "] is not finite");
    out.push_back(v);
  }
  return out;
}

// "stiffness": 6 values (the diagonal) or 36 (a row-major 6x6 matrix), as the original's
// target_stiffness; throws std::runtime_error saying what is expected.
Matrix6 stiffnessTarget(const json& value) {
  if (!value.is_array() || (value.size() != 6 && value.size() != 36))
    throw std::runtime_error(
        "\"stiffness\" must be an array of 6 numbers (the diagonal: x y z rx ry rz) or 36 (a "
        "row-major 6x6 matrix)" +
        (value.is_array() ? ", got " + std::to_string(value.size()) : std::string()));
  const std::vector<double> v = numbers(value, "stiffness", value.size());
  Matrix6 stiffness;
  control::stiffnessFromValues(v.data(), static_cast<int>(v.size()), stiffness);
  for (int i = 0; i < 6; ++i)
    if (stiffness(i, i) < 0.0)
      throw std::runtime_error("\"stiffness\": diagonal entry " + std::to_string(i) + " is " +
                               std::to_string(stiffness(i, i)) + "; the diagonal must be >= 0");
  if (!control::stiffnessTargetAccepted(stiffness))
    throw std::runtime_error(
        "\"stiffness\": the 6x6 matrix is not symmetric (entry (i, j) must equal (j, i) within "
        "1e-6)");
  return stiffness;
}

ParameterRequests setOnly(TargetStream::ParameterSetter set) {
  ParameterRequests requests;
  requests.set = std::move(set);
  return requests;
}

// "gripper": the normalized value (0 closed, 1 open), or {"value": v} / {"opening": metres}
// with optional "speed" (m/s) and "force" (N); checked against the robot's gripper.
control::GripperCommand gripperTarget(const json& value,
                                      const std::optional<control::GripperParameters>& gripper) {
  if (!gripper)
    throw std::runtime_error(
        "\"gripper\": this robot has no gripper (a robot preset declares one under gripper:)");
  control::GripperCommand command;
  const auto number = [](const json& v, const char* what) {
    if (!v.is_number())
      throw std::runtime_error(std::string("\"gripper\": ") + what + " must be a number");
    return v.get<double>();
  };
  const auto fromValue = [&](double v) {
    if (const std::string problem = gripperValueProblem(v); !problem.empty())
      throw std::runtime_error("\"gripper\": " + problem);
    return control::openingFromValue(*gripper, v);
  };
  if (value.is_number()) {
    command.opening = fromValue(value.get<double>());
  } else if (value.is_object()) {
    for (const auto& [key, item] : value.items())
      if (key != "value" && key != "opening" && key != "speed" && key != "force")
        throw std::runtime_error("\"gripper\": unknown key \"" + key +
                                 "\" (known: value, opening, speed, force)");
    if (value.contains("value") == value.contains("opening"))
      throw std::runtime_error(
          "\"gripper\": give \"value\" (0 closed, 1 open) or \"opening\" (m), one of them");
    command.opening = value.contains("value") ? fromValue(number(value["value"], "value"))
                                              : number(value["opening"], "opening");
    if (value.contains("speed")) command.speed = number(value["speed"], "speed");
    if (value.contains("force")) command.force = number(value["force"], "force");
  } else {
    throw std::runtime_error(
        "\"gripper\" must be a number (0 closed, 1 open) or an object {\"value\" or "
        "\"opening\", \"speed\", \"force\"}");
  }
  if (const std::string problem = gripperCommandProblem(command, *gripper); !problem.empty())
    throw std::runtime_error("\"gripper\": " + problem);
  return command;
}

// "trajectory": {"stamp", "dt", "points": [{"t", "pose" | "q", "twist" | "qd", "gripper"}]}
// into `out`; the shape is checked here (naming trajectory.points[i].key), the values by
// trajectoryProblem() against the robot and its clock (now, loop time).
void trajectoryTarget(const json& value, const Model& model,
                      const std::optional<control::GripperParameters>& gripper, double now,
                      TargetTrajectory& out) {
  const std::string where = "\"trajectory\"";
  if (!value.is_object())
    throw std::runtime_error(where + " must be an object {\"stamp\", \"dt\", \"points\"}");
  for (const auto& [key, item] : value.items())
    if (key != "stamp" && key != "dt" && key != "points")
      throw std::runtime_error(where + ": unknown key \"" + key + "\" (known: stamp, dt, points)");
  const auto number = [&](const json& v, const std::string& name) {
    if (!v.is_number()) throw std::runtime_error(where + ": " + name + " must be a number");
    return v.get<double>();
  };
  out.has_stamp = value.contains("stamp");
  out.stamp = out.has_stamp ? number(value["stamp"], "stamp") : 0.0;
  const bool has_dt = value.contains("dt");
  const double dt = has_dt ? number(value["dt"], "dt") : 0.0;
  if (has_dt && !(dt > 0.0 && std::isfinite(dt)))
    throw std::runtime_error(where + ": dt must be a time > 0 s, got " + std::to_string(dt));
  if (!value.contains("points") || !value["points"].is_array())
    throw std::runtime_error(where + ": points must be an array of points");
  const json& points = value["points"];
  if (points.size() > static_cast<std::size_t>(kMaxTrajectoryPoints))
    throw std::runtime_error(where + ": points: " + std::to_string(points.size()) +
                             " points, at most " + std::to_string(kMaxTrajectoryPoints) +
                             " fit a trajectory (send the rest in the next one)");
  const int n = model.dof();
  out.size = static_cast<int>(points.size());
  for (int i = 0; i < out.size; ++i) {
    const json& point = points[static_cast<std::size_t>(i)];
    const std::string name = "points[" + std::to_string(i) + "]";
    if (!point.is_object())
      throw std::runtime_error(where + ": " + name +
                               " must be an object {\"t\", \"pose\" or \"q\"}");
    for (const auto& [key, item] : point.items())
      if (key != "t" && key != "pose" && key != "q" && key != "twist" && key != "qd" &&
          key != "gripper")
        throw std::runtime_error(where + ": " + name + ": unknown key \"" + key +
                                 "\" (known: t, pose, q, twist, qd, gripper)");
    TrajectoryPoint& p = out.points[static_cast<std::size_t>(i)];
    if (point.contains("t") == has_dt)
      throw std::runtime_error(where + ": " + name +
                               (has_dt
                                    ? ": give \"t\" per point or \"dt\" for all, not both"
                                    : ": \"t\" (s after the stamp) is missing (or give \"dt\")"));
    p.t = has_dt ? i * dt : number(point["t"], name + ".t");
    const bool pose = point.contains("pose"), joint = point.contains("q");
    if (pose == joint)
      throw std::runtime_error(where + ": " + name + ": give \"pose\" or \"q\", one of them");
    const TrajectorySpace space = pose ? TrajectorySpace::kPose : TrajectorySpace::kJoint;
    if (i == 0) out.space = space;
    if (space != out.space)
      throw std::runtime_error(where + ": " + name + ": one kind per trajectory (points[0] has \"" +
                               (out.space == TrajectorySpace::kPose ? "pose" : "q") + "\")");
    p.has_velocity = false;
    if (pose) {
      const std::vector<double> v = numbers(point["pose"], name + ".pose", 7);
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (std::abs(q.norm() - 1.0) > 0.01)
        throw std::runtime_error(where + ": " + name + ".pose: quaternion norm " +
                                 std::to_string(q.norm()) + ", expected a unit quaternion");
      p.pose.translation = Vector3d(v[0], v[1], v[2]);
      p.pose.rotation = q.normalized().toRotationMatrix();
      if (point.contains("qd"))
        throw std::runtime_error(where + ": " + name +
                                 ": \"qd\" goes with \"q\"; a pose takes \"twist\"");
      if (point.contains("twist")) {
        p.twist = Eigen::Map<const Vector6>(numbers(point["twist"], name + ".twist", 6).data());
        p.has_velocity = true;
      }
    } else {
      p.q = Eigen::Map<const Eigen::VectorXd>(
          numbers(point["q"], name + ".q", static_cast<std::size_t>(n)).data(), n);
      if (point.contains("twist"))
        throw std::runtime_error(where + ": " + name +
                                 ": \"twist\" goes with \"pose\"; q takes \"qd\"");
      if (point.contains("qd")) {
        p.qd = Eigen::Map<const Eigen::VectorXd>(
            numbers(point["qd"], name + ".qd", static_cast<std::size_t>(n)).data(), n);
        p.has_velocity = true;
      }
    }
    p.has_gripper = point.contains("gripper");
    if (p.has_gripper) {
      if (!gripper)
        throw std::runtime_error(where + ": " + name +
                                 ".gripper: this robot has no gripper (a robot preset declares "
                                 "one under gripper:)");
      const double v = number(point["gripper"], name + ".gripper");
      if (const std::string problem = gripperValueProblem(v); !problem.empty())
        throw std::runtime_error(where + ": " + name + ".gripper: " + problem);
      p.gripper_opening = control::openingFromValue(*gripper, v);
    }
  }
  if (const std::string problem = trajectoryProblem(out, model, gripper ? &*gripper : nullptr, now);
      !problem.empty())
    throw std::runtime_error(where + ": " + problem);
}

}  // namespace

TargetStream::TargetStream(int fd, std::string source, ControlLoop& loop,
                           ParameterSetter set_parameter)
    : TargetStream(fd, std::move(source), loop, setOnly(std::move(set_parameter))) {}

TargetStream::TargetStream(int fd, std::string source, ControlLoop& loop,
                           ParameterRequests requests)
    : fd_(fd),
      source_(std::move(source)),
      loop_(loop),
      targets_(loop.claimTargets(source_, TargetKinds::all())),
      requests_(std::move(requests)),
      data_(loop.model()),
      trajectory_(std::make_unique<TargetTrajectory>()) {}

TargetStream::~TargetStream() { stop(); }

void TargetStream::start() {
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-targets");
    run();
  });
}

void TargetStream::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

std::string TargetStream::error() const {
  return failed_.load(std::memory_order_acquire) ? error_ : std::string();
}

std::string TargetStream::handleLine(const std::string& text, int line_number) {
  const Model& model = loop_.model();
  const int n = model.dof();
  try {
    json message;
    try {
      // nlohmann keeps the last of a key given twice: the first would be silently ignored.
      std::vector<std::vector<std::string>> keys;  // of each object open at this point
      message = json::parse(text, [&keys](int depth, json::parse_event_t event, json& parsed) {
        if (depth > kMaxJsonDepth)
          throw std::runtime_error("JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                   " levels");
        if (event == json::parse_event_t::object_start) {
          keys.emplace_back();
        } else if (event == json::parse_event_t::object_end) {
          keys.pop_back();
        } else if (event == json::parse_event_t::key && !keys.empty()) {
          std::vector<std::string>& seen = keys.back();
          const std::string& key = parsed.get_ref<const std::string&>();
          if (std::find(seen.begin(), seen.end(), key) != seen.end())
            throw std::runtime_error("duplicate key \"" + key + "\"; give each key once");
          seen.push_back(key);
        }
        return true;
      });
    } catch (const json::parse_error& e) {
      throw std::runtime_error(std::string("not valid JSON (NaN and Inf are not JSON numbers): ") +
                               e.what());
    }
    if (!message.is_object()) throw std::runtime_error("expected a JSON object");
    for (const auto& [key, value] : message.items()) {
      if (key != "pose" && key != "q" && key != "qd" && key != "wrench" && key != "stiffness" &&
          key != "gripper" && key != "parameters" && key != "load_parameters" &&
          key != "switch_preset" && key != "trajectory")
        throw std::runtime_error("unknown key \"" + key +
                                 "\" (known: pose, q, qd, wrench, stiffness, gripper, "
                                 "trajectory, parameters, load_parameters, switch_preset)");
    }
    if (message.contains("parameters") + message.contains("load_parameters") +
            message.contains("switch_preset") >
        1)
      throw std::runtime_error(
          "give one of \"parameters\", \"load_parameters\" and \"switch_preset\" per line");
    if (message.contains("qd") && !message.contains("q"))
      throw std::runtime_error("\"qd\" needs \"q\" in the same line");
    // Check everything before publishing anything, so a bad line has no effect.
    bool has_pose = false, has_joint = false;
    Transform pose;
    JointTarget joint;
    if (message.contains("pose")) {
      const std::vector<double> v = numbers(message["pose"], "pose", 7);
      Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      if (std::abs(q.norm() - 1.0) > 0.01)
        throw std::runtime_error("\"pose\": quaternion norm " + std::to_string(q.norm()) +
                                 ", expected a unit quaternion (qx qy qz qw)");
      pose.translation = Vector3d(v[0], v[1], v[2]);
      pose.rotation = q.normalized().toRotationMatrix();
      has_pose = true;
    }
    if (message.contains("q")) {
      const std::vector<double> v = numbers(message["q"], "q", static_cast<std::size_t>(n));
      joint.q = Eigen::Map<const Eigen::VectorXd>(v.data(), n);
      for (int i = 0; i < n; ++i) {
        const JointLimits& l = model.joints[i].limits;
        if (!l.continuous && l.upper > l.lower && (v[i] < l.lower || v[i] > l.upper))
          throw std::runtime_error("\"q\"[" + std::to_string(i) + "] = " + std::to_string(v[i]) +
                                   " is outside joint " + std::to_string(i + 1) + " (" +
                                   model.joints[i].name + ")'s limits [" + std::to_string(l.lower) +
                                   ", " + std::to_string(l.upper) + "]");
      }
      if (message.contains("qd")) {
        const std::vector<double> d = numbers(message["qd"], "qd", static_cast<std::size_t>(n));
        joint.qd = Eigen::Map<const Eigen::VectorXd>(d.data(), n);
        if (std::string problem = jointVelocityTargetProblem(joint.qd, loop_.safety().hard, model);
            !problem.empty())
          throw std::runtime_error(problem);
      }
      has_joint = true;
      if (!has_pose) {
        pose = framePose(model, data_, joint.q, model.end_effector);
        has_pose = true;
      }
    }
    Vector6 wrench;
    Matrix6 stiffness;
    const bool has_wrench = message.contains("wrench");
    const bool has_stiffness = message.contains("stiffness");
    if (has_wrench) {
      wrench = Eigen::Map<const Vector6>(numbers(message["wrench"], "wrench", 6).data());
      if (std::string problem = wrenchTargetProblem(wrench, loop_.safety().hard); !problem.empty())
        throw std::runtime_error(problem);
    }
    if (has_stiffness) stiffness = stiffnessTarget(message["stiffness"]);
    const bool has_gripper = message.contains("gripper");
    control::GripperCommand gripper;
    if (has_gripper) gripper = gripperTarget(message["gripper"], loop_.gripper());
    const bool has_trajectory = message.contains("trajectory");
    if (has_trajectory) {
      if (message.contains("pose") || message.contains("q"))
        throw std::runtime_error(
            "\"trajectory\" replaces \"pose\" and \"q\": give them as its points");
      TickRecord now;
      loop_.latestState(now);
      trajectoryTarget(message["trajectory"], model, loop_.gripper(), now.t, *trajectory_);
    }
    // At most one parameter request: what it is, and the call that makes it.
    std::string request_name;
    std::function<std::string()> request;
    if (message.contains("parameters")) {
      const json& parameters = message["parameters"];
      if (!parameters.is_object())
        throw std::runtime_error("\"parameters\" must be an object of preset keys and values");
      if (!requests_.set) throw std::runtime_error("this run does not take parameters");
      ParameterChanges changes;
      for (const auto& [key, value] : parameters.items()) changes.emplace_back(key, value.dump());
      if (!changes.empty()) {
        request_name = "parameters";
        request = [this, changes = std::move(changes)] { return requests_.set(changes); };
      }
    } else if (message.contains("load_parameters")) {
      const json& load = message["load_parameters"];
      std::string path, controller, prefix;
      if (load.is_string()) {
        path = load.get<std::string>();
      } else if (load.is_object()) {
        for (const auto& [key, value] : load.items()) {
          if (key != "path" && key != "controller" && key != "joint_prefix")
            throw std::runtime_error("\"load_parameters\": unknown key \"" + key +
                                     "\" (known: path, controller, joint_prefix)");
          if (!value.is_string())
            throw std::runtime_error("\"load_parameters\": \"" + key + "\" must be a string");
        }
        if (!load.contains("path"))
          throw std::runtime_error("\"load_parameters\" needs \"path\", the parameter file");
        path = load["path"].get<std::string>();
        controller = load.value("controller", std::string());
        prefix = load.value("joint_prefix", std::string());
      } else {
        throw std::runtime_error(
            "\"load_parameters\" must be a file's path or an object {\"path\": ..., "
            "\"controller\": ..., \"joint_prefix\": ...}");
      }
      if (path.empty()) throw std::runtime_error("\"load_parameters\": the path is empty");
      if (!requests_.load_file) throw std::runtime_error("this run does not take parameter files");
      request_name = "load_parameters";
      request = [this, path, controller, prefix] {
        return requests_.load_file(path, controller, prefix);
      };
    } else if (message.contains("switch_preset")) {
      const json& name = message["switch_preset"];
      if (!name.is_string() || name.get<std::string>().empty())
        throw std::runtime_error(
            "\"switch_preset\" must be the name of one of the robot's presets");
      if (!requests_.switch_preset) throw std::runtime_error("this run does not switch presets");
      request_name = "switch_preset";
      request = [this, preset = name.get<std::string>()] {
        return requests_.switch_preset(preset);
      };
    }
    // The line is valid: a refused change keeps the running parameters and the run goes on.
    if (request) {
      if (const std::string problem = request(); !problem.empty()) {
        last_refusal_ = source_ + ":" + std::to_string(line_number) + ": " + request_name +
                        " refused: " + problem + "; the running parameters are kept";
        if (refusals_.size() < kMaxRefusalsKept) refusals_.push_back(last_refusal_);
        refusal_count_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    if (has_pose) targets_.publishPose(pose);
    if (has_joint) targets_.publishJoint(joint);
    if (has_wrench) targets_.publishWrench(wrench);
    if (has_stiffness) targets_.publishStiffness(stiffness);
    if (has_gripper) targets_.publishGripper(gripper);
    if (has_trajectory) targets_.publishTrajectory(*trajectory_);
    return {};
  } catch (const std::exception& e) {
    return source_ + ":" + std::to_string(line_number) + ": " + e.what();
  }
}

void TargetStream::run() {
  std::string pending;
  char chunk[4096];
  int line_number = 0;
  // Once stopped, one last look without waiting: what was already waiting when the run ended
  // (a --fast run may end before its first read) is still checked, so a bad line fails it.
  for (bool last = false; !last;) {
    last = stop_.load(std::memory_order_acquire);
    pollfd descriptor{fd_, POLLIN, 0};
    const int ready = poll(&descriptor, 1, last ? 0 : 100);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t got = read(fd_, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    const bool end = got <= 0;
    if (!end) pending.append(chunk, static_cast<std::size_t>(got));
    if (end && !pending.empty() && pending.back() != '\n') pending += '\n';
    std::size_t newline;
    while ((newline = pending.find('\n')) != std::string::npos) {
      std::string line = pending.substr(0, newline);
      pending.erase(0, newline + 1);
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      lines_.fetch_add(1, std::memory_order_relaxed);
      const std::uint64_t refused_before = parameterRefusals();
      std::string problem = handleLine(line, line_number);
      if (parameterRefusals() != refused_before)
        std::fprintf(stderr, "crisp: %s\n", last_refusal_.c_str());
      if (!problem.empty()) {
        error_ = std::move(problem);
        failed_.store(true, std::memory_order_release);
        loop_.requestFault();
        return;
      }
    }
    if (pending.size() > kMaxLineBytes) {
      error_ = source_ + ":" + std::to_string(line_number + 1) + ": line longer than " +
               std::to_string(kMaxLineBytes) + " bytes; one JSON object per line";
      failed_.store(true, std::memory_order_release);
      loop_.requestFault();
      return;
    }
    if (end) {
      eof_.store(true, std::memory_order_release);
      return;
    }
  }
}

}  // namespace crisp::loop
