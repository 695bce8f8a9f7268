#include "herding_recording/ros2_message_definition.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hr = herding_recording;

namespace {
const std::string kDelimiter = std::string(80, '=') + "\n";
std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}
}  // namespace

// Tests that DDS type names map to ROS 2 type names as rmw writes them, and that other names
// are refused.
TEST(Ros2MessageDefinition, MapsDdsTypeNamesToRos2Names) {
  EXPECT_EQ(hr::ros2_type_name("herding_msgs::msg::dds_::WorldState_"),
            "herding_msgs/msg/WorldState");
  EXPECT_EQ(hr::ros2_type_name("rosgraph_msgs::msg::dds_::Clock_"), "rosgraph_msgs/msg/Clock");
  EXPECT_THROW(hr::ros2_type_name("WorldState"), std::invalid_argument);
  EXPECT_THROW(hr::ros2_type_name("herding_msgs::msg::WorldState_"), std::invalid_argument);
  EXPECT_THROW(hr::ros2_type_name("a::msg::dds_::B"), std::invalid_argument);
}

// Tests that a definition is the type's .msg text followed by each dependency once, depth
// first in sorted order, each after rosbag2's delimiter and "MSG: pkg/Type" line.
TEST(Ros2MessageDefinition, AppendsDependenciesTheRosbag2Way) {
  const std::string ws = hr::ros2msg_definition("herding_msgs/msg/WorldState");
  EXPECT_EQ(ws.rfind("# The world's state at control tick `tick`.\nuint64 tick\n", 0), 0u) << ws;
  const auto time_at = ws.find("\n" + kDelimiter + "MSG: builtin_interfaces/Time\n");
  const auto robot_at = ws.find("\n" + kDelimiter + "MSG: herding_msgs/RobotState\n");
  ASSERT_NE(time_at, std::string::npos) << ws;
  ASSERT_NE(robot_at, std::string::npos) << ws;
  EXPECT_LT(time_at, robot_at);  // sorted: "builtin_interfaces" < "herding_msgs"
  EXPECT_EQ(count(ws, kDelimiter), 2u);
  EXPECT_NE(ws.find("uint8 ROLE_SHEEP=1\n"), std::string::npos);  // the .msg text, constants too

  // Odometry: Header's Time once, though Header is not the only user; Pose inside
  // PoseWithCovariance, Point and Quaternion inside Pose, Twist's Vector3 once.
  const std::string odom = hr::ros2msg_definition("nav_msgs/msg/Odometry");
  EXPECT_EQ(count(odom, kDelimiter), 9u) << odom;
  EXPECT_EQ(count(odom, "MSG: builtin_interfaces/Time\n"), 1u);
  EXPECT_EQ(count(odom, "MSG: geometry_msgs/Vector3\n"), 1u);
  EXPECT_LT(odom.find("MSG: geometry_msgs/PoseWithCovariance\n"),
            odom.find("MSG: geometry_msgs/Pose\n"));  // depth first
  EXPECT_EQ(hr::ros2msg_definition("std_msgs/Bool"), "bool data\n");
}

// Tests that every recorded type is known and an unknown one is an error naming it.
TEST(Ros2MessageDefinition, KnowsEveryRecordedTypeAndNamesUnknownOnes) {
  for (const char* type :
       {"herding_msgs/msg/WorldState", "herding_msgs/msg/VelocityCommand",
        "herding_msgs/msg/ImmuneSignal", "herding_msgs/msg/ArenaInfo",
        "herding_msgs/msg/EpisodeEvent", "herding_msgs/msg/WorldControl", "rosgraph_msgs/msg/Clock",
        "std_msgs/msg/Bool", "geometry_msgs/msg/Twist", "geometry_msgs/msg/PoseStamped",
        "nav_msgs/msg/Odometry"}) {
    EXPECT_NO_THROW(hr::ros2msg_definition(type)) << type;
  }
  try {
    hr::ros2msg_definition("sensor_msgs/msg/Image");
    FAIL() << "unknown type accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensor_msgs/msg/Image"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hr::ros2msg_definition("WorldState"), std::invalid_argument);
}
