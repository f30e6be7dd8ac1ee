#pragma once
// Recorder commands as lines (recorder_command.hpp) from a file, a named pipe or stdin ("-").
// A regular file is read whole and checked before the run starts (a bad line is an error
// naming the file and line); a pipe is read on its own thread while the run goes on, and a
// bad line there is reported and skipped: the arm is being controlled, a typo must not stop it.
#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "crisp/record/command_queue.hpp"

namespace crisp::record {

class CommandLineReader {
 public:
  // Throws CommandError (a bad line in a file) or std::runtime_error (cannot open), naming
  // the source.
  CommandLineReader(const std::string& path, CommandQueue& queue);
  ~CommandLineReader();
  CommandLineReader(const CommandLineReader&) = delete;
  CommandLineReader& operator=(const CommandLineReader&) = delete;

  void start();  // a pipe: starts the reading thread (a file was read already)
  void stop();
  const std::string& name() const noexcept { return name_; }

 private:
  void readPipe();
  void takeLine(const std::string& line, bool strict, std::vector<RecorderCommand>& out);

  std::string name_;
  CommandQueue& queue_;
  int fd_ = -1;
  bool owns_fd_ = false;
  bool fifo_ = false;
  int line_number_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::record
