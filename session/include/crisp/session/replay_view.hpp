#pragma once
// crisp view FILE (crisp-view(1)): a run's log CSV or one demo of an episode file, read back
// and served to the live view's page as a replay (the page plays it, with play/pause and a
// time slider). The frames are the file's rows sampled at the view's frame rate (a log's
// 1 kHz rows) or its samples (an episode's, at their fps), formatted as the live view's
// state messages, so the page shows a replay as it shows a run.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crisp/loop/tick_record.hpp"
#include "crisp/record/frame_source.hpp"

namespace crisp::session {

struct ReplayFile {
  std::string path;
  std::string kind;   // "log" or "episode"
  std::string robot;  // as the file names it (an episode's env_args); empty: a log names none
  std::string demo;   // an episode's demo
  std::vector<std::string> demos;
  int dof = 0;
  std::uint64_t rows = 0;  // rows of the log, samples of the demo
  bool object = false;     // the demo has the scene's object (obs/object_pose)
  std::vector<record::ImageStream> images;
  std::vector<loop::TickRecord> frames;  // what the page plays
};

// An HDF5 file is an episode file, anything else is taken for a log. frame_rate_hz: a log's
// rows are sampled at it (and its last row kept). Throws std::runtime_error naming the file
// and the line, column, dataset or attribute (loop::LogReadError, record::EpisodeReadError).
ReplayFile loadReplay(const std::string& path, const std::string& demo, double frame_rate_hz);

// The scene's "replay": what the page says of the file.
nlohmann::json replayDescription(const ReplayFile& file);

// The frames as messages for the page: {"type": "replay", "first": K, "count": N,
// "frames": [state, ...]} in batches (a page takes one at a time), the last with "last": true.
std::vector<std::string> replayMessages(const ReplayFile& file);

// A page's {"type": "image", "camera": NAME, "frame": K}: the demo's frame K of that camera as
// a binary message (view_cameras.hpp's cameraImageMessage), or a text {"type": "reply", "ok":
// false, "error": ...} naming what is wrong. False for any other message.
bool answerImageRequest(const ReplayFile& file, const std::string& message, std::string& reply,
                        bool& binary);

}  // namespace crisp::session
