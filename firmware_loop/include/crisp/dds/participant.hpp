#pragma once
// One DDS domain participant configured by a DdsConfig (owns its Cyclone entity).
#include <dds/dds.h>

#include <string>

#include "crisp/dds/dds_config.hpp"

namespace crisp::dds {

class Participant {
 public:
  // Throws std::runtime_error when Cyclone refuses the configuration or the domain.
  explicit Participant(const DdsConfig& config);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t entity() const noexcept { return participant_; }
  const DdsConfig& config() const noexcept { return config_; }
  std::string topic(const std::string& name) const { return topicName(config_.ns, name); }

 private:
  DdsConfig config_;
  dds_entity_t participant_ = 0;
};

// Cyclone's message for a negative return code.
std::string ddsError(dds_return_t code);

}  // namespace crisp::dds
