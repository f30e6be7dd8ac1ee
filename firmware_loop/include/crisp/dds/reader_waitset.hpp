#pragma once
// A waitset that wakes when any of its readers has a sample (a read condition per reader, any
// sample state): a subscriber thread waits on it with a timeout, takes what came, and looks
// at its stop flag. Owns its conditions; the readers must outlive it. Never throws: it runs
// on those threads, and if Cyclone refuses a waitset the thread takes at the timeout's pace.
#include <dds/dds.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "crisp/dds/participant.hpp"

namespace crisp::dds {

class ReaderWaitset {
 public:
  explicit ReaderWaitset(const Participant& participant);
  ~ReaderWaitset();
  ReaderWaitset(const ReaderWaitset&) = delete;
  ReaderWaitset& operator=(const ReaderWaitset&) = delete;

  void attach(std::initializer_list<dds_entity_t> readers);
  // Until a reader has a sample or timeout_ns has passed.
  void wait(std::int64_t timeout_ns) const;

 private:
  dds_entity_t waitset_ = 0;
  std::vector<dds_entity_t> conditions_;
};

}  // namespace crisp::dds
