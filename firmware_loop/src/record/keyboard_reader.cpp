#include "crisp/record/keyboard_reader.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <unistd.h>

namespace crisp::record {

KeyboardReader::KeyboardReader(CommandQueue& queue) : queue_(queue) {}

KeyboardReader::~KeyboardReader() { stop(); }

bool KeyboardReader::available() {
  if (!isatty(STDERR_FILENO)) return false;
  const int fd = open("/dev/tty", O_RDONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool foreground = isatty(fd) && tcgetpgrp(fd) == getpgrp();
  close(fd);
  return foreground;
}

void KeyboardReader::start() {
  if (fd_ >= 0 || !available()) return;
  fd_ = open("/dev/tty", O_RDONLY | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) return;
  tcgetattr(fd_, &saved_);
  termios raw = saved_;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));  // ISIG stays: Ctrl-C still stops
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  tcsetattr(fd_, TCSANOW, &raw);
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-keys");
    while (!stop_.load()) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char key = 0;
      if (read(fd_, &key, 1) == 1)
        if (const auto command = commandForKey(key)) queue_.push(*command);
    }
  });
}

void KeyboardReader::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {
    tcsetattr(fd_, TCSANOW, &saved_);
    close(fd_);
    fd_ = -1;
  }
}

}  // namespace crisp::record
