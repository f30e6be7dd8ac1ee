#include "crisp/record/command_line_reader.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace crisp::record {

CommandLineReader::CommandLineReader(const std::string& path, CommandQueue& queue)
    : name_(path == "-" ? "stdin" : path), queue_(queue) {
  struct stat info {};
  if (path == "-") {
    fd_ = STDIN_FILENO;
  } else {
    if (stat(path.c_str(), &info) != 0)
      throw std::runtime_error("--commands " + path + ": " + std::strerror(errno));
    if (S_ISREG(info.st_mode)) {
      std::ifstream file(path);
      if (!file) throw std::runtime_error("--commands " + path + ": cannot read it");
      std::string line;
      std::vector<RecorderCommand> commands;
      while (std::getline(file, line)) takeLine(line, true, commands);
      queue_.push(commands);
      return;
    }
    // A named pipe: non-blocking, so that opening does not wait for a writer.
    fd_ = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) throw std::runtime_error("--commands " + path + ": " + std::strerror(errno));
    owns_fd_ = true;
  }
  if (fstat(fd_, &info) == 0) fifo_ = S_ISFIFO(info.st_mode) && path != "-";
}

CommandLineReader::~CommandLineReader() {
  stop();
  if (owns_fd_) close(fd_);
}

void CommandLineReader::takeLine(const std::string& line, bool strict,
                                 std::vector<RecorderCommand>& out) {
  ++line_number_;
  try {
    if (const auto command = parseCommandLine(line)) out.push_back(*command);
  } catch (const CommandError& e) {
    const std::string where = "--commands " + name_ + " line " + std::to_string(line_number_);
    if (strict) throw CommandError(where + ": " + e.what());
    std::cerr << "crisp: " << where << ": " << e.what() << " (ignored)\n";
  }
}

void CommandLineReader::start() {
  if (fd_ < 0 || thread_.joinable()) return;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-commands");
    readPipe();
  });
}

void CommandLineReader::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void CommandLineReader::readPipe() {
  std::string pending;
  char buffer[512];
  while (!stop_.load()) {
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, 100);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t got = read(fd_, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      std::cerr << "crisp: --commands " << name_ << ": " << std::strerror(errno) << "\n";
      break;
    }
    if (got == 0) {
      // A named pipe between writers (or before the first) reads as its end: wait for one.
      if (!fifo_) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    pending.append(buffer, static_cast<std::size_t>(got));
    std::vector<RecorderCommand> commands;
    for (std::size_t end; (end = pending.find('\n')) != std::string::npos;) {
      takeLine(pending.substr(0, end), false, commands);
      pending.erase(0, end + 1);
    }
    queue_.push(commands);
  }
  std::vector<RecorderCommand> last;
  if (!pending.empty()) takeLine(pending, false, last);
  queue_.push(last);
}

}  // namespace crisp::record
