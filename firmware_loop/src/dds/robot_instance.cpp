#include "crisp/dds/robot_instance.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <vector>

#include "discovery_samples.hpp"

namespace crisp::dds {

std::string thisInstance() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "?");
  return "crisp run on host " + std::string(host) + ", pid " + std::to_string(getpid());
}

namespace {

bool sameGuid(const dds_guid_t& a, const dds_guid_t& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// What discovery has shown so far of the others: their participants (SPDP comes first) and
// the participants whose endpoints have come (SEDP, which on a loaded machine can take a
// while longer).
struct Discovered {
  std::vector<dds_guid_t> participants;
  std::vector<dds_guid_t> with_endpoints;

  static bool contains(const std::vector<dds_guid_t>& keys, const dds_guid_t& key) {
    return std::any_of(keys.begin(), keys.end(),
                       [&](const dds_guid_t& k) { return sameGuid(k, key); });
  }
  void add(std::vector<dds_guid_t>& keys, const dds_guid_t& key) {
    if (!contains(keys, key)) keys.push_back(key);
  }
  bool awaitingEndpoints() const {
    return std::any_of(participants.begin(), participants.end(),
                       [&](const dds_guid_t& k) { return !contains(with_endpoints, k); });
  }
};

}  // namespace

std::optional<OtherPublisher> findOtherPublisher(const Participant& participant,
                                                 const std::string& dds_topic, double wait_s) {
  // A participant seen whose endpoints have not come yet may be a robot: the look goes on for
  // them up to this much longer.
  constexpr double kEndpointsWaitS = 3.0;
  dds_guid_t self{};
  dds_get_guid(participant.entity(), &self);
  const dds_entity_t publications =
      dds_create_reader(participant.entity(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (publications < 0) throw std::runtime_error("DDS discovery reader: " + ddsError(publications));
  const dds_entity_t participants =
      dds_create_reader(participant.entity(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  if (participants < 0) {
    dds_delete(publications);
    throw std::runtime_error("DDS discovery reader: " + ddsError(participants));
  }
  const dds_entity_t subscriptions =
      dds_create_reader(participant.entity(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  if (subscriptions < 0) {
    dds_delete(participants);
    dds_delete(publications);
    throw std::runtime_error("DDS discovery reader: " + ddsError(subscriptions));
  }
  Discovered discovered;
  std::optional<OtherPublisher> found;
  const auto start = std::chrono::steady_clock::now();
  const auto end = start + std::chrono::duration<double>(wait_s);
  const auto latest = end + std::chrono::duration<double>(kEndpointsWaitS);
  while (!found) {
    detail::takeDiscoverySamples<dds_builtintopic_participant_t>(
        participants, [&](const dds_builtintopic_participant_t& p, const dds_sample_info_t& info) {
          if (info.valid_data && info.instance_state == DDS_IST_ALIVE && !sameGuid(p.key, self))
            discovered.add(discovered.participants, p.key);
        });
    // A client that only reads has subscriptions and no publications.
    detail::takeDiscoverySamples<dds_builtintopic_endpoint_t>(
        subscriptions, [&](const dds_builtintopic_endpoint_t& e, const dds_sample_info_t& info) {
          if (info.valid_data) discovered.add(discovered.with_endpoints, e.participant_key);
        });
    detail::takeDiscoverySamples<dds_builtintopic_endpoint_t>(
        publications, [&](const dds_builtintopic_endpoint_t& e, const dds_sample_info_t& info) {
          if (found || !info.valid_data || info.instance_state != DDS_IST_ALIVE) return;
          if (sameGuid(e.participant_key, self)) return;
          discovered.add(discovered.with_endpoints, e.participant_key);
          if (e.topic_name == nullptr || dds_topic != e.topic_name) return;
          OtherPublisher other;
          void* data = nullptr;
          size_t size = 0;
          if (e.qos != nullptr && dds_qget_userdata(e.qos, &data, &size) && data != nullptr &&
              size > 0)
            other.who.assign(static_cast<const char*>(data), size);
          dds_free(data);
          if (other.who.empty())
            other.who = "a publisher that does not say who it is (not crisp run)";
          found = other;
        });
    if (found) break;
    const auto now = std::chrono::steady_clock::now();
    if (now >= latest || (now >= end && !discovered.awaitingEndpoints())) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  dds_delete(subscriptions);
  dds_delete(participants);
  dds_delete(publications);
  return found;
}

}  // namespace crisp::dds
