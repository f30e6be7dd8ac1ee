#include "crisp/loop/log_writer.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <pthread.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace crisp::loop {
std::vector<std::string> logColumns(int dof) {
  std::vector<std::string> columns = {"t"};
  for (const char* prefix : {"q", "qd", "tau", "tau_cmd"})
    for (int i = 1; i <= dof; ++i) columns.push_back(std::string(prefix) + std::to_string(i));
  for (const char* pose : {"target_", "ee_"})
    for (const char* axis : {"x", "y", "z", "qx", "qy", "qz", "qw"})
      columns.push_back(std::string(pose) + axis);
  for (const char* axis : {"e_x", "e_y", "e_z", "e_rx", "e_ry", "e_rz"}) columns.push_back(axis);
  for (const char* name :
       {"position_error", "rotation_error", "flags", "tick", "wakeup_latency_us", "compute_us"})
    columns.push_back(name);
  return columns;
}

namespace {

// ",<value>" in the shortest form that reads back exactly; through a stack buffer, which is
// about three times faster than formatting into the string.
template <typename T>
void appendField(std::string& out, T value, bool comma = true) {
  char text[40];
  char* end = text;
  if (comma) *end++ = ',';
  end = fmt::format_to(end, FMT_COMPILE("{}"), value);
  out.append(text, end);
}

}  // namespace

void appendLogRow(const TickRecord& r, int n, std::string& out) {
  appendField(out, r.t, false);
  for (const double* values : {r.q, r.qd, r.tau, r.tau_cmd})
    for (int i = 0; i < n; ++i) appendField(out, values[i]);
  for (int i = 0; i < 3; ++i) appendField(out, r.target_position[i]);
  for (int i = 0; i < 4; ++i) appendField(out, r.target_quaternion[i]);
  for (int i = 0; i < 3; ++i) appendField(out, r.ee_position[i]);
  for (int i = 0; i < 4; ++i) appendField(out, r.ee_quaternion[i]);
  for (int i = 0; i < 6; ++i) appendField(out, r.pose_error[i]);
  appendField(out, r.position_error);
  appendField(out, r.rotation_error);
  appendField(out, r.flags);
  appendField(out, r.tick);
  appendField(out, r.wakeup_latency_us);
  appendField(out, r.compute_us);
  out += '\n';
}

LogWriter::LogWriter(const std::string& path, int dof, SpscRing<TickRecord>& ring)
    : path_(path), dof_(dof), ring_(ring) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write the log " + path + ": " + std::strerror(errno));
  const std::vector<std::string> columns = logColumns(dof);
  for (std::size_t i = 0; i < columns.size(); ++i) buffer_ += (i ? "," : "") + columns[i];
  buffer_ += "\n";
  buffer_.reserve(1 << 20);
}

LogWriter::~LogWriter() {
  try {
    finish();
  } catch (...) {
  }
}

void LogWriter::start() {
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-log");
    while (!stop_.load(std::memory_order_acquire)) {
      const std::uint64_t before = rows();
      drain();
      if (rows() == before) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    drain();
  });
}

void LogWriter::drain() {
  TickRecord record;
  std::uint64_t count = 0;
  while (ring_.pop(record)) {
    appendLogRow(record, dof_, buffer_);
    ++count;
    if (buffer_.size() > (1u << 20)) flush();
  }
  flush();
  rows_.fetch_add(count, std::memory_order_relaxed);
}

void LogWriter::flush() {
  if (file_ == nullptr || buffer_.empty()) return;
  if (write_failed_) {  // a log with a hole in it would pass for complete: stop at the failure
    buffer_.clear();
    return;
  }
  // Flushed at once, so that a full disk shows within a drain (a few ms), not at the end.
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() ||
      std::fflush(file_) != 0)
    markFailed(errno);
  buffer_.clear();
}

void LogWriter::markFailed(int error) {
  if (write_failed_) return;
  write_failed_ = true;
  write_errno_ = error;
  failed_.store(true, std::memory_order_release);
}

std::string LogWriter::error() const {
  if (!failed()) return {};
  return "writing the log " + path_ + " failed: " + std::strerror(write_errno_);
}

std::uint64_t LogWriter::finish() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (file_ != nullptr) {
    drain();  // also when start() was never called
    if (std::fclose(file_) != 0) markFailed(errno);
    file_ = nullptr;
    if (write_failed_) throw std::runtime_error(error());
  }
  return rows();
}

}  // namespace crisp::loop
