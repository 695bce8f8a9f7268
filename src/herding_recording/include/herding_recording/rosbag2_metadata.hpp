// What rosbag2's MCAP storage writes besides the messages, so `ros2 bag info` and
// `ros2 bag play` take a recording as one of theirs: each channel's "offered_qos_profiles"
// (the QoS its publishers offer, a YAML list) and, at the end, the "rosbag2" Metadata record
// whose "serialized_metadata" is the bag's metadata.yaml (format version 9).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "herding_dds/qos.hpp"

namespace herding_recording {

// The YAML list of one QoS profile as rosbag2 writes it (history, depth, reliability,
// durability, deadline, lifespan, liveliness, liveliness_lease_duration,
// avoid_ros_namespace_conventions), read back from the DDS QoS herding_dds builds for
// `profile`: what the workspace's writers of a topic offer.
std::string offered_qos_profiles_yaml(herding_dds::QosProfile profile);

struct Rosbag2Topic {
  std::string name;                  // ROS 2 name, "/herding/world_state"
  std::string type;                  // "herding_msgs/msg/WorldState"
  std::string offered_qos_profiles;  // offered_qos_profiles_yaml()
  std::uint64_t message_count = 0;
};

struct Rosbag2Bag {
  std::string file_name;                   // the .mcap file's name, without folders
  std::uint64_t start_ns = 0, end_ns = 0;  // log times of the first and last message
  std::uint64_t message_count = 0;
  std::vector<Rosbag2Topic> topics;
};

// The "serialized_metadata" value of the "rosbag2" Metadata record.
std::string rosbag2_serialized_metadata(const Rosbag2Bag& bag);

}  // namespace herding_recording
