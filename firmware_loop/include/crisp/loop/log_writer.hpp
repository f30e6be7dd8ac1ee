#pragma once
// Drains the loop's log ring into the log CSV on its own thread (crisp-log): header row,
// then one row per TickRecord, in the columns of crisp/log/log_schema.hpp.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "crisp/log/log_schema.hpp"
#include "crisp/loop/spsc_ring.hpp"
#include "crisp/loop/tick_record.hpp"

namespace crisp::loop {

// Appends one CSV row (with its newline), the columns of kLogColumns in order (the
// gripper's with `gripper` only); numbers in their shortest exact form.
void appendLogRow(const TickRecord& record, int dof, std::string& out, bool gripper = false);

class LogWriter {
 public:
  // Creates the file and writes the header (with the gripper's columns when `gripper`, the
  // robot has one); throws std::runtime_error naming the file.
  // on_failure, if given, is called once at the first refused write (here, if the header is
  // refused; later, on the writer's thread),
  // so that a loop running as fast as it can faults at once (a supervisor that looks every
  // few tens of milliseconds may look after the run ended).
  LogWriter(const std::string& path, int dof, bool gripper, SpscRing<TickRecord>& ring,
            std::function<void()> on_failure = {});
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void start();
  // Call after the loop has stopped pushing: writes what is left, closes the file and
  // returns the number of rows. Throws if the disk refused a write.
  std::uint64_t finish();
  // Rows whose whole line reached the file (not those lost in a failed write).
  std::uint64_t rows() const noexcept { return rows_.load(std::memory_order_relaxed); }
  // True from the first write the disk refused (full, I/O error), while the writer runs:
  // `crisp run` then puts the loop into its safe state (kLogWriteFailed).
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  // "writing the log PATH failed: No space left on device"; valid once failed() is true.
  std::string error() const;
  const std::string& path() const noexcept { return path_; }

 private:
  void drain();
  void flush();
  void markFailed(int error);

  std::string path_;
  int dof_;
  bool gripper_;
  SpscRing<TickRecord>& ring_;
  std::function<void()> on_failure_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool header_written_ = false;
  bool write_failed_ = false;
  int write_errno_ = 0;  // of the first failed write, before failed_ is set
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> rows_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::loop
