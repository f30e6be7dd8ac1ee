#pragma once
// Durations in nanoseconds counted into log-linear bins (32 per power of two, about 3%
// resolution from 1 ns to 2^40 ns), so the loop can record every tick without the heap
// and report percentiles at the end. The exact maximum is kept besides.
#include <array>
#include <cstdint>

namespace crisp::loop {

class LatencyHistogram {
 public:
  void record(std::int64_t nanoseconds) noexcept;
  void clear() noexcept;

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max() const noexcept { return max_; }
  double mean() const noexcept;
  // Upper edge of the bin holding the q-quantile (q in [0, 1]), capped at the maximum;
  // 0 when empty.
  std::int64_t percentile(double q) const noexcept;

  struct Summary {
    double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0, mean_us = 0;
  };
  Summary summary() const noexcept;

 private:
  static constexpr int kSubBits = 5;  // 32 bins per octave
  static constexpr int kOctaves = 41;
  static constexpr int kBins = (kOctaves + 1) << kSubBits;
  static int binOf(std::uint64_t value) noexcept;
  static std::uint64_t upperEdge(int bin) noexcept;

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ = 0;
  double sum_ = 0.0;
};

}  // namespace crisp::loop
