#pragma once
// Real-time settings of the loop thread: SCHED_FIFO at a priority, all memory locked
// (mlockall), optionally pinned to one CPU. Where the system refuses, the report says what
// was refused and how to allow it; with kRequire the loop does not start.
#include <pthread.h>

#include <string>
#include <vector>

namespace crisp::loop {

enum class RealtimeMode { kOff, kTry, kRequire };

struct RealtimeOptions {
  RealtimeMode mode = RealtimeMode::kOff;
  int priority = 80;  // SCHED_FIFO priority, 1..99
  int cpu = -1;       // pin the loop thread to this CPU; < 0: no affinity
  bool lock_memory = true;
};

struct RealtimeReport {
  RealtimeMode mode = RealtimeMode::kOff;
  bool fifo = false;  // SCHED_FIFO granted
  int priority = 0;
  bool memory_locked = false;
  int cpu = -1;                       // CPU pinned to, -1 if none
  std::vector<std::string> problems;  // each: what was refused, why, how to fix it
  bool complete() const { return problems.empty(); }
};

// Locks memory (process-wide) when asked; call before creating the loop thread.
void lockMemory(const RealtimeOptions& options, RealtimeReport& report);
// Scheduling and affinity of a thread (the loop thread, before it starts ticking).
void applyThreadSettings(pthread_t thread, const RealtimeOptions& options, RealtimeReport& report);

}  // namespace crisp::loop
