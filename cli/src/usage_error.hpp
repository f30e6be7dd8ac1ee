#pragma once
// How crisp's commands tell bad usage (exit code 2) from a failure while working (exit code
// 1). Without CLI11, so code that resolves robots outside the binary (the Python module)
// shares it.
#include <stdexcept>

namespace crisp::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

}  // namespace crisp::cli
