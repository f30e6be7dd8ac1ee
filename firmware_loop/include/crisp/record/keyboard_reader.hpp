#pragma once
// Recorder commands from single keys on the terminal (r start, s save, d discard, q quit):
// /dev/tty in raw mode (no echo, no line editing; Ctrl-C still signals), restored on stop.
// Only for a foreground process whose stderr is a terminal, so that tests and pipelines
// never take over the terminal they were started from.
#include <termios.h>
#include <atomic>
#include <thread>

#include "crisp/record/command_queue.hpp"

namespace crisp::record {

class KeyboardReader {
 public:
  explicit KeyboardReader(CommandQueue& queue);
  ~KeyboardReader();
  KeyboardReader(const KeyboardReader&) = delete;
  KeyboardReader& operator=(const KeyboardReader&) = delete;

  static bool available();  // a foreground process on a terminal
  void start();             // raw mode and the reading thread; nothing without a terminal
  void stop();              // restores the terminal

 private:
  CommandQueue& queue_;
  int fd_ = -1;
  termios saved_{};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::record
