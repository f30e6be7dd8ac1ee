// crisp view: the WebSocket at /ws (a scene message, then a state message per frame, then
// "end"), the numbers, the banner (watchdog holds, the safe state, faults) and the plots;
// with --view-control, the stiffness and stop requests.
"use strict";

const kFlagWatchdogPose = 1 << 16, kFlagWatchdogJoint = 1 << 17, kFlagWatchdogWrench = 1 << 18,
      kFlagWatchdogStiffness = 1 << 19, kFlagFault = 1 << 20, kFlagStopping = 1 << 24,
      kFlagHardLimit = 1 << 25;

const $ = (id) => document.getElementById(id);
const arm = new ArmView($("scene3d"));
const errorPlot = new TimePlot($("error-plot"), [
  { label: "position", color: "#c03000", unit: "mm", scale: 1e3 },
  { label: "rotation", color: "#3050c0", unit: "rad", scale: 1 }], 10);
const timing = new TimingHistogram($("timing-histogram"));
let scene = null, latest = null, ended = false, frames = 0;
let dirty = true;  // a new state or a camera move since the last render
let positionMax = 0, rotationMax = 0;  // over the frames this page got

function banner(text, kind) {
  const b = $("banner");
  b.textContent = text;
  b.className = "banner " + kind;
}

let replay = null;  // crisp view FILE: the player

// What the page keeps from the frames so far: the largest errors, the plots, the trail.
function accumulate(s) {
  positionMax = Math.max(positionMax, s.position_error);
  rotationMax = Math.max(rotationMax, s.rotation_error);
  errorPlot.add(s.t, [s.position_error, s.rotation_error]);
  timing.add(s.wakeup_us, s.compute_us);
}

function showState(s) {
  ++frames;
  accumulate(s);
  arm.addTrailPoint(s.ee);
  display(s);
  $("frames").textContent = frames;
}

// A replay's frame `index`: after a jump, what the frames before it made is made again.
function showReplayFrame(all, index, jumped) {
  if (jumped) {
    positionMax = 0;
    rotationMax = 0;
    errorPlot.clear();
    timing.clear();
    arm.clearTrail();
    for (let i = 0; i < index; ++i) {
      accumulate(all[i]);
      if (i >= index - kTrailPoints) arm.addTrailPoint(all[i].ee);
    }
  }
  accumulate(all[index]);
  arm.addTrailPoint(all[index].ee);
  display(all[index]);
  const ended = index === all.length - 1;
  document.body.dataset.replayIndex = index;
  requestReplayImages(index);
  if (ended) banner(`replay: the end of ${scene.replay.file}`, "ended");
}

function display(s) {
  latest = s;
  $("ticks").textContent = s.ticks;
  $("time").textContent = s.t.toFixed(3) + " s";
  $("position-error").textContent = (s.position_error * 1e3).toFixed(3) + " mm";
  $("rotation-error").textContent = s.rotation_error.toFixed(4) + " rad";
  $("position-max").textContent = (positionMax * 1e3).toFixed(3) + " mm";
  $("rotation-max").textContent = rotationMax.toFixed(4) + " rad";
  $("overruns").textContent = s.overruns;
  const mm = (v) => (v === null ? "-" : (v * 1e3).toFixed(1));
  $("gripper").textContent = s.gripper
    ? `opening ${mm(s.gripper[0])} mm (target ${mm(s.gripper[1])}), ` +
      `force ${s.gripper[2] === null ? "-" : s.gripper[2].toFixed(1)} N, ${s.grasp}` : "none";
  const holds = [];
  if (s.flags & kFlagWatchdogPose) holds.push("pose");
  if (s.flags & kFlagWatchdogJoint) holds.push("joint");
  if (s.flags & kFlagWatchdogWrench) holds.push("wrench");
  if (s.flags & kFlagWatchdogStiffness) holds.push("stiffness");
  const source = scene.replay ? `replay of ${scene.replay.file} (${scene.replay.kind}` +
                                (scene.replay.demo ? ` ${scene.replay.demo}` : "") + ")"
                 : scene.teleop ? `teleop: follower ${scene.teleop.follower} (drawn) tracking the ` +
                                  `leader ${scene.teleop.leader}'s target (${scene.teleop.mode})`
                              : `live: ${scene.robot} on ${scene.backend}`;
  if (s.fault || (s.flags & kFlagFault)) {
    banner(`FAULT: ${s.fault || "safe state"} (safe state since the fault)`, "fault");
  } else if (s.flags & kFlagStopping) {
    banner("stopping: the safe state's damping", "hold");
  } else if (holds.length > 0) {
    banner(`watchdog: ${holds.join(", ")} target silent, holding`, "hold");
  } else {
    banner(`${source}: ${scene.robot}, preset ${scene.preset}` +
           (s.flags & kFlagHardLimit ? " [hard limit]" : ""), "live");
  }
  arm.pose(s);
  if (arm.arrows) {
    const shown = arm.showContacts(s.contacts);
    const names = (c) => scene.geometry ? `${scene.geometry.bodies[c[6]].name}-${scene.geometry.bodies[c[7]].name}` : "";
    const pairs = [...new Set((s.contacts || []).map(names))].filter((n) => n).join(", ");
    $("contacts").textContent = s.contacts === undefined
      ? (scene.replay ? "not in the file" : "none (not simulated)")
      : `${shown.drawn} drawn, largest ${shown.largest.toFixed(1)} N` + (pairs ? ` (${pairs})` : "");
    document.body.dataset.contacts = shown.drawn;
  }
  dirty = true;
}

