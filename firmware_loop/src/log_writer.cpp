#include "crisp/loop/log_writer.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>
#include <pthread.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "crisp/loop/log_values.hpp"

namespace crisp::loop {
namespace {

// ",<value>" in the shortest form that reads back exactly; through a stack buffer, which is
// about three times faster than formatting into the string.
template <typename T>
void appendField(std::string& out, T value, bool comma) {
  char text[40];
  char* end = text;
  if (comma) *end++ = ',';
  end = fmt::format_to(end, FMT_COMPILE("{}"), value);
  out.append(text, end);
}

// The value of a column of the log schema (joint: 0-based, for per-joint columns); flags and
// tick as integers.
void appendValue(const TickRecord& r, LogField field, int joint, std::string& out, bool comma) {
  if (field == LogField::kFlags) return appendField(out, r.flags, comma);
  if (field == LogField::kTick) return appendField(out, r.tick, comma);
  if (field == LogField::kGripperGrasp) return appendField(out, r.gripper_grasp, comma);
  appendField(out, logValue(r, field, joint), comma);
}

}  // namespace

void appendLogRow(const TickRecord& r, int n, std::string& out, bool gripper) {
  bool comma = false;
  for (const LogColumn& column : kLogColumns) {
    if (column.gripper_only && !gripper) continue;
    for (int j = 0; j < (column.per_joint ? n : 1); ++j) {
      appendValue(r, column.field, j, out, comma);
      comma = true;
    }
  }
  out += '\n';
}

LogWriter::LogWriter(const std::string& path, int dof, bool gripper, SpscRing<TickRecord>& ring,
                     std::function<void()> on_failure)
    : path_(path), dof_(dof), gripper_(gripper), ring_(ring), on_failure_(std::move(on_failure)) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write the log " + path + ": " + std::strerror(errno));
  // Unbuffered: buffer_ is the buffer, and fwrite's count is then what the file took.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  const std::vector<std::string> columns = logColumnNames(dof, gripper);
  for (std::size_t i = 0; i < columns.size(); ++i) buffer_ += (i ? "," : "") + columns[i];
  buffer_ += "\n";
  // The header now, on the caller's thread: a log that takes nothing (/dev/full, a full disk)
  // faults the loop before its first tick, however short a --fast run is.
  flush();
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
  while (ring_.pop(record)) {
    appendLogRow(record, dof_, buffer_, gripper_);
    if (buffer_.size() > (1u << 20)) flush();
  }
  flush();
}

void LogWriter::flush() {
  if (file_ == nullptr || buffer_.empty()) return;
  if (write_failed_) {  // a log with a hole in it would pass for complete: stop at the failure
    buffer_.clear();
    return;
  }
  // Written at once, so that a full disk shows within a drain (a few ms), not at the end.
  const std::size_t written = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
  if (written != buffer_.size()) markFailed(errno);
  // A row counts when its whole line is in the file; the header is not a row.
  auto lines = static_cast<std::uint64_t>(
      std::count(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(written), '\n'));
  if (!header_written_ && lines > 0) {
    header_written_ = true;
    --lines;
  }
  rows_.fetch_add(lines, std::memory_order_relaxed);
  buffer_.clear();
}

void LogWriter::markFailed(int error) {
  if (write_failed_) return;
  write_failed_ = true;
  write_errno_ = error;
  failed_.store(true, std::memory_order_release);
  if (on_failure_) on_failure_();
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
