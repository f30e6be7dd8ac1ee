#include "crisp/session/replay_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "crisp/loop/log_reader.hpp"
#include "crisp/record/episode_reader.hpp"
#include "crisp/session/spec_error.hpp"
#include "crisp/session/view_cameras.hpp"
#include "crisp/view/view_frame.hpp"

namespace crisp::session {
namespace {

constexpr std::size_t kFramesPerMessage = 300;  // ~200 kB of JSON: 10 s at 30 Hz
// The page keeps every frame: past this many (2 hours at 30 Hz) a log is sampled sparser.
constexpr std::size_t kMaxFrames = 216000;

bool isHdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

ReplayFile loadLog(const std::string& path, double frame_rate_hz) {
  ReplayFile file;
  file.path = path;
  file.kind = "log";
  const double period = 1.0 / frame_rate_hz;
  double next = -INFINITY;
  loop::TickRecord last;
  bool last_kept = false;
  const loop::LogSummary summary = loop::readLog(path, [&](const loop::TickRecord& row) {
    last = row;
    last_kept = row.t >= next - 1e-9;
    if (!last_kept) return;
    file.frames.push_back(row);
    // The next sample a period on; after a gap (rows lost), from this row.
    next = std::max(std::isfinite(next) ? next + period : row.t + period, row.t);
  });
  if (summary.rows == 0) throw loop::LogReadError(path + ":2: the log has no rows");
  if (!last_kept) file.frames.push_back(last);
  file.dof = summary.dof;
  file.rows = summary.rows;
  return file;
}

ReplayFile loadEpisode(const std::string& path, const std::string& demo) {
  record::EpisodeDemo e = record::readEpisodeDemo(path, demo);
  ReplayFile file;
  file.path = path;
  file.kind = "episode";
  file.demo = e.demo;
  file.demos = e.demos;
  file.dof = e.dof;
  file.rows = e.samples.size();
  file.object = e.object;
  file.images = e.images;
  try {
    const nlohmann::json env = nlohmann::json::parse(e.env_args);
    file.robot = env.at("env_kwargs").at("robot").get<std::string>();
  } catch (const nlohmann::json::exception& error) {
    throw record::EpisodeReadError(path + ": /data's env_args: no env_kwargs.robot (" +
                                   error.what() + ")");
  }
  if (file.rows == 0) throw record::EpisodeReadError(path + ": /data/" + e.demo + ": no samples");
  file.frames = std::move(e.samples);
  return file;
}

}  // namespace

ReplayFile loadReplay(const std::string& path, const std::string& demo, double frame_rate_hz) {
  if (isHdf5(path)) return loadEpisode(path, demo);
  if (!demo.empty()) throw SpecError("--demo: " + path + " is a log, not an episode file");
  ReplayFile file = loadLog(path, frame_rate_hz);
  while (file.frames.size() > kMaxFrames) {  // every other frame, the last kept
    std::vector<loop::TickRecord> kept;
    for (std::size_t i = 0; i < file.frames.size(); i += 2) kept.push_back(file.frames[i]);
    if ((file.frames.size() - 1) % 2 != 0) kept.push_back(file.frames.back());
    file.frames = std::move(kept);
  }
  return file;
}

nlohmann::json replayDescription(const ReplayFile& file) {
  nlohmann::json images = nlohmann::json::array();
  for (const record::ImageStream& s : file.images)
    images.push_back({{"name", s.name}, {"width", s.width}, {"height", s.height}});
  return {{"file", file.path},
          {"kind", file.kind},
          {"demo", file.kind == "episode" ? nlohmann::json(file.demo) : nlohmann::json(nullptr)},
          {"demos", file.demos},
          {"rows", file.rows},
          {"frames", file.frames.size()},
          {"t_start", file.frames.front().t},
          {"t_end", file.frames.back().t},
          {"cameras", images}};
}

std::vector<std::string> replayMessages(const ReplayFile& file) {
  std::vector<std::string> messages;
  view::ViewFrame frame;
  for (std::size_t first = 0; first < file.frames.size(); first += kFramesPerMessage) {
    const std::size_t count = std::min(kFramesPerMessage, file.frames.size() - first);
    std::string text =
        fmt::format(R"({{"type":"replay","first":{},"count":{},"last":{},"frames":[)", first, count,
                    first + count == file.frames.size());
    for (std::size_t i = first; i < first + count; ++i) {
      if (i > first) text += ',';
      text += frame.format(file.frames[i], file.frames[i].tick + 1);
    }
    text += "]}";
    messages.push_back(std::move(text));
  }
  return messages;
}

bool answerImageRequest(const ReplayFile& file, const std::string& message, std::string& reply,
                        bool& binary) {
  nlohmann::json request;
  try {
    request = nlohmann::json::parse(message);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
  if (!request.is_object() || request.value("type", "") != "image") return false;
  const auto refuse = [&](const std::string& why) {
    reply = nlohmann::json{{"type", "reply"}, {"ok", false}, {"error", why}}.dump();
    binary = false;
    return true;
  };
  const std::string name = request.value("camera", "");
  const auto stream = std::find_if(file.images.begin(), file.images.end(),
                                   [&](const record::ImageStream& s) { return s.name == name; });
  if (stream == file.images.end()) return refuse("no camera '" + name + "' in " + file.path);
  if (!request.contains("frame") || !request["frame"].is_number_unsigned() ||
      request["frame"].get<std::size_t>() >= file.frames.size())
    return refuse("\"frame\" must be a frame's index, 0 to " +
                  std::to_string(file.frames.size() - 1));
  const std::size_t frame = request["frame"];
  std::vector<std::uint8_t> rgb(stream->bytes());
  try {
    record::readEpisodeImage(file.path, file.demo, *stream, frame, rgb.data());
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  reply = cameraImageMessage(static_cast<std::size_t>(stream - file.images.begin()), stream->name,
                             stream->width, stream->height, file.frames[frame].t, rgb.data());
  binary = true;
  return true;
}

}  // namespace crisp::session
