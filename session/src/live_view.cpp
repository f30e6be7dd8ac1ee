#include "crisp/session/live_view.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iterator>

#include "crisp/session/robot_catalog.hpp"
#include "crisp/session/spec_error.hpp"
#include "crisp/session/view_cameras.hpp"
#include "crisp/sim/plant_geometry.hpp"

namespace crisp::session {
namespace {

using nlohmann::json;

json vector3(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json quaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}  // three.js order

json geometryJson(const sim::PlantGeometry& g) {
  json bodies = json::array();
  for (const sim::VisualBody& b : g.bodies) {
    json joints = json::array();
    for (const sim::VisualJoint& j : b.joints)
      joints.push_back({{"type", j.slide ? "slide" : "hinge"},
                        {"axis", vector3(j.axis)},
                        {"pos", vector3(j.position)},
                        {"arm_joint", j.arm_joint},
                        {"finger", j.finger}});
    bodies.push_back({{"name", b.name},
                      {"parent", b.parent},
                      {"pos", vector3(b.position)},
                      {"quat", quaternion(b.rotation)},
                      {"joints", joints},
                      {"object", b.object}});
  }
  json geoms = json::array();
  for (const sim::VisualGeom& k : g.geoms) {
    json geom = {{"name", k.name},
                 {"body", k.body},
                 {"type", k.type},
                 {"size", vector3(k.size)},
                 {"pos", vector3(k.position)},
                 {"quat", quaternion(k.rotation)},
                 {"rgba", k.rgba}};
    if (!k.vertices.empty()) {
      geom["vertices"] = k.vertices;
      geom["faces"] = k.faces;
    }
    geoms.push_back(geom);
  }
  const Eigen::Quaterniond base(g.base_in_world.rotation);
  return {{"base_in_world",
           {{"pos", vector3(g.base_in_world.translation)}, {"quat", quaternion(base)}}},
          {"bodies", bodies},
          {"geoms", geoms}};
}

}  // namespace

void appendContacts(const sim::MujocoPlant& plant, std::string& fields) {
  sim::PlantContacts c;
  if (plant.latestContacts(c) == 0) return;
  auto out = std::back_inserter(fields);
  fmt::format_to(out, ",\"contacts\":[");
  for (int i = 0; i < c.count; ++i) {
    const sim::PlantContact& k = c.contacts[i];
    fmt::format_to(out, "{}[{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{:.5g},{},{}]", i > 0 ? "," : "",
                   k.position[0], k.position[1], k.position[2], k.force[0], k.force[1], k.force[2],
                   k.body, k.other);
  }
  fmt::format_to(out, "],\"contacts_left_out\":{}", c.left_out);
}

std::string viewPageDirectory() {
  return (std::filesystem::path(dataDirectory()) / "view").string();
}

std::string threeJsDirectory() { return CRISP_THREE_JS_DIR; }

json viewScene(const Rig& rig, const ViewChoice& choice) {
  const Model& model = *rig.model;
  json joints = json::array();
  for (const Joint& j : model.joints) joints.push_back(j.name);
  const auto values = [](const VectorX& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  json scene = {{"type", "scene"},
                {"robot", rig.robot.name},
                {"backend", rig.driven().name()},
                {"preset", rig.parameters.name},
                {"dof", model.dof()},
                {"joints", joints},
                {"rate_hz", rig.rate_hz},
                {"frame_rate_hz", choice.frame_rate_hz},
                {"control", choice.control},
                {"torque_limit_nm", values(rig.safety.hard.torque)},
                {"torque_rate_limit_nm_s", values(rig.safety.hard.torque_rate)},
                {"geometry", nullptr}};
  if (rig.plant != nullptr) scene["geometry"] = geometryJson(sim::plantGeometry(*rig.plant, model));
  return scene;
}

std::string applyViewRequest(const std::string& message, LiveParameters* live,
                             const std::function<void()>& stop) {
  json request;
  try {
    request = json::parse(message);
  } catch (const json::exception&) {
    return "not JSON";
  }
  if (!request.is_object() || request.value("type", "") != "control")
    return "not a control message ({\"type\": \"control\", ...})";
  if (request.contains("stop")) {
    if (request["stop"] != true) return "\"stop\" must be true";
    stop();
    return {};
  }
  if (live == nullptr) return "this run takes no parameter changes";
  if (request.contains("parameters")) {
    const json& parameters = request["parameters"];
    if (!parameters.is_object() || parameters.empty())
      return "\"parameters\" must be an object of preset keys and values";
    loop::ParameterRequests::Changes changes;
    for (const auto& [key, value] : parameters.items()) changes.emplace_back(key, value.dump());
    return live->set(changes);
  }
  if (request.contains("switch_preset")) {
    if (!request["switch_preset"].is_string()) return "\"switch_preset\" must be a preset's name";
    return live->switchPreset(request["switch_preset"].get<std::string>());
  }
  return "give \"parameters\", \"switch_preset\" or \"stop\"";
}

std::unique_ptr<view::ViewServer> openView(const Rig& rig, const loop::ControlLoop& loop,
                                           const ViewChoice& choice, view::ControlHandler control,
                                           const json& teleop) {
  view::ViewConfig config;
  config.address = choice.address;
  config.frame_rate_hz = choice.frame_rate_hz;
  config.page_dir = viewPageDirectory();
  config.three_dir = threeJsDirectory();
  json scene = viewScene(rig, choice);
  scene["teleop"] = teleop;
  if (choice.control) config.control = std::move(control);
  if (rig.plant != nullptr) {
    sim::MujocoPlant* plant = rig.plant;
    plant->enableContactSnapshots();
    config.frame_extra = [plant](std::string& fields) { appendContacts(*plant, fields); };
  }
  scene["cameras"] = json::array();
  if (rig.plant != nullptr && !choice.cameras.empty()) {
    auto cameras = std::make_shared<ViewCameras>(*rig.plant, choice.cameras, loop);
    scene["cameras"] = cameras->description();
    config.images = [cameras](view::ViewImages& images) { return cameras->newest(images); };
  }
  config.scene_json = scene.dump();
  try {
    return std::make_unique<view::ViewServer>(
        [&loop](loop::TickRecord& record) { return loop.latestState(record); }, config);
  } catch (const view::ViewError& e) {
    throw SpecError(std::string("--view: ") + e.what());
  }
}

json viewReport(const view::ViewServer& server) {
  const view::ViewStatistics s = server.statistics();
  return {{"url", server.url()},
          {"frames", s.frames},
          {"sent", s.sent},
          {"skipped", s.skipped},
          {"images_sent", s.images_sent},
          {"refused", s.refused},
          {"control_applied", s.control_applied},
          {"control_refused", s.control_refused}};
}

}  // namespace crisp::session