// Renders only what changed: at the view's frame rate, not the screen's (software WebGL on
// the robot's computer would take a core from the loop's machine otherwise).
function draw(now) {
  if (replay) replay.step(now);
  if (!dirty) {
    requestAnimationFrame(draw);
    return;
  }
  dirty = false;
  const ee = arm.render();
  if (ee && latest) {
    const view = $("scene3d");
    view.dataset.eeX = ee.x.toFixed(1);
    view.dataset.eeY = ee.y.toFixed(1);
    view.dataset.eeU = ee.u.toFixed(4);  // in the 3D view, 0..1 from its left and top
    view.dataset.eeV = ee.v.toFixed(4);
    view.dataset.arm = arm.hasArm ? "drawn" : "none";
  }
  errorPlot.draw();
  if (latest && scene) {
    drawBars($("torque-bars"), latest.tau_cmd, scene.torque_limit_nm, "|tau_cmd| / torque limit");
    drawBars($("rate-bars"), latest.tau_rate, scene.torque_rate_limit_nm_s, "|d tau_cmd / dt| (mean over a frame) / rate limit");
    timing.draw(latest.overruns);
  }
  requestAnimationFrame(draw);
}

function setUpControl(socket) {
  $("control").hidden = false;
  const slider = $("stiffness");
  slider.value = 600;
  $("stiffness-value").textContent = slider.value;
  slider.addEventListener("change", () => {
    $("stiffness-value").textContent = slider.value;
    const k = Number(slider.value);
    socket.send(JSON.stringify({ type: "control",
      parameters: { "task.k_pos_x": k, "task.k_pos_y": k, "task.k_pos_z": k } }));
  });
  $("stop").addEventListener("click", () => socket.send(JSON.stringify({ type: "control", stop: true })));
}

// The cameras' panel: a canvas per camera of the scene's "cameras".
function setUpCameras(cameras) {
  if (!cameras || cameras.length === 0) return;
  $("camera-panel").hidden = false;
  if (scene.replay) $("camera-heading").textContent = "Cameras (the file's frames)";
  for (const c of cameras) {
    const figure = document.createElement("figure");
    const canvas = document.createElement("canvas");
    canvas.width = c.width;
    canvas.height = c.height;
    canvas.id = "camera-" + c.name;
    canvas.style.width = Math.min(c.width, 200) + "px";
    const caption = document.createElement("figcaption");
    caption.id = "camera-caption-" + c.name;
    caption.textContent = c.name;
    figure.append(canvas, caption);
    $("cameras").append(figure);
  }
}

// A replay's camera frames, asked of the server for the frame shown: one request in flight
// per camera, the newest frame asked again when its answer comes.
let socket = null;
const imageWanted = {}, imageAsked = {};
function requestReplayImages(index) {
  for (const c of scene.cameras || []) {
    imageWanted[c.name] = index;
    if (imageAsked[c.name] === undefined) askImage(c.name);
  }
}
function askImage(name) {
  imageAsked[name] = imageWanted[name];
  socket.send(JSON.stringify({ type: "image", camera: name, frame: imageWanted[name] }));
}
function imageArrived(name) {
  if (!scene.replay) return;
  if (imageWanted[name] !== imageAsked[name]) askImage(name);
  else delete imageAsked[name];
}

// A binary message: a camera's image (a uint32 header length, the JSON header, RGB rows).
let imagesShown = 0;
function showImage(buffer) {
  const length = new DataView(buffer).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, 4, length)));
  const rgb = new Uint8Array(buffer, 4 + length);
  const canvas = $("camera-" + header.name);
  if (!canvas || rgb.length !== header.width * header.height * 3) return;
  const context = canvas.getContext("2d");
  const image = context.createImageData(header.width, header.height);
  for (let i = 0, j = 0; i < rgb.length; i += 3, j += 4) {
    image.data[j] = rgb[i];
    image.data[j + 1] = rgb[i + 1];
    image.data[j + 2] = rgb[i + 2];
    image.data[j + 3] = 255;
  }
  context.putImageData(image, 0, 0);
  $("camera-caption-" + header.name).textContent = `${header.name} at ${header.t.toFixed(2)} s`;
  document.body.dataset.images = ++imagesShown;
  imageArrived(header.name);
}

function connect() {
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.binaryType = "arraybuffer";
  socket.onmessage = (event) => {
    if (event.data instanceof ArrayBuffer) {
      showImage(event.data);
      return;
    }
    const m = JSON.parse(event.data);
    if (m.type === "scene") {
      scene = m;
      $("robot").textContent = `${m.robot}: ${m.dof} joints, ${m.rate_hz} Hz, view ${m.frame_rate_hz} Hz`;
      arm.build(m);
      if (m.control) setUpControl(socket);
      setUpCameras(m.cameras);
      if (m.replay) {
        replay = new ReplayPlayer(m.replay, showReplayFrame);
        banner(`replay of ${m.replay.file}: loading ${m.replay.frames} frames`, "connecting");
      }
    } else if (m.type === "replay") {
      replay.add(m);
    } else if (m.type === "state") {
      showState(m);
    } else if (m.type === "end") {
      ended = true;
      document.body.dataset.ended = "yes";
      banner(replay ? "the viewer stopped (crisp view ended)"
                    : `the run ended after ${latest ? latest.ticks : 0} ticks`, "ended");
    } else if (m.type === "reply" && scene.replay) {  // an image the file could not give
      for (const name of Object.keys(imageAsked)) delete imageAsked[name];
      document.body.dataset.imageError = m.error;
    } else if (m.type === "reply") {
      $("reply").textContent = m.ok ? "applied" : "refused: " + m.error;
    }
  };
  socket.onclose = () => {
    if (!ended) banner("disconnected: is crisp still running?", "connecting");
  };
}

arm.controls.addEventListener("change", () => { dirty = true; });
window.addEventListener("resize", () => { dirty = true; });
connect();
requestAnimationFrame(draw);
