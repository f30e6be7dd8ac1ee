#pragma once
// One robot per domain and namespace: `crisp run --dds` marks its joint_states writer with
// who it is (USER_DATA "crisp run on host H, pid P"), and before publishing looks for another
// publisher of joint_states there. Discovery has no end to wait for: the look lasts a fixed
// time (on loopback an existing participant answers within milliseconds), longer (up to 3 s
// more) while a participant has been seen whose endpoints have not come yet (a robot's
// SPDP arrives first, its writers later, on a loaded machine well after), and a robot found
// earlier ends it.
#include <optional>
#include <string>

#include "crisp/dds/participant.hpp"

namespace crisp::dds {

// "crisp run on host NAME, pid N": this process, as its writers describe it.
std::string thisInstance();

struct OtherPublisher {
  std::string who;  // its writer's USER_DATA, or a description of what is known
};

// Another participant's publisher of dds_topic, if discovery shows one within wait_s (or
// up to 3 s more for the endpoints of a participant already seen).
std::optional<OtherPublisher> findOtherPublisher(const Participant& participant,
                                                 const std::string& dds_topic, double wait_s);

}  // namespace crisp::dds
