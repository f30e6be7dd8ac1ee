#pragma once
// Configuration and start-up failures of the CAN backend (never thrown in the tick).
#include <stdexcept>

namespace crisp::can {

class CanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace crisp::can
