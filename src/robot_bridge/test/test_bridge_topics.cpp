#include "robot_bridge/bridge_topics.hpp"

#include <gtest/gtest.h>

#include <map>

#include "herding_dds/cdr.hpp"
#include "herding_recording/cdr_decoder.hpp"
#include "herding_recording/ros2_message_definition.hpp"
#include "robot_bridge/ros2_types.hpp"

using namespace robot_bridge;

// Tests that a fleet's recording lists every herding topic, the e-stop, and each ROS 2
// robot's pose input (best-effort) and cmd_vel, each with schemas that define its type (the
// wire IDL and the recorded ros2msg definition).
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
    EXPECT_TRUE(herding_recording::CdrDecoder::of_schema("ros2msg", t.ros2_type, t.schema_msg)
                    .has_struct(t.ros2_type))
        << name;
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

namespace {
// `sample` serialized by Cyclone, decoded with the topic's wire IDL and with its ros2msg
// definition: the two must read the same fields from the same bytes.
template <typename T>
void expect_same_decoding(const T& sample) {
  const herding_dds::TopicType type = herding_dds::TopicType::of<T>();
  const std::string ros2_type = herding_recording::ros2_type_name(type.name());
  const std::vector<std::uint8_t> cdr = herding_dds::encode_cdr(sample);
  const auto from_idl = herding_recording::CdrDecoder(std::string(ros2_idl_schema(type.name())))
                            .decode(type.name(), cdr);
  const auto from_msg = herding_recording::CdrDecoder::of_schema(
                            "ros2msg", ros2_type, herding_recording::ros2msg_definition(ros2_type))
                            .decode(ros2_type, cdr);
  EXPECT_EQ(from_msg, from_idl) << ros2_type;
}
}  // namespace

// Tests that the ros2msg definitions the recording carries for the bridge's ROS 2 types
// (herding_recording's msg/) describe the bytes Cyclone puts on the wire for them: a sample
// with a distinct value in every field decodes the same with either.
TEST(BridgeTopics, Ros2msgDefinitionsMatchTheWireTypes) {
  static char frame[] = "odom", child[] = "base_link";
  Odometry odom{};
  odom.header.stamp.sec = 7;
  odom.header.stamp.nanosec = 9;
  odom.header.frame_id = frame;
  odom.child_frame_id = child;
  odom.pose.pose.position.x = 0.3;
  odom.pose.pose.orientation.w = 0.8;
  for (int i = 0; i < 36; ++i) odom.pose.covariance[i] = 0.01 * i;
  odom.twist.twist.linear.x = 0.2;
  odom.twist.twist.angular.z = -1.5;
  odom.twist.covariance[35] = 4.0;
  expect_same_decoding(odom);
  PoseStamped pose{};
  pose.header.frame_id = frame;
  pose.pose.position.y = -0.4;
  pose.pose.orientation.z = 0.6;
  expect_same_decoding(pose);
  Twist twist{};
  twist.linear.x = 0.25;
  twist.angular.z = 0.5;
  expect_same_decoding(twist);
  Bool engaged{};
  engaged.data = true;
  expect_same_decoding(engaged);
}
