#include "crisp/record/episode_recorder.hpp"

#include <fmt/core.h>
#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "crisp/loop/sample_clock.hpp"

namespace crisp::record {

EpisodeRecorder::EpisodeRecorder(const RecorderConfig& config, EpisodeFile& file,
                                 loop::SpscRing<loop::TickRecord>& samples, CommandQueue& commands,
                                 std::function<void()> on_quit)
    : config_(config),
      file_(file),
      samples_(samples),
      commands_(commands),
      on_quit_(std::move(on_quit)) {
  if (config.episode_length_s > 0.0)
    auto_length_ = std::max<std::uint64_t>(
        1, static_cast<std::uint64_t>(std::llround(config.episode_length_s * config.fps)));
  summary_.path = file.path();
  summary_.fps = config.fps;
  if (config.frames != nullptr) summary_.stale_samples.assign(config.frames->streams().size(), 0);
}

void EpisodeRecorder::clearEpisode() {
  episode_.clear();
  episode_images_.clear();
  episode_image_times_.clear();
  episode_image_stale_.clear();
}

EpisodeRecorder::~EpisodeRecorder() {
  try {
    finish();
  } catch (...) {
  }
}

void EpisodeRecorder::start() {
  if (config_.control != nullptr) config_.control->start();
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-record");
    while (!stop_.load(std::memory_order_acquire)) {
      const std::uint64_t before = next_sample_;
      drain();
      if (next_sample_ == before) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (config_.frames != nullptr) config_.frames->release();  // finish() may render next
  });
}

void EpisodeRecorder::drain() {
  loop::TickRecord sample;
  while (samples_.pop(sample)) take(sample);
}

void EpisodeRecorder::take(const loop::TickRecord& sample) {
  // Which sample this is, from its tick: a skipped index is a sample the ring dropped.
  std::uint64_t k = next_sample_;
  while (loop::sampleTick(k, config_.rate_hz, config_.fps) < sample.tick) ++k;
  if (k > next_sample_) {
    const std::uint64_t lost = k - next_sample_;
    summary_.samples_lost += lost;
    fmt::print(stderr,
               "crisp: recording: {} samples lost before t = {:.3f} s (the sample ring was full)\n",
               lost, sample.t);
  }
  sample_ = k;
  next_sample_ = k + 1;
  if (quitting_) return;

  RecorderCommand command;
  while (!(hold_until_ && sample_ < *hold_until_) && commands_.pop(command)) {
    hold_until_.reset();
    apply(command);
    if (quitting_) return;
  }
  if (hold_until_ && sample_ >= *hold_until_) hold_until_.reset();

  const auto finished = [this] {
    return config_.episodes > 0 &&
           summary_.episodes_saved + static_cast<int>(summary_.episodes_lost.size()) >=
               config_.episodes;
  };
  if (!recording_ && auto_length_ > 0 && !finished()) apply({CommandKind::kStart});
  if (!recording_) {
    if (config_.frames != nullptr) config_.frames->pass(sample);
    // The next episode starts at a later sample: the control rows up to this one are not needed.
    if (config_.control != nullptr) config_.control->keepFrom(sample.tick + 1);
    return;
  }
  episode_.push_back(sample);
  captureFrames(sample);
  // An automatic episode spans its length in sample times, whether or not one went missing.
  if (auto_length_ > 0 && sample_ + 1 - episode_first_ >= auto_length_) {
    // The last of --episodes stops the run before it is written (saved or lost, it is the
    // last): a free-running loop does not run on while the demo's frames and rows are written.
    const bool last =
        config_.episodes > 0 &&
        summary_.episodes_saved + static_cast<int>(summary_.episodes_lost.size()) + 1 >=
            config_.episodes;
    if (last) quit();
    ++sample_;  // the episode ends after this sample
    save();
    --sample_;
  }
}

void EpisodeRecorder::apply(const RecorderCommand& command) {
  switch (command.kind) {
    case CommandKind::kStart:
      if (recording_) {
        if (config_.announce) fmt::print(stderr, "crisp: recording: already recording\n");
        return;
      }
      recording_ = true;
      episode_first_ = sample_;
      clearEpisode();
      if (config_.announce)
        fmt::print(stderr, "crisp: recording: episode started at t = {:.3f} s\n",
                   static_cast<double>(loop::sampleTick(sample_, config_.rate_hz, config_.fps)) /
                       config_.rate_hz);
      return;
    case CommandKind::kSave:
      save();
      return;
    case CommandKind::kDiscard:
      discard("discarded");
      return;
    case CommandKind::kQuit:
      quit();
      return;
    case CommandKind::kWait:
      hold_until_ =
          sample_ + static_cast<std::uint64_t>(std::llround(command.seconds * config_.fps));
      return;
  }
}

