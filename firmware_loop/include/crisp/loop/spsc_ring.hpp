#pragma once
// A bounded single-producer single-consumer queue: the 1 kHz loop pushes one record per
// tick, a writer thread drains them to disk. A push into a full ring is dropped and
// counted, never waited for: the loop must not block on I/O.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crisp::loop {

template <typename T>
class SpscRing {
 public:
  // capacity: a power of two; the storage is allocated here, never afterwards.
  explicit SpscRing(std::size_t capacity) : slots_(capacity), mask_(capacity - 1) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0)
      throw std::invalid_argument("SpscRing capacity must be a power of two >= 2, got " +
                                  std::to_string(capacity));
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  std::size_t capacity() const noexcept { return slots_.size(); }

  // Producer side. False (and one more drop counted) when the ring is full.
  bool push(const T& value) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ >= slots_.size()) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ >= slots_.size()) {
        drops_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  // True when a push would be dropped now (producer side).
  bool full() const noexcept {
    return head_.load(std::memory_order_relaxed) - tail_.load(std::memory_order_acquire) >=
           slots_.size();
  }

  // Producer side: pushed and not yet taken.
  std::size_t queued() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_relaxed) -
                                    tail_.load(std::memory_order_acquire));
  }

  // Consumer side. False when empty.
  bool pop(T& out) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  // Either side.
  std::uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }

 private:
  std::vector<T> slots_;
  const std::size_t mask_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next slot to write
  std::uint64_t tail_cache_ = 0;                    // producer's view of tail_
  std::atomic<std::uint64_t> drops_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next slot to read
  std::uint64_t head_cache_ = 0;                    // consumer's view of head_
};

}  // namespace crisp::loop
