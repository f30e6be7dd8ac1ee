#include "crisp/session/episode_recording.hpp"

#include <fmt/core.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>

#include "crisp/presets/presets.hpp"
#include "crisp/record/command_line_reader.hpp"
#include "crisp/record/control_stream.hpp"
#include "crisp/record/episode_recorder.hpp"
#include "crisp/record/keyboard_reader.hpp"
#include "crisp/record/resized_frames.hpp"
#include "crisp/session/simulated_cameras.hpp"
#include "crisp/session/spec_error.hpp"
#ifdef CRISP_WITH_DDS
#include "crisp/session/wire_cameras.hpp"
#endif

namespace crisp::session {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The sample ring holds this many samples: over two minutes at 30 fps while a save writes.
constexpr std::size_t kSampleCapacity = 1u << 12;
// The control ring: 8 s of ticks at 1 kHz; its own thread drains it every 2 ms.
constexpr std::size_t kControlCapacity = 1u << 13;

// The controller parameters as JSON, from the preset YAML that reads back exactly.
json yamlToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      json list = json::array();
      for (const YAML::Node& item : node) list.push_back(yamlToJson(item));
      return list;
    }
    case YAML::NodeType::Map: {
      json object = json::object();
      for (const auto& item : node) object[item.first.as<std::string>()] = yamlToJson(item.second);
      return object;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.as<std::string>();
      try {
        std::size_t used = 0;
        const double value = std::stod(text, &used);
        if (used == text.size()) return value;
      } catch (const std::exception&) {
      }
      if (text == "true" || text == "false") return text == "true";
      return text;
    }
    default:
      return nullptr;
  }
}

record::EpisodeLayout episodeLayout(const RecordingMetadata& m, const loop::ControlLoop& loop) {
  record::EpisodeLayout layout;
  layout.dof = loop.model().dof();
  if (const auto& gripper = loop.gripper()) {
    layout.gripper = true;
    layout.gripper_opening_min = gripper->opening_min;
    layout.gripper_opening_max = gripper->opening_max;
  }
  layout.object = m.object;
  return layout;
}

std::string envArgs(const RecordingMetadata& m, double fps, const record::EpisodeLayout& layout) {
  json controller = nullptr;
  if (m.parameters != nullptr && m.model != nullptr)
    controller = yamlToJson(YAML::Load(presets::presetYaml(*m.parameters, *m.model)));
  json kwargs = {{"robot", m.robot},        {"preset", m.preset},   {"backend", m.backend},
                 {"command", m.command},    {"rate_hz", m.rate_hz}, {"fps", fps},
                 {"controller", controller}};
  for (const auto& [key, value] : m.extra.items()) kwargs[key] = value;
  kwargs["obs_keys"] = record::observationKeys(layout);
  kwargs["action"] =
      layout.gripper
          ? "absolute target pose of the end effector in the base frame: x y z qx qy qz qw, "
            "then the gripper's target, normalized: 0 closed, 1 open"
          : "absolute target pose of the end effector in the base frame: x y z qx qy qz qw";
  kwargs["action_columns"] = record::actionColumns(layout);
  if (layout.gripper)
    kwargs["gripper"] = {{"opening_min_m", layout.gripper_opening_min},
                         {"opening_max_m", layout.gripper_opening_max}};
  return json{{"env_name", "crisp/" + m.robot}, {"type", "crisp"}, {"env_kwargs", kwargs}}.dump();
}

// The recorded cameras: each one's stored size, the size it was rendered (or received) at when
// --image-size resamples, and the samples of saved episodes marked stale (wire cameras).
json cameraNames(const record::FrameSource* source, const record::FrameSource* stored,
                 const std::vector<std::uint64_t>& stale) {
  json names = json::array();
  if (source == nullptr || stored == nullptr) return names;
  for (std::size_t i = 0; i < source->streams().size(); ++i) {
    const record::ImageStream& rendered = source->streams()[i];
    const record::ImageStream& s = stored->streams()[i];
    names.push_back({{"name", s.name},
                     {"width", s.width},
                     {"height", s.height},
                     {"rendered_width", rendered.width},
                     {"rendered_height", rendered.height},
                     {"source", rendered.source},
                     {"stale_samples", i < stale.size() ? stale[i] : 0}});
  }
  return names;
}