void EpisodeRecorder::captureFrames(const loop::TickRecord& sample) {
  if (config_.frames == nullptr) return;
  const std::vector<ImageStream>& streams = config_.frames->streams();
  episode_images_.resize(streams.size());
  episode_image_times_.resize(streams.size());
  episode_image_stale_.resize(streams.size());
  frame_pointers_.resize(streams.size());
  frame_infos_.assign(streams.size(), FrameInfo{sample.t, false});
  for (std::size_t i = 0; i < streams.size(); ++i) {
    std::vector<std::uint8_t>& frames = episode_images_[i];
    frames.resize(frames.size() + streams[i].bytes());
    frame_pointers_[i] = frames.data() + frames.size() - streams[i].bytes();
  }
  if (!config_.frames->capture(sample, frame_pointers_.data(), frame_infos_.data())) {
    if (summary_.frames_failed++ == 0)
      fmt::print(stderr, "crisp: recording: error: the cameras could not render t = {:.3f} s\n",
                 sample.t);
    for (std::size_t i = 0; i < streams.size(); ++i)
      std::fill(frame_pointers_[i], frame_pointers_[i] + streams[i].bytes(), 0);
  }
  for (std::size_t i = 0; i < streams.size(); ++i) {
    episode_image_times_[i].push_back(frame_infos_[i].t);
    episode_image_stale_[i].push_back(frame_infos_[i].stale ? 1 : 0);
  }
}

void EpisodeRecorder::save() {
  if (!recording_) {
    if (config_.announce) fmt::print(stderr, "crisp: recording: no episode to save\n");
    return;
  }
  if (episode_.empty()) {
    discard("empty, not saved");
    return;
  }
  recording_ = false;
  // The samples the episode should hold: every index from its start to the save.
  const std::uint64_t expected = sample_ - episode_first_;
  const std::string name = file_.nextDemoName();
  control_rows_.clear();
  std::uint64_t control_lost = 0;
  if (config_.control != nullptr)
    control_lost =
        config_.control->take(episode_.front().tick, episode_.back().tick, control_rows_);
  try {
    const std::string demo = file_.writeDemo(episode_, expected, config_.fps, episode_images_,
                                             episode_image_times_, episode_image_stale_,
                                             control_rows_, control_lost);
    summary_.control_rows_written += control_rows_.size();
    for (std::size_t i = 0; i < episode_image_stale_.size() && i < summary_.stale_samples.size();
         ++i)
      summary_.stale_samples[i] += static_cast<std::uint64_t>(
          std::count(episode_image_stale_[i].begin(), episode_image_stale_[i].end(), 1));
    ++summary_.episodes_saved;
    summary_.samples_expected += expected;
    summary_.samples_written += episode_.size();
    summary_.demos.push_back(demo);
    summary_.demo_samples.push_back(episode_.size());
    if (config_.announce)
      fmt::print(stderr, "crisp: recording: saved {} ({} samples, {:.2f} s)\n", demo,
                 episode_.size(), static_cast<double>(episode_.size()) / config_.fps);
  } catch (const std::exception& e) {
    summary_.episodes_lost.push_back({name, episode_.size(), e.what()});
    fmt::print(stderr, "crisp: recording: error: {}; the episode ({} samples) is lost\n", e.what(),
               episode_.size());
  }
  clearEpisode();
  control_rows_.clear();
}

void EpisodeRecorder::discard(const char* why) {
  if (!recording_) {
    if (config_.announce) fmt::print(stderr, "crisp: recording: no episode to discard\n");
    return;
  }
  recording_ = false;
  ++summary_.episodes_discarded;
  if (config_.announce)
    fmt::print(stderr, "crisp: recording: episode {} ({} samples)\n", why, episode_.size());
  clearEpisode();
}

void EpisodeRecorder::quit() {
  quitting_ = true;
  if (on_quit_) on_quit_();
}

RecordingSummary EpisodeRecorder::finish() {
  if (finished_) return summary_;
  finished_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  drain();
  if (config_.control != nullptr) {
    config_.control->stop();
    summary_.control_rows_lost = config_.control->rowsLost();
    if (summary_.control_rows_lost > 0)
      fmt::print(stderr, "crisp: recording: {} control rows lost (the control ring was full)\n",
                 summary_.control_rows_lost);
  }
  if (recording_) {
    recording_ = false;
    ++summary_.episodes_unsaved_at_exit;
    fmt::print(stderr,
               "crisp: recording: the run ended during an episode ({} samples): not saved\n",
               episode_.size());
    clearEpisode();
  }
  try {
    file_.close();
  } catch (const std::exception& e) {
    summary_.file_error = e.what();
    fmt::print(stderr, "crisp: recording: error: {}\n", e.what());
  }
  return summary_;
}

}  // namespace crisp::record
