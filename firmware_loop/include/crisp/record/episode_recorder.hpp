#pragma once
// The recorder thread (crisp-record): takes every sample the loop put in its sample ring
// (ControlLoop::sampleRing, one tick per 1/fps), applies the commands that start, save and
// discard episodes at sample boundaries, and writes saved episodes to the EpisodeFile. The
// loop thread only pushes into the ring; buffering and HDF5 I/O happen here. A gap in the
// sample ticks (a full ring on a real-time loop) is counted as lost samples, and a failed
// write as a lost episode, both reported on stderr at once and in the summary.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/loop/spsc_ring.hpp"
#include "crisp/loop/tick_record.hpp"
#include "crisp/record/command_queue.hpp"
#include "crisp/record/control_stream.hpp"
#include "crisp/record/episode_file.hpp"
#include "crisp/record/frame_source.hpp"

namespace crisp::record {

struct RecorderConfig {
  double rate_hz = 1000.0;  // the loop's
  double fps = 30.0;
  // > 0: episodes start by themselves and are saved after this many seconds of loop time.
  double episode_length_s = 0.0;
  int episodes = 0;      // with episode_length_s: quit after this many saved (0: no limit)
  bool announce = true;  // one line on stderr per start, save, discard
  // The images of each sample (the file's layout has its streams); null: none.
  FrameSource* frames = nullptr;
  // The loop's every tick, stored with each demo (the file's layout has control); null: none.
  // Started and stopped with the recorder.
  ControlStream* control = nullptr;
};

struct LostEpisode {
  std::string demo;
  std::uint64_t samples = 0;
  std::string error;
};

struct RecordingSummary {
  std::string path;
  double fps = 0.0;
  int episodes_saved = 0;
  int episodes_discarded = 0;
  int episodes_unsaved_at_exit = 0;        // recording when the run ended: not saved
  std::vector<LostEpisode> episodes_lost;  // save failed
  std::uint64_t samples_expected = 0;      // in saved episodes: ticks spanned x fps
  std::uint64_t samples_written = 0;
  std::uint64_t samples_lost = 0;  // gaps in the sample ticks, whether recording or not
  std::string file_error;          // closing the file failed (the demos flushed before are there)
  std::vector<std::string> demos;  // names written, in order
  std::vector<std::uint64_t> demo_samples;
  std::uint64_t frames_failed = 0;  // samples whose images could not be captured (left black)
  // Per image stream (the file layout's order): samples in saved episodes marked stale.
  std::vector<std::uint64_t> stale_samples;
  std::uint64_t control_rows_written = 0;  // in saved demos
  std::uint64_t control_rows_lost = 0;     // gaps in the control stream's ticks, in the whole run
};

class EpisodeRecorder {
 public:
  // on_quit stops the run (the quit command, or --episodes reached); called on the recorder
  // thread. file, samples and commands must outlive the recorder.
  EpisodeRecorder(const RecorderConfig& config, EpisodeFile& file,
                  loop::SpscRing<loop::TickRecord>& samples, CommandQueue& commands,
                  std::function<void()> on_quit);
  ~EpisodeRecorder();
  EpisodeRecorder(const EpisodeRecorder&) = delete;
  EpisodeRecorder& operator=(const EpisodeRecorder&) = delete;

  void start();
  // After the loop has stopped: takes the samples left, ends an unsaved episode (discarded,
  // and counted), closes the file and returns what was recorded.
  RecordingSummary finish();

 private:
  void drain();
  void take(const loop::TickRecord& sample);
  void apply(const RecorderCommand& command);
  void captureFrames(const loop::TickRecord& sample);
  void save();
  void discard(const char* why);
  void quit();

  RecorderConfig config_;
  EpisodeFile& file_;
  loop::SpscRing<loop::TickRecord>& samples_;
  CommandQueue& commands_;
  std::function<void()> on_quit_;

  // Recorder-thread state.
  std::uint64_t next_sample_ = 0;            // index k of the sample expected next
  std::uint64_t sample_ = 0;                 // index of the sample being taken
  std::optional<std::uint64_t> hold_until_;  // a wait: no commands before this sample
  bool recording_ = false;
  bool quitting_ = false;
  std::uint64_t episode_first_ = 0;  // sample index where the episode started
  std::vector<loop::TickRecord> episode_;
  std::vector<std::vector<std::uint8_t>> episode_images_;  // per stream, the episode's frames
  std::vector<std::vector<double>> episode_image_times_;   // per stream, FrameInfo::t
  std::vector<std::vector<std::uint8_t>> episode_image_stale_;
  std::vector<std::uint8_t*> frame_pointers_;
  std::vector<FrameInfo> frame_infos_;
  void clearEpisode();
  std::vector<loop::TickRecord> control_rows_;  // a demo's, while it is written
  std::uint64_t auto_length_ = 0;               // samples per automatic episode
  RecordingSummary summary_;

  std::atomic<bool> stop_{false};
  std::thread thread_;
  bool finished_ = false;
};

}  // namespace crisp::record