// DIR/<robot>_<UTC date-time>.hdf5, with _2, _3, ... if that exists.
std::string episodeFilePath(const std::string& directory, const std::string& robot) {
  std::error_code error;
  fs::create_directories(directory, error);
  if (error || !fs::is_directory(directory))
    throw std::runtime_error("--record-episodes " + directory + ": cannot create the folder (" +
                             (error ? error.message() : "not a folder") + ")");
  if (access(directory.c_str(), W_OK | X_OK) != 0)
    throw std::runtime_error("--record-episodes " + directory + ": cannot write there (" +
                             std::strerror(errno) + ")");
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &utc);
  std::string name = robot;
  for (char& c : name)
    if (c == '/' || c == ' ') c = '_';
  const fs::path base = fs::path(directory) / (name + "_" + stamp);
  fs::path path = base.string() + ".hdf5";
  for (int i = 2; fs::exists(path); ++i) path = base.string() + "_" + std::to_string(i) + ".hdf5";
  return path.string();
}

}  // namespace

void configureRecording(const RecordingOptions& options, loop::LoopConfig& config) {
  if (options.directory.empty()) return;
  if (!(options.fps > 0.0 && options.fps <= config.rate_hz))  // before the loop refuses it
    throw SpecError(
        fmt::format("--fps: expected samples per second within 0..{} (the loop rate), got {}",
                    config.rate_hz, options.fps));
  config.sample_fps = options.fps;
  config.sample_capacity = kSampleCapacity;
  config.control_capacity = kControlCapacity;
}

struct EpisodeRecording::Parts {
  std::unique_ptr<record::EpisodeFile> file;
  record::CommandQueue commands;
  std::unique_ptr<record::CommandLineReader> lines;
  std::unique_ptr<record::KeyboardReader> keys;
  std::unique_ptr<SimulatedCameras> cameras;  // before the recorder, which renders with them
#ifdef CRISP_WITH_DDS
  std::unique_ptr<WireCameras> wire;  // --wire-camera: before the recorder, which reads them
#endif
  record::FrameSource* frames = nullptr;           // the one of them in use
  std::unique_ptr<record::ResizedFrames> resized;  // --image-size: the frames resampled
  std::unique_ptr<record::ControlStream> control;  // before the recorder, which stops it
  std::unique_ptr<record::EpisodeRecorder> recorder;
  const record::FrameSource* recorder_frames = nullptr;  // what the episodes store
  std::atomic<bool> quit{false};                         // set on the recorder thread
  std::optional<json> summary;
};

EpisodeRecording::EpisodeRecording(std::unique_ptr<Parts> parts) : parts_(std::move(parts)) {}

EpisodeRecording::~EpisodeRecording() {
  if (parts_->lines) parts_->lines->stop();
  if (parts_->keys) parts_->keys->stop();
}

