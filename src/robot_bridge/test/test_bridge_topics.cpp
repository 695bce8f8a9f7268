#include "robot_bridge/bridge_topics.hpp"

#include <gtest/gtest.h>

#include <map>

#include "herding_recording/cdr_decoder.hpp"
#include "robot_bridge/ros2_types.hpp"

using namespace robot_bridge;

// Tests that a fleet's recording lists every herding topic, the e-stop, and each ROS 2
// robot's pose input (best-effort) and cmd_vel, each with a schema that defines its type.
TEST(BridgeTopics, ListsHerdingEStopAndRos2TopicsWithSchemas) {
  FleetConfig config = parse_fleet_config(
      "robots:\n"
      "  - {id: 1, role: dog, transport: udp}\n"
      "  - {id: 2, role: dog, transport: ros2, namespace: dog2}\n"
      "  - {id: 3, role: sheep, transport: ros2, namespace: mocap/s3, pose_source: pose}\n",
      "topics");
  std::map<std::string, herding_recording::RecordedTopic> by_name;
  for (const auto& t : bridge_topics(config)) by_name.emplace(t.dds_topic, t);
  ASSERT_EQ(by_name.size(), 7u + 1 + 4);
  for (const auto& [name, t] : by_name) {
    ASSERT_FALSE(t.schema_idl.empty()) << name;
    EXPECT_TRUE(herding_recording::CdrDecoder(t.schema_idl).has_struct(t.type.name())) << name;
  }
  EXPECT_STREQ(by_name.at("rt/herding/estop").type.name(), "std_msgs::msg::dds_::Bool_");
  EXPECT_EQ(by_name.at("rt/dog2/odom").profile, herding_dds::QosProfile::kSensorData);
  EXPECT_STREQ(by_name.at("rt/dog2/odom").type.name(), "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(by_name.at("rt/mocap/s3/pose").profile, herding_dds::QosProfile::kSensorData);
  EXPECT_EQ(by_name.at("rt/mocap/s3/cmd_vel").profile, herding_dds::QosProfile::kCommands);
  EXPECT_STREQ(by_name.at("rt/dog2/cmd_vel").type.name(), "geometry_msgs::msg::dds_::Twist_");
}

// Tests that every ROS 2 type the bridge speaks has a schema and an unknown one has none.
TEST(BridgeTopics, Ros2SchemasByTypeName) {
  for (const char* type :
       {"std_msgs::msg::dds_::Bool_", "geometry_msgs::msg::dds_::Twist_",
        "geometry_msgs::msg::dds_::PoseStamped_", "nav_msgs::msg::dds_::Odometry_"}) {
    EXPECT_FALSE(ros2_idl_schema(type).empty()) << type;
  }
  EXPECT_TRUE(ros2_idl_schema("nope").empty());
}
