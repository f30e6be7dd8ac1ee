#pragma once
// Which ticks are samples at a lower rate (an episode recorder at 30 fps over a 1 kHz loop):
// sample k is the tick nearest to k / fps seconds. The loop and the recorder both count
// from it, so a missing sample shows as a gap in the ticks.
#include <cmath>
#include <cstdint>

namespace crisp::loop {

inline std::uint64_t sampleTick(std::uint64_t k, double rate_hz, double fps) noexcept {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * rate_hz / fps));
}

}  // namespace crisp::loop
