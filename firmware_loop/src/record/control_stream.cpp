#include "crisp/record/control_stream.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>

namespace crisp::record {

ControlStream::ControlStream(loop::SpscRing<loop::TickRecord>& ring) : ring_(ring) {}

ControlStream::~ControlStream() { stop(); }

void ControlStream::start() {
  stop_.store(false, std::memory_order_release);
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "crisp-control");
    while (!stop_.load(std::memory_order_acquire)) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        drainLocked();
      }
      // 2 ms holds two rows at 1 kHz: the ring (seconds of them) is never near full.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
}

void ControlStream::stop() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  drainLocked();
}

void ControlStream::drainLocked() {
  loop::TickRecord row;
  while (ring_.pop(row)) {
    if (row.tick > next_tick_) lost_ += row.tick - next_tick_;
    if (row.tick >= next_tick_) next_tick_ = row.tick + 1;
    if (row.tick >= keep_from_) rows_.push_back(row);
  }
}

void ControlStream::dropBeforeLocked(std::uint64_t tick) {
  while (first_ < rows_.size() && rows_[first_].tick < tick) ++first_;
  if (first_ == rows_.size()) {
    rows_.clear();  // keeps its capacity: the next episode's rows need no new memory
    first_ = 0;
  } else if (first_ > rows_.size() / 2) {
    rows_.erase(rows_.begin(), rows_.begin() + static_cast<std::ptrdiff_t>(first_));
    first_ = 0;
  }
}

void ControlStream::keepFrom(std::uint64_t tick) {
  std::lock_guard<std::mutex> lock(mutex_);
  keep_from_ = tick;
  dropBeforeLocked(tick);
}

std::uint64_t ControlStream::take(std::uint64_t first, std::uint64_t last,
                                  std::vector<loop::TickRecord>& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  drainLocked();
  std::uint64_t found = 0;
  for (std::size_t i = first_; i < rows_.size() && rows_[i].tick <= last; ++i)
    if (rows_[i].tick >= first) {
      out.push_back(rows_[i]);
      ++found;
    }
  if (last + 1 > keep_from_) keep_from_ = last + 1;
  dropBeforeLocked(keep_from_);
  return last >= first ? last - first + 1 - found : 0;
}

std::uint64_t ControlStream::rowsLost() const {
  std::lock_guard<std::mutex> lock(mutex_);
  // A push dropped after the last row drained shows in the ring's count, not yet as a gap.
  return std::max<std::uint64_t>(lost_, ring_.drops());
}

}  // namespace crisp::record
