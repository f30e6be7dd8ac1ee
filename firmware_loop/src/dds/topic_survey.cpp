#include "crisp/dds/topic_survey.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <thread>

#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/participant.hpp"
#include "discovery_samples.hpp"

namespace crisp::dds {
namespace {

using Clock = std::chrono::steady_clock;

// Counts the messages of one topic of a known type.
class MessageCounter {
 public:
  virtual ~MessageCounter() = default;
  virtual std::uint64_t take() = 0;
  Clock::time_point since = Clock::now();
};

template <class Message>
class TypedCounter : public MessageCounter {
 public:
  TypedCounter(const Participant& participant, const std::string& topic, bool reliable = true)
      : reader_(participant, topic, EndpointQos{reliable, 1, true}) {}
  std::uint64_t take() override {
    return static_cast<std::uint64_t>(reader_.takeEach([](const Message&) {}));
  }

 private:
  Reader<Message> reader_;
};

std::unique_ptr<MessageCounter> makeCounter(const Participant& participant,
                                            const std::string& topic, const std::string& type) {
  if (type == typeName<PoseStampedMsg>())
    return std::make_unique<TypedCounter<PoseStampedMsg>>(participant, topic);
  if (type == typeName<TwistStampedMsg>())
    return std::make_unique<TypedCounter<TwistStampedMsg>>(participant, topic);
  if (type == typeName<WrenchStampedMsg>())
    return std::make_unique<TypedCounter<WrenchStampedMsg>>(participant, topic);
  if (type == typeName<JointStateMsg>())
    return std::make_unique<TypedCounter<JointStateMsg>>(participant, topic);
  if (type == typeName<Float64MultiArrayMsg>())
    return std::make_unique<TypedCounter<Float64MultiArrayMsg>>(participant, topic);
  if (type == typeName<StringMsg>())
    return std::make_unique<TypedCounter<StringMsg>>(participant, topic);
  // Cameras: best effort, which matches a driver's sensor-data QoS as well as a reliable one.
  if (type == typeName<ImageMsg>())
    return std::make_unique<TypedCounter<ImageMsg>>(participant, topic, false);
  if (type == typeName<CompressedImageMsg>())
    return std::make_unique<TypedCounter<CompressedImageMsg>>(participant, topic, false);
  if (type == typeName<CameraInfoMsg>())
    return std::make_unique<TypedCounter<CameraInfoMsg>>(participant, topic, false);
  return nullptr;
}

struct Endpoint {
  std::string topic, type;
  bool publisher = false;
  bool reliable = true;
};

bool isReliable(const dds_qos_t* qos) {
  dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  if (qos == nullptr || !dds_qget_reliability(qos, &kind, &blocking)) return true;  // default
  return kind == DDS_RELIABILITY_RELIABLE;
}

// Takes discovery samples of one builtin topic into the endpoint map (by instance), leaving
// out this participant's own endpoints.
void takeEndpoints(dds_entity_t reader, bool publisher, const dds_guid_t& self,
                   std::map<dds_instance_handle_t, Endpoint>& endpoints) {
  detail::takeDiscoverySamples<dds_builtintopic_endpoint_t>(
      reader, [&](const dds_builtintopic_endpoint_t& e, const dds_sample_info_t& info) {
        if (info.instance_state != DDS_IST_ALIVE) {
          endpoints.erase(info.instance_handle);
        } else if (info.valid_data && std::memcmp(&e.participant_key, &self, sizeof self) != 0) {
          endpoints[info.instance_handle] = {e.topic_name ? e.topic_name : "",
                                             e.type_name ? e.type_name : "", publisher,
                                             isReliable(e.qos)};
        }
      });
}

}  // namespace

std::string rosTopicName(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : dds_topic;
}

std::string rosTypeName(const std::string& dds_type) {
  // pkg::msg::dds_::Type_ -> pkg/msg/Type
  const std::string marker = "::msg::dds_::";
  const auto at = dds_type.find(marker);
  if (at == std::string::npos || dds_type.empty() || dds_type.back() != '_') return dds_type;
  const std::string name = dds_type.substr(at + marker.size());
  return dds_type.substr(0, at) + "/msg/" + name.substr(0, name.size() - 1);
}

std::vector<TopicInfo> surveyTopics(const DdsConfig& config, double duration_s) {
  Participant participant(config);
  dds_guid_t self{};
  dds_get_guid(participant.entity(), &self);
  const dds_entity_t publications =
      dds_create_reader(participant.entity(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t subscriptions =
      dds_create_reader(participant.entity(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  if (publications < 0 || subscriptions < 0)
    throw std::runtime_error("DDS discovery readers: " +
                             ddsError(std::min(publications, subscriptions)));
  const std::string prefix = config.ns.empty() ? std::string() : topicName(config.ns, "");
  std::map<dds_instance_handle_t, Endpoint> endpoints;
  std::map<std::string, std::unique_ptr<MessageCounter>> counters;  // by topic
  std::map<std::string, std::uint64_t> messages;
  const auto end = Clock::now() + std::chrono::duration<double>(duration_s);
  for (;;) {
    takeEndpoints(publications, true, self, endpoints);
    takeEndpoints(subscriptions, false, self, endpoints);
    for (const auto& [handle, e] : endpoints) {
      if (!e.publisher || counters.count(e.topic) > 0) continue;
      if (!prefix.empty() && e.topic.rfind(prefix, 0) != 0) continue;
      counters[e.topic] = makeCounter(participant, e.topic, e.type);
    }
    for (auto& [topic, counter] : counters)
      if (counter) messages[topic] += counter->take();
    if (Clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto now = Clock::now();
  std::map<std::string, TopicInfo> topics;
  for (const auto& [handle, e] : endpoints) {
    if (!prefix.empty() && e.topic.rfind(prefix, 0) != 0) continue;
    TopicInfo& t = topics[e.topic];
    t.dds_topic = e.topic;
    t.ros_topic = rosTopicName(e.topic);
    t.dds_type = e.type;
    t.ros_type = rosTypeName(e.type);
    (e.publisher ? t.publishers : t.subscribers) += 1;
    if (e.publisher && !e.reliable) ++t.best_effort_publishers;
    if (!e.publisher && e.reliable) ++t.reliable_subscribers;
  }
  for (auto& [name, t] : topics) {
    const auto counter = counters.find(name);
    if (counter == counters.end() || !counter->second) continue;
    const double seconds = std::chrono::duration<double>(now - counter->second->since).count();
    t.messages = messages[name];
    if (seconds > 0.0) t.rate_hz = static_cast<double>(t.messages) / seconds;
  }
  dds_delete(publications);
  dds_delete(subscriptions);
  std::vector<TopicInfo> result;
  for (auto& [name, t] : topics) result.push_back(std::move(t));
  return result;
}

}  // namespace crisp::dds
