#pragma once
// A latest-value mailbox with one writer and any number of readers (a sequence lock).
// The writer never waits; a reader retries while a write is in flight. Used where the
// 1 kHz loop is the writer (its state out), so only non-real-time readers ever retry.
//
// The payload is copied word by word through atomics: with release stores and acquire
// loads per word, a reader that saw any word of write k also sees the odd sequence that
// began write k, so it retries instead of returning a mix. No plain memory is shared,
// hence no data race under the C++ memory model (and nothing for ThreadSanitizer to see).
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace crisp::loop {

template <typename T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock copies T as raw words");

 public:
  Seqlock() { store(T{}); }
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  // Writer side (one thread).
  void store(const T& value) noexcept {
    Words words{};
    std::memcpy(words.data(), &value, sizeof(T));
    const std::uint64_t sequence = sequence_.load(std::memory_order_relaxed);
    sequence_.store(sequence + 1, std::memory_order_relaxed);  // odd: write in flight
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_release);
    sequence_.store(sequence + 2, std::memory_order_release);
  }

  // Reader side: a consistent copy of the newest value, retrying while a write is in
  // flight. Returns the number of values stored so far (0: only the initial value).
  std::uint64_t load(T& out) const noexcept {
    Words words{};
    for (;;) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if ((before & 1) == 0) {
        for (std::size_t i = 0; i < kWords; ++i)
          words[i] = words_[i].load(std::memory_order_acquire);
        if (sequence_.load(std::memory_order_relaxed) == before) {
          std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));
          return before / 2 - 1;  // the constructor's store counts as none
        }
      }
      pause();
    }
  }

  // One attempt, for readers that must not spin: false if a write was in flight.
  bool tryLoad(T& out) const noexcept {
    Words words{};
    const std::uint64_t before = sequence_.load(std::memory_order_acquire);
    if (before & 1) return false;
    for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_acquire);
    if (sequence_.load(std::memory_order_relaxed) != before) return false;
    std::memcpy(static_cast<void*>(&out), words.data(), sizeof(T));
    return true;
  }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  using Words = std::array<std::uint64_t, kWords>;

  static void pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  alignas(64) std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace crisp::loop
