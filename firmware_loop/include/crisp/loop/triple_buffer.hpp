#pragma once
// A latest-value mailbox between one writer thread and one reader thread, wait-free on
// both sides: three slots, the writer fills its own, then swaps it with the shared middle
// slot; the reader swaps the middle slot with its own when something new is there.
// Neither side ever sees a slot the other is touching, so a torn read is impossible for
// any T (Eigen types included), and neither side ever waits: the reader is the 1 kHz loop.
#include <array>
#include <atomic>
#include <cstdint>
#include <utility>

namespace crisp::loop {

template <typename T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) { slots_.fill(initial); }
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // Writer side. Fill back(), then publish(); or write(value) for both.
  T& back() noexcept { return slots_[back_]; }
  void publish() noexcept {
    // acq_rel: our writes to the slot are released to the reader, and the slot we get
    // back (the reader may have just released it) is acquired before we overwrite it.
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndex;
    ++published_;
  }
  void write(const T& value) noexcept(noexcept(std::declval<T&>() = value)) {
    back() = value;
    publish();
  }
  // Writer-side count of publish() calls.
  std::uint64_t published() const noexcept { return published_; }

  // Reader side. Takes the newest published value if there is one; true when it did.
  bool update() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndex;
    return true;
  }
  // The value taken by the last update() (the initial value before any).
  const T& read() const noexcept { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;

  std::array<T, 3> slots_{};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // writer-owned
  std::uint64_t published_ = 0;         // writer-owned
  alignas(64) std::uint8_t front_ = 2;  // reader-owned
};

}  // namespace crisp::loop
