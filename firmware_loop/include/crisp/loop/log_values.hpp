#pragma once
// The value a tick record gives a column of the log schema (crisp/log/log_schema.hpp): what the
// log CSV prints and an episode's control stream stores, from one table.
#include "crisp/log/log_schema.hpp"
#include "crisp/loop/tick_record.hpp"

namespace crisp::loop {

// joint: 0-based, for a per-joint column (ignored otherwise). flags and tick are integers
// (exact as doubles: flags has 32 bits, ticks stay below 2^53).
double logValue(const TickRecord& r, LogField field, int joint = 0) noexcept;

}  // namespace crisp::loop
