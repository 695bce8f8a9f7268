#include "herding_recording/recorded_topic.hpp"

#include <gtest/gtest.h>

#include <set>

#include "herding_recording/cdr_decoder.hpp"

namespace hr = herding_recording;

// Tests that the DDS name maps onto the ROS 2 name Foxglove and rosbag2 show.
TEST(RecordedTopic, UsesRosTopicNames) {
  EXPECT_EQ(hr::ros_topic_name("rt/herding/world_state"), "/herding/world_state");
  EXPECT_EQ(hr::ros_topic_name("rt/clock"), "/clock");
  EXPECT_EQ(hr::ros_topic_name("/already"), "/already");
  EXPECT_EQ(hr::ros_topic_name("plain"), "/plain");
}

// Tests that every herding topic is listed once, with the profile its writers use, its ROS 2
// type and a ros2msg schema that defines it (so each channel decodes from the file alone).
TEST(RecordedTopic, HerdingTopicsCarrySchemasOfTheirTypes) {
  const auto topics = hr::herding_topics();
  ASSERT_EQ(topics.size(), 7u);
  std::set<std::string> names;
  for (const auto& t : topics) {
    names.insert(t.dds_topic);
    ASSERT_FALSE(t.schema_msg.empty()) << t.dds_topic;
    const auto decoder = hr::CdrDecoder::of_schema("ros2msg", t.ros2_type, t.schema_msg);
    EXPECT_TRUE(decoder.has_struct(t.ros2_type)) << t.dds_topic << " " << t.ros2_type;
    EXPECT_FALSE(t.tap) << t.dds_topic;
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_EQ(topics[0].dds_topic, herding_msgs::topics::kWorldState);
  EXPECT_EQ(topics[0].profile, herding_dds::QosProfile::kState);
  EXPECT_EQ(topics[0].ros2_type, "herding_msgs/msg/WorldState");
  EXPECT_EQ(topics[4].ros2_type, "rosgraph_msgs/msg/Clock");
  EXPECT_EQ(topics[2].profile, herding_dds::QosProfile::kSignals);
  EXPECT_EQ(topics[3].profile, herding_dds::QosProfile::kLatched);
}

// Tests that only the tapped topics carry a tap.
TEST(RecordedTopic, TapsOnlyWhatIsAsked) {
  hr::RecorderTaps taps;
  taps.on_world_state = [](const herding_msgs::WorldState&, dds_instance_handle_t) {};
  int tapped = 0;
  for (const auto& t : hr::herding_topics(taps)) tapped += t.tap ? 1 : 0;
  EXPECT_EQ(tapped, 1);
}
