#include "herding_recording/rosbag2_metadata.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace herding_recording {

namespace {

// rmw's {sec, nsec} of a DDS duration; DDS_INFINITY gives rmw's "infinite" (INT64_MAX ns).
YAML::Node duration(dds_duration_t ns) {
  YAML::Node n;
  n["sec"] = static_cast<std::uint64_t>(ns / 1'000'000'000);
  n["nsec"] = static_cast<std::uint64_t>(ns % 1'000'000'000);
  return n;
}

YAML::Node qos_node(herding_dds::QosProfile profile) {
  const herding_dds::Qos qos(profile);
  const dds_qos_t* q = qos.get();
  dds_history_kind_t history = DDS_HISTORY_KEEP_LAST;
  int32_t depth = 1;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_RELIABLE;
  dds_duration_t max_blocking = 0;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_duration_t deadline = DDS_INFINITY, lifespan = DDS_INFINITY, lease = DDS_INFINITY;
  dds_liveliness_kind_t liveliness = DDS_LIVELINESS_AUTOMATIC;
  // Unset policies keep DDS's defaults (infinite deadline, lifespan and lease, automatic).
  dds_qget_history(q, &history, &depth);
  dds_qget_reliability(q, &reliability, &max_blocking);
  dds_qget_durability(q, &durability);
  dds_qget_deadline(q, &deadline);
  dds_qget_lifespan(q, &lifespan);
  dds_qget_liveliness(q, &liveliness, &lease);
  if (durability != DDS_DURABILITY_VOLATILE && durability != DDS_DURABILITY_TRANSIENT_LOCAL) {
    throw std::logic_error("offered_qos_profiles: no ROS 2 durability for this profile");
  }
  YAML::Node n;
  n["history"] = history == DDS_HISTORY_KEEP_ALL ? "keep_all" : "keep_last";
  n["depth"] = history == DDS_HISTORY_KEEP_ALL ? 0 : depth;
  n["reliability"] = reliability == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
  n["durability"] = durability == DDS_DURABILITY_TRANSIENT_LOCAL ? "transient_local" : "volatile";
  n["deadline"] = duration(deadline);
  n["lifespan"] = duration(lifespan);
  n["liveliness"] = liveliness == DDS_LIVELINESS_AUTOMATIC ? "automatic" : "manual_by_topic";
  n["liveliness_lease_duration"] = duration(lease);
  n["avoid_ros_namespace_conventions"] = false;
  return n;
}

}  // namespace

std::string offered_qos_profiles_yaml(herding_dds::QosProfile profile) {
  YAML::Node list(YAML::NodeType::Sequence);
  list.push_back(qos_node(profile));
  return YAML::Dump(list);
}

std::string rosbag2_serialized_metadata(const Rosbag2Bag& bag) {
  const std::uint64_t duration_ns = bag.end_ns >= bag.start_ns ? bag.end_ns - bag.start_ns : 0;
  // Fresh nodes each time: one node used twice would be written as a YAML anchor and alias.
  const auto duration = [&] {
    YAML::Node d;
    d["nanoseconds"] = duration_ns;
    return d;
  };
  const auto starting_time = [&] {
    YAML::Node t;
    t["nanoseconds_since_epoch"] = bag.start_ns;
    return t;
  };

  YAML::Node topics(YAML::NodeType::Sequence);
  for (const Rosbag2Topic& t : bag.topics) {
    YAML::Node metadata;
    metadata["name"] = t.name;
    metadata["type"] = t.type;
    metadata["serialization_format"] = "cdr";
    metadata["offered_qos_profiles"] = YAML::Load(t.offered_qos_profiles);
    // rosbag2 writes the RIHS01 hash of the type description; empty when not known, as in
    // bags from ROS 2 releases before it.
    metadata["type_description_hash"] = "";
    YAML::Node topic;
    topic["topic_metadata"] = metadata;
    topic["message_count"] = t.message_count;
    topics.push_back(topic);
  }
  YAML::Node file;
  file["path"] = bag.file_name;
  file["starting_time"] = starting_time();
  file["duration"] = duration();
  file["message_count"] = bag.message_count;

  YAML::Node n;
  n["version"] = 9;
  n["storage_identifier"] = "mcap";
  n["duration"] = duration();
  n["starting_time"] = starting_time();
  n["message_count"] = bag.message_count;
  n["topics_with_message_count"] = topics;
  n["compression_format"] = "";
  n["compression_mode"] = "";
  n["relative_file_paths"].push_back(bag.file_name);
  n["files"].push_back(file);
  n["custom_data"] = YAML::Node(YAML::NodeType::Null);
  n["ros_distro"] = "";
  return YAML::Dump(n);
}

}  // namespace herding_recording
