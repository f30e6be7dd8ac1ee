#pragma once
// The run's live view (crisp run --view, crisp-run(1) VIEW): the view server over the run's
// loop, with the scene the page draws (the plant's geometry, the robot's limits) and, with
// --view-control, the page's requests through the run's own validation (LiveParameters:
// the checks of every run-time parameter change) or a damped stop.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/session/live_parameters.hpp"
#include "crisp/session/rig.hpp"
#include "crisp/view/view_address.hpp"
#include "crisp/view/view_server.hpp"

namespace crisp::session {

struct ViewChoice {
  view::ViewAddress address;
  bool control = false;  // --view-control
  double frame_rate_hz = 30.0;
  // The run's cameras (--camera, chosen for the recording): rendered for the page as well,
  // at its own size and rate (view_cameras.hpp). Empty: none.
  std::vector<CameraDescription> cameras;
};

// The page's folder (DATA_DIR/view) and three.js's (CRISP_THREE_JS_DIR, Debian's libjs-three).
std::string viewPageDirectory();
std::string threeJsDirectory();

// The first message to a page: the robot's name, joints and limits, the plant's geometry
// (none without a simulator: the page then shows plots alone), the rates.
nlohmann::json viewScene(const Rig& rig, const ViewChoice& choice);

// A page's request: {"type": "control", "parameters": {KEY: VALUE, ...}} (as a target
// line's "parameters"), {"type": "control", "switch_preset": NAME}, {"type": "control",
// "stop": true}. Returns the refusal, empty when applied.
std::string applyViewRequest(const std::string& message, LiveParameters* live,
                             const std::function<void()>& stop);

// Binds (view::ViewError: SpecError for the caller), serving the loop's state. teleop: the
// scene's "teleop" (the leader and follower of crisp teleop: the page draws the follower and
// names its target the leader's); null for a run.
std::unique_ptr<view::ViewServer> openView(const Rig& rig, const loop::ControlLoop& loop,
                                           const ViewChoice& choice, view::ControlHandler control,
                                           const nlohmann::json& teleop = nullptr);

// The simulator's newest contacts as a state message's fields: "contacts": [[x, y, z, fx, fy,
// fz, body, other], ...] (base frame, N: the force on `body`, sim/plant_contacts.hpp) and
// "contacts_left_out"; nothing before the plant's first snapshot.
void appendContacts(const sim::MujocoPlant& plant, std::string& fields);

// The summary's "view": the URL and what the server counted.
nlohmann::json viewReport(const view::ViewServer& server);

}  // namespace crisp::session
