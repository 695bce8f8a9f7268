// The ROS 2 names and `ros2msg` definitions of the types the workspace records, as rosbag2's
// MCAP storage writes them: a schema named like "herding_msgs/msg/WorldState" whose text is
// the type's .msg file followed by each type it uses, depth first in sorted order, each after
// a line of 80 '=' and a "MSG: pkg/Type" line. herding_msgs' types are its own .msg files;
// the ROS 2 types (builtin_interfaces, rosgraph_msgs, std_msgs, geometry_msgs, nav_msgs) are
// this package's msg/ files, with the fields the workspace's IDL puts on the wire.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace herding_recording {

// "herding_msgs::msg::dds_::WorldState_" -> "herding_msgs/msg/WorldState", as rmw names a
// ROS 2 type on DDS. Throws std::invalid_argument for a name of another form.
std::string ros2_type_name(std::string_view dds_type_name);

// The full ros2msg text of `ros2_type` ("pkg/msg/Type" or "pkg/Type"). Throws
// std::invalid_argument naming the type (and the type that uses it) when a definition is
// not known.
std::string ros2msg_definition(const std::string& ros2_type);

// The types the definitions above know, as "pkg/Type".
std::vector<std::string> known_ros2msg_types();

}  // namespace herding_recording
