#pragma once
// Recorder commands from the reader threads (terminal keys, a command pipe) to the recorder
// thread. None of these threads is the real-time loop, so a mutex is fine here.
#include <deque>
#include <mutex>
#include <vector>

#include "crisp/record/recorder_command.hpp"

namespace crisp::record {

class CommandQueue {
 public:
  void push(const RecorderCommand& command) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back(command);
  }
  // All at once: the recorder sees the lines of one read together (a wait and what follows).
  void push(const std::vector<RecorderCommand>& commands) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.insert(commands_.end(), commands.begin(), commands.end());
  }
  bool pop(RecorderCommand& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (commands_.empty()) return false;
    out = commands_.front();
    commands_.pop_front();
    return true;
  }

 private:
  std::mutex mutex_;
  std::deque<RecorderCommand> commands_;
};

}  // namespace crisp::record
