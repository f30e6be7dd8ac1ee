#pragma once
// One frame of the live view: the loop's newest TickRecord as a line of JSON for the page
// (crisp-run(1), VIEW). The view samples the state mailbox at its frame rate, not every
// tick, so what needs consecutive ticks comes from consecutive frames: the torque rate is
// the mean rate since the previous frame (Nm/s), not one tick's step.
#include <cstdint>
#include <string>

#include "crisp/loop/tick_record.hpp"

namespace crisp::view {

class ViewFrame {
 public:
  // A "state" message: ticks is the number of ticks published so far (latestState's count).
  const std::string& format(const loop::TickRecord& record, std::uint64_t ticks);

 private:
  std::string text_;
  loop::TickRecord previous_{};
  bool has_previous_ = false;
};

}  // namespace crisp::view