std::unique_ptr<EpisodeRecording> EpisodeRecording::open(const RecordingOptions& options,
                                                         loop::ControlLoop& loop,
                                                         const RecordingMetadata& metadata,
                                                         bool stdin_taken,
                                                         std::function<void()> on_quit) {
  if (options.directory.empty()) return nullptr;
  const double rate = 1.0 / loop.period();
  if (!(options.fps > 0.0 && options.fps <= rate))
    throw SpecError(
        fmt::format("--fps: expected samples per second within 0..{} (the loop rate), got {}", rate,
                    options.fps));
  if (!(options.episode_length >= 0.0) || !std::isfinite(options.episode_length))
    throw SpecError(
        fmt::format("--episode-length: expected seconds >= 0, got {}", options.episode_length));
  if (options.episodes < 0)
    throw SpecError(fmt::format("--episodes: expected a count >= 0, got {}", options.episodes));
  if (options.episodes > 0 && options.episode_length == 0.0)
    throw SpecError("--episodes needs --episode-length SECONDS (episodes of a fixed length)");
  if (options.commands == "-" && stdin_taken)
    throw SpecError(
        "--commands -: stdin already carries the targets (--targets -); give the commands in a "
        "named pipe (mkfifo) or a file");
  // Lines typed on the terminal (--commands - from it) and raw keys cannot share it.
  const bool keys =
      record::KeyboardReader::available() && !(options.commands == "-" && isatty(STDIN_FILENO));
  if (!keys && options.commands.empty() && options.episode_length == 0.0)
    throw SpecError(
        "--record-episodes: nothing would start an episode: not on a terminal (keys r s d q), "
        "so give --commands FILE|- or --episode-length SECONDS");
  const std::vector<CameraDescription> cameras =
      chooseCameras(metadata.robot_cameras, options.cameras, metadata.robot);
  if (!cameras.empty() && metadata.plant == nullptr)
    throw SpecError(
        "--camera: cameras are rendered by the simulator (--backend sim); this run's "
        "backend is " +
        metadata.backend);
  const std::vector<WireCameraChoice> wire = chooseWireCameras(options.wire_cameras);
  if (!wire.empty()) {
#ifndef CRISP_WITH_DDS
    throw SpecError(
        "--wire-camera: this crisp was built without Cyclone DDS (install cyclonedds-dev and "
        "cyclonedds-tools, then configure with -DCRISP_DDS=ON)");
#endif
    if (!cameras.empty())
      throw SpecError(
          "--wire-camera with --camera: an episode records either the simulator's cameras or "
          "cameras on the wire");
    if (metadata.free_running)
      throw SpecError(
          "--wire-camera: a camera on the wire delivers its frames in real time; not with "
          "--fast");
    if (!(options.max_image_delay > 0.0) || !std::isfinite(options.max_image_delay))
      throw SpecError(
          fmt::format("--max-image-delay: expected seconds > 0, got {}", options.max_image_delay));
  }
  int stored_width = 0, stored_height = 0;
  if (!options.image_size.empty()) {
    if (!parseImageSize(options.image_size, stored_width, stored_height))
      throw SpecError("--image-size " + options.image_size +
                      ": expected WIDTHxHEIGHT with sides of 1 to 4096 pixels (e.g. 224x224)");
    if (cameras.empty()) throw SpecError("--image-size needs --camera NAME (the frames it sizes)");
  }
  if (loop.sampleRing() == nullptr || loop.controlRing() == nullptr)
    throw std::logic_error("--record-episodes: the loop has no sample or control ring");

  auto parts = std::make_unique<Parts>();
  if (!options.commands.empty()) {
    try {
      parts->lines = std::make_unique<record::CommandLineReader>(options.commands, parts->commands);
    } catch (const std::exception& e) {
      throw SpecError(e.what());
    }
  }
  if (keys) parts->keys = std::make_unique<record::KeyboardReader>(parts->commands);
  if (!cameras.empty()) {
    parts->cameras = std::make_unique<SimulatedCameras>(*metadata.plant, cameras);
    parts->frames = parts->cameras.get();
  }
#ifdef CRISP_WITH_DDS
  if (!wire.empty()) {
    try {
      dds::validateConfig(options.wire_network);
      parts->wire =
          std::make_unique<WireCameras>(loop, options.wire_network, wire, options.max_image_delay);
    } catch (const std::invalid_argument& e) {
      throw SpecError(std::string("--wire-camera: ") + e.what());
    }
    parts->frames = parts->wire.get();
  }
#endif
  if (parts->cameras && stored_width > 0)
    parts->resized =
        std::make_unique<record::ResizedFrames>(*parts->cameras, stored_width, stored_height);
  record::FrameSource* frames = parts->resized
                                    ? static_cast<record::FrameSource*>(parts->resized.get())
                                    : parts->frames;
  record::EpisodeLayout layout = episodeLayout(metadata, loop);
  if (frames != nullptr) layout.images = frames->streams();
  layout.control = true;
  parts->control = std::make_unique<record::ControlStream>(*loop.controlRing());
  parts->file =
      std::make_unique<record::EpisodeFile>(episodeFilePath(options.directory, metadata.robot),
                                            envArgs(metadata, options.fps, layout), layout);
  record::RecorderConfig config;
  config.rate_hz = rate;
  config.fps = options.fps;
  config.episode_length_s = options.episode_length;
  config.episodes = options.episodes;
  config.frames = frames;
  parts->recorder_frames = frames;
  config.control = parts->control.get();
  Parts* raw = parts.get();
  parts->recorder = std::make_unique<record::EpisodeRecorder>(config, *parts->file,
                                                              *loop.sampleRing(), parts->commands,
                                                              [raw, on_quit = std::move(on_quit)] {
                                                                raw->quit.store(true);
                                                                if (on_quit) on_quit();
                                                              });
  return std::unique_ptr<EpisodeRecording>(new EpisodeRecording(std::move(parts)));
}

