#pragma once
// The 1 kHz control stream of episodes (data/demo_N/control): every tick's record, from the loop's
// control ring (LoopConfig::control_capacity), drained on a thread of its own (crisp-control) so
// that the recorder's rendering and HDF5 writes never leave that ring full. It keeps the rows an
// episode may still need: those from keepFrom()'s tick on. A gap in the ticks (a full ring on a
// real-time loop) is counted as lost rows.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "crisp/loop/spsc_ring.hpp"
#include "crisp/loop/tick_record.hpp"

namespace crisp::record {

class ControlStream {
 public:
  // ring must outlive the stream; this is its only consumer.
  explicit ControlStream(loop::SpscRing<loop::TickRecord>& ring);
  ~ControlStream();
  ControlStream(const ControlStream&) = delete;
  ControlStream& operator=(const ControlStream&) = delete;

  void start();
  void stop();  // joins the thread and drains the ring once more (take() drains it too)

  // Rows of ticks before `tick` are not needed any more: dropped now and as they come.
  void keepFrom(std::uint64_t tick);
  // Appends the rows of ticks first..last (the ring drained first) to out and drops the rows up
  // to last. Returns how many of those ticks are missing (lost rows).
  std::uint64_t take(std::uint64_t first, std::uint64_t last, std::vector<loop::TickRecord>& out);
  // Ticks missing from the stream so far, whether in an episode or not.
  std::uint64_t rowsLost() const;

 private:
  void drainLocked();
  void dropBeforeLocked(std::uint64_t tick);

  loop::SpscRing<loop::TickRecord>& ring_;
  mutable std::mutex mutex_;  // the ring's consumer side and the rows (not the loop's thread)
  // rows_[first_..] are kept; the front is erased in one move when a take or keepFrom passes it
  // (a deque would allocate a block per record of this size).
  std::vector<loop::TickRecord> rows_;
  std::size_t first_ = 0;
  std::uint64_t keep_from_ = 0;
  std::uint64_t next_tick_ = 0;  // the tick expected next from the ring
  std::uint64_t lost_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::record
