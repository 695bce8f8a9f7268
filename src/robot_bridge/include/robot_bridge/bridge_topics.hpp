// What `robot_bridge --record` writes to MCAP: every herding topic (what the bridge publishes
// and reads, and what the agents tell each other), the e-stop, and each ROS 2 robot's pose
// input (odom or pose) and cmd_vel output, each with the QoS its writers use and its schema.
#pragma once

#include <vector>

#include "herding_recording/recorded_topic.hpp"
#include "robot_bridge/fleet_config.hpp"

namespace robot_bridge {

std::vector<herding_recording::RecordedTopic> bridge_topics(const FleetConfig& config);

}  // namespace robot_bridge