bool EpisodeRecording::quitRequested() const noexcept { return parts_->quit.load(); }

void EpisodeRecording::start() {
  parts_->recorder->start();
  if (parts_->lines) parts_->lines->start();
  if (parts_->keys) {
    fmt::print(stderr, "crisp: recording into {}: r start, s save, d discard, q quit\n",
               parts_->file->path());
    parts_->keys->start();
  }
}

json EpisodeRecording::finish() {
  if (parts_->summary) return *parts_->summary;
  if (parts_->lines) parts_->lines->stop();
  if (parts_->keys) parts_->keys->stop();
  const record::RecordingSummary s = parts_->recorder->finish();
  json wire = nullptr;
#ifdef CRISP_WITH_DDS
  if (parts_->wire) {
    parts_->wire->stop();
    wire = parts_->wire->statistics();
  }
#endif
  json stale_cameras = json::array();
  if (parts_->frames != nullptr)
    for (std::size_t i = 0; i < s.stale_samples.size(); ++i)
      if (s.stale_samples[i] > 0) stale_cameras.push_back(parts_->frames->streams()[i].name);
  json demos = json::array();
  for (std::size_t i = 0; i < s.demos.size(); ++i)
    demos.push_back({{"name", s.demos[i]}, {"samples", s.demo_samples[i]}});
  json lost = json::array();
  for (const record::LostEpisode& e : s.episodes_lost)
    lost.push_back({{"demo", e.demo}, {"samples", e.samples}, {"error", e.error}});
  json result = {{"path", s.path},
                 {"fps", s.fps},
                 {"episodes_saved", s.episodes_saved},
                 {"episodes_discarded", s.episodes_discarded},
                 {"episodes_unsaved_at_exit", s.episodes_unsaved_at_exit},
                 {"episodes_lost", lost},
                 {"samples_expected", s.samples_expected},
                 {"samples_written", s.samples_written},
                 {"samples_lost", s.samples_lost},
                 {"cameras", cameraNames(parts_->frames, parts_->recorder_frames, s.stale_samples)},
                 {"wire_cameras", wire},
                 {"stale_cameras", stale_cameras},
                 {"frames_failed", s.frames_failed},
                 {"control_rows_written", s.control_rows_written},
                 {"control_rows_lost", s.control_rows_lost},
                 {"demos", demos},
                 {"quit", parts_->quit.load()},
                 {"file_error", s.file_error.empty() ? json(nullptr) : json(s.file_error)}};
  failed_ = !s.episodes_lost.empty() || s.samples_lost > 0 || !s.file_error.empty() ||
            s.frames_failed > 0 || s.control_rows_lost > 0;
  parts_->summary = result;
  return result;
}

}  // namespace crisp::session
