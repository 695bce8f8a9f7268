#include "robot_bridge/bridge_topics.hpp"

#include <string>

#include "robot_bridge/ros2_types.hpp"

namespace robot_bridge {

namespace {
template <typename T>
herding_recording::RecordedTopic ros2_recorded(const std::string& topic,
                                               herding_dds::QosProfile profile) {
  return herding_recording::recorded_topic<T>(
      topic, profile, std::string(ros2_idl_schema(herding_dds::TopicType::of<T>().name())));
}
}  // namespace

std::vector<herding_recording::RecordedTopic> bridge_topics(const FleetConfig& config) {
  using herding_dds::QosProfile;
  std::vector<herding_recording::RecordedTopic> topics = herding_recording::herding_topics();
  topics.push_back(ros2_recorded<Bool>(kEStopTopic, QosProfile::kEvents));
  for (const RobotConfig& r : config.robots) {
    if (r.transport != Transport::kRos2) continue;
    // Best-effort like the bridge's own readers: a reliable one would not match a robot's
    // sensor-data publisher.
    if (r.pose_source == PoseSource::kOdometry) {
      topics.push_back(
          ros2_recorded<Odometry>(ros2_topic(r.ros_namespace, "odom"), QosProfile::kSensorData));
    } else {
      topics.push_back(
          ros2_recorded<PoseStamped>(ros2_topic(r.ros_namespace, "pose"), QosProfile::kSensorData));
    }
    topics.push_back(
        ros2_recorded<Twist>(ros2_topic(r.ros_namespace, "cmd_vel"), QosProfile::kCommands));
  }
  return topics;
}

}  // namespace robot_bridge
