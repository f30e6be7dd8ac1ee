#pragma once
// Drains the teleop bridge's ring of TeleopRecords on its own thread: into the recording
// CSV, and every keep_every-th record into memory for the plot.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "crisp/loop/spsc_ring.hpp"
#include "crisp/teleop/teleop_record.hpp"

namespace crisp::teleop {

class RecordWriter {
 public:
  // Creates the file and writes the header (path empty: no file); throws std::runtime_error
  // naming the file. keep_every > 0: kept() holds every keep_every-th record.
  // follower_gripper: the follower has a gripper (its columns in the header).
  RecordWriter(const std::string& path, int leader_dof, int follower_dof, bool follower_gripper,
               loop::SpscRing<TeleopRecord>& ring, int keep_every = 0);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  void start();
  // After the loops stopped: writes the rest, closes the file, returns the rows written.
  std::uint64_t finish();
  // After finish().
  const std::vector<TeleopRecord>& kept() const noexcept { return kept_; }

 private:
  void drain();
  std::string path_;
  loop::SpscRing<TeleopRecord>& ring_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool write_failed_ = false;
  int keep_every_ = 0;
  std::vector<TeleopRecord> kept_;
  std::uint64_t rows_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace crisp::teleop
