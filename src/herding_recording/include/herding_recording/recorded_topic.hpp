// What a BusRecorder records: one DDS topic, its type, the QoS profile its writers use, and the
// ROS 2 type name and ros2msg definition that make the recorded CDR readable from the file
// alone, as a ROS 2 bag.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "herding_dds/qos.hpp"
#include "herding_dds/serialized_reader.hpp"
#include "herding_dds/type_support.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/ros2_message_definition.hpp"

namespace herding_recording {

// "rt/herding/world_state" -> "/herding/world_state" (names without "rt/" get a leading "/"):
// MCAP channels carry the ROS 2 names that rosbag2 and Foxglove show.
std::string ros_topic_name(const std::string& dds_topic);

struct RecordedTopic {
  std::string dds_topic;
  herding_dds::TopicType type;
  // The profile of the topic's writers, which the recorder's reader must match. The recorder
  // raises its history depth (BusRecorderOptions::depth): it must not lose samples the
  // application keeps only the latest of.
  herding_dds::QosProfile profile = herding_dds::QosProfile::kState;
  // OMG IDL of type.name() with every type it uses (MCAP's `omgidl` schema encoding): not
  // recorded (bus.mcap has ros2msg schemas), kept for tools that speak omgidl.
  std::string schema_idl;
  // Called with every recorded sample that has data, after it is written, on the receive
  // thread and outside the recorder's lock (it may write to the bus). Optional.
  std::function<void(const herding_dds::SerializedSample&)> tap;
  // The ROS 2 type ("herding_msgs/msg/WorldState") and its full ros2msg definition
  // (ros2msg_definition), the recorded channel's schema.
  std::string ros2_type;
  std::string schema_msg;
};

// A decoded sample and the writer that sent it (its publication handle, in this reader), so
// a tap can accept a topic only from the writer it expects.
template <typename T>
using Tap = std::function<void(const T&, dds_instance_handle_t writer)>;

// A topic of the generated type T; `tap`, when set, gets every recorded sample decoded.
// Throws std::invalid_argument when T has no known ros2msg definition.
template <typename T>
RecordedTopic recorded_topic(std::string dds_topic, herding_dds::QosProfile profile,
                             std::string schema_idl, Tap<T> tap = {}) {
  RecordedTopic topic{std::move(dds_topic),
                      herding_dds::TopicType::of<T>(),
                      profile,
                      std::move(schema_idl),
                      {},
                      {},
                      {}};
  topic.ros2_type = ros2_type_name(topic.type.name());
  topic.schema_msg = ros2msg_definition(topic.ros2_type);
  if (tap) {
    topic.tap = [tap = std::move(tap)](const herding_dds::SerializedSample& sample) {
      sample.decode<T>([&](const T& t) { tap(t, sample.info().publication_handle); });
    };
  }
  return topic;
}

// Decoded copies of herding topics as they are recorded (see RecordedTopic::tap).
struct RecorderTaps {
  Tap<herding_msgs::WorldState> on_world_state;
  Tap<herding_msgs::ImmuneSignal> on_immune_signal;
  Tap<herding_msgs::EpisodeEvent> on_episode_event;
};

// Every herding_msgs topic, each with the profile its writers use and herding_msgs' schema;
// WorldState, ImmuneSignal and EpisodeEvent go to `taps` too.
std::vector<RecordedTopic> herding_topics(const RecorderTaps& taps = {});

}  // namespace herding_recording
