#include "crisp/teleop/record_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace crisp::teleop {

RecordWriter::RecordWriter(const std::string& path, int leader_dof, int follower_dof,
                           bool follower_gripper, loop::SpscRing<TeleopRecord>& ring,
                           int keep_every)
    : path_(path), ring_(ring), keep_every_(keep_every) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr)
    throw std::runtime_error("cannot write the recording " + path + ": " + std::strerror(errno));
  std::string header;
  for (const std::string& column : recordColumns(leader_dof, follower_dof, follower_gripper))
    header += (header.empty() ? "" : ",") + column;
  header += "\n";
  write_failed_ = std::fputs(header.c_str(), file_) < 0;
}

RecordWriter::~RecordWriter() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (file_ != nullptr) std::fclose(file_);
}

void RecordWriter::start() {
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

void RecordWriter::drain() {
  TeleopRecord record;
  while (ring_.pop(record)) {
    if (keep_every_ > 0 && rows_ % static_cast<std::uint64_t>(keep_every_) == 0)
      kept_.push_back(record);
    ++rows_;
    if (file_ == nullptr) continue;
    appendRecordRow(record, buffer_);
    if (buffer_.size() > (1u << 16)) {
      write_failed_ |= std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size();
      buffer_.clear();
    }
  }
}

std::uint64_t RecordWriter::finish() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  drain();
  if (file_ == nullptr) return rows_;
  write_failed_ |= std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size();
  buffer_.clear();
  write_failed_ |= std::fclose(file_) != 0;
  file_ = nullptr;
  if (write_failed_) throw std::runtime_error("writing the recording " + path_ + " failed");
  return rows_;
}

}  // namespace crisp::teleop
