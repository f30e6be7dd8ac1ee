// One robot per domain and namespace: findOtherPublisher finds another participant's
// joint_states writer, also when the writer is announced well after its participant (as a
// robot's is on a loaded machine: SPDP first, SEDP later), and not a participant that has
// other endpoints only.
#include "crisp/dds/robot_instance.hpp"

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "crisp/dds/participant.hpp"
#include "sensor_msgs.h"

namespace crisp::dds {
namespace {

DdsConfig isolatedConfig(int offset) {
  DdsConfig config;
  config.domain = 1 + static_cast<int>((getpid() * 19 + 43 + offset) % 200);
  config.ns = "instance_" + std::to_string(getpid()) + "_" + std::to_string(offset);
  return config;
}

// A joint_states writer of `participant` (the type does not matter to the look: the name).
dds_entity_t jointStatesWriter(const Participant& participant) {
  const dds_entity_t topic =
      dds_create_topic(participant.entity(), &sensor_msgs_msg_dds__JointState__desc,
                       participant.topic("joint_states").c_str(), nullptr, nullptr);
  EXPECT_GT(topic, 0);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_userdata(qos, "the other robot", 15);
  const dds_entity_t writer = dds_create_writer(participant.entity(), topic, qos, nullptr);
  dds_delete_qos(qos);
  EXPECT_GT(writer, 0);
  return writer;
}

TEST(RobotInstance, AnotherRobotsWriterIsFoundWithWhoItIs) {
  const DdsConfig config = isolatedConfig(0);
  const Participant other(config);
  jointStatesWriter(other);
  const Participant self(config);
  const auto found = findOtherPublisher(self, self.topic("joint_states"), 0.5);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->who, "the other robot");
}

// The writer comes 1.5 s after its participant, past the 0.5 s look: the participant seen,
// the look waits for its endpoints.
TEST(RobotInstance, AWriterAnnouncedLateAfterItsParticipantIsStillFound) {
  const DdsConfig config = isolatedConfig(1);
  const Participant other(config);
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    jointStatesWriter(other);
  });
  const Participant self(config);
  const auto found = findOtherPublisher(self, self.topic("joint_states"), 0.5);
  late.join();
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->who, "the other robot");
}

// A client of the robot (it reads joint_states, writes targets) is not another robot.
TEST(RobotInstance, AParticipantWithOtherEndpointsIsNotARobot) {
  const DdsConfig config = isolatedConfig(2);
  const Participant client(config);
  const dds_entity_t topic =
      dds_create_topic(client.entity(), &sensor_msgs_msg_dds__JointState__desc,
                       client.topic("joint_states").c_str(), nullptr, nullptr);
  ASSERT_GT(dds_create_reader(client.entity(), topic, nullptr, nullptr), 0);
  const Participant self(config);
  EXPECT_FALSE(findOtherPublisher(self, self.topic("joint_states"), 0.5).has_value());
}

}  // namespace
}  // namespace crisp::dds
