#include "crisp/dds/reader_waitset.hpp"

#include <chrono>
#include <thread>

namespace crisp::dds {

ReaderWaitset::ReaderWaitset(const Participant& participant)
    : waitset_(dds_create_waitset(participant.entity())) {}

ReaderWaitset::~ReaderWaitset() {
  for (dds_entity_t condition : conditions_) dds_delete(condition);
  if (waitset_ > 0) dds_delete(waitset_);
}

void ReaderWaitset::attach(std::initializer_list<dds_entity_t> readers) {
  if (waitset_ <= 0) return;
  for (dds_entity_t reader : readers) {
    const dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (condition <= 0) continue;  // that reader is then taken from at every timeout
    conditions_.push_back(condition);
    dds_waitset_attach(waitset_, condition, condition);
  }
}

void ReaderWaitset::wait(std::int64_t timeout_ns) const {
  // Without a waitset (Cyclone refused one) the thread still takes at the timeout's pace
  // rather than spinning.
  if (waitset_ <= 0 || dds_waitset_wait(waitset_, nullptr, 0, timeout_ns) < 0)
    std::this_thread::sleep_for(std::chrono::nanoseconds(timeout_ns));
}

}  // namespace crisp::dds
