#pragma once
// The herding message types (generated C structs), their DDS type support and topic names.
#include <string_view>

#include "builtin_interfaces/msg/Time.h"
#include "herding_dds/type_support.hpp"
#include "herding_msgs/msg/ArenaInfo.h"
#include "herding_msgs/msg/EpisodeEvent.h"
#include "herding_msgs/msg/ImmuneSignal.h"
#include "herding_msgs/msg/RobotState.h"
#include "herding_msgs/msg/VelocityCommand.h"
#include "herding_msgs/msg/WorldControl.h"
#include "herding_msgs/msg/WorldState.h"
#include "rosgraph_msgs/msg/Clock.h"

namespace herding_msgs {

using Time = builtin_interfaces_msg_dds__Time_;
using RobotState = herding_msgs_msg_dds__RobotState_;
using WorldState = herding_msgs_msg_dds__WorldState_;
using VelocityCommand = herding_msgs_msg_dds__VelocityCommand_;
using ImmuneSignal = herding_msgs_msg_dds__ImmuneSignal_;
using Wall = herding_msgs_msg_dds__Wall_;
using Circle = herding_msgs_msg_dds__Circle_;
using ArenaInfo = herding_msgs_msg_dds__ArenaInfo_;
using Clock = rosgraph_msgs_msg_dds__Clock_;  // rt/clock: ROS 2's own rosgraph_msgs/msg/Clock
using EpisodeEvent = herding_msgs_msg_dds__EpisodeEvent_;
using WorldControl = herding_msgs_msg_dds__WorldControl_;

using RobotStateSeq = dds_sequence_herding_msgs_msg_dds__RobotState_;
using WallSeq = dds_sequence_herding_msgs_msg_dds__Wall_;
using CircleSeq = dds_sequence_herding_msgs_msg_dds__Circle_;
using Int32Seq = dds_sequence_int32;
using DoubleSeq = dds_sequence_double;

constexpr uint8_t kRoleDog = herding_msgs_msg_RobotState_Constants_ROLE_DOG;
constexpr uint8_t kRoleSheep = herding_msgs_msg_RobotState_Constants_ROLE_SHEEP;
constexpr uint8_t kLevelAllocation = herding_msgs_msg_ImmuneSignal_Constants_LEVEL_ALLOCATION;
constexpr uint8_t kLevelMotion = herding_msgs_msg_ImmuneSignal_Constants_LEVEL_MOTION;

namespace event {
constexpr uint8_t kStarted = herding_msgs_msg_EpisodeEvent_Constants_STARTED;
constexpr uint8_t kEnded = herding_msgs_msg_EpisodeEvent_Constants_ENDED;
constexpr uint8_t kRobotFailed = herding_msgs_msg_EpisodeEvent_Constants_ROBOT_FAILED;
constexpr uint8_t kRobotJoined = herding_msgs_msg_EpisodeEvent_Constants_ROBOT_JOINED;
constexpr uint8_t kRobotLeft = herding_msgs_msg_EpisodeEvent_Constants_ROBOT_LEFT;
constexpr uint8_t kRobotRevived = herding_msgs_msg_EpisodeEvent_Constants_ROBOT_REVIVED;
constexpr uint8_t kSheepEnteredZone = herding_msgs_msg_EpisodeEvent_Constants_SHEEP_ENTERED_ZONE;
constexpr uint8_t kSheepLeftZone = herding_msgs_msg_EpisodeEvent_Constants_SHEEP_LEFT_ZONE;
constexpr uint8_t kCommandDeadlineMissed =
    herding_msgs_msg_EpisodeEvent_Constants_COMMAND_DEADLINE_MISSED;
constexpr uint8_t kControllerLost = herding_msgs_msg_EpisodeEvent_Constants_CONTROLLER_LOST;
constexpr uint8_t kControllerJoined = herding_msgs_msg_EpisodeEvent_Constants_CONTROLLER_JOINED;
}  // namespace event

namespace control {
constexpr uint8_t kSpawn = herding_msgs_msg_WorldControl_Constants_SPAWN;
constexpr uint8_t kDespawn = herding_msgs_msg_WorldControl_Constants_DESPAWN;
constexpr uint8_t kFail = herding_msgs_msg_WorldControl_Constants_FAIL;
constexpr uint8_t kRevive = herding_msgs_msg_WorldControl_Constants_REVIVE;
constexpr uint8_t kStart = herding_msgs_msg_WorldControl_Constants_START;
constexpr uint8_t kRecorded = herding_msgs_msg_WorldControl_Constants_RECORDED;
}  // namespace control

// ROS 2 topic names on the wire (rmw_cyclonedds: "rt/" + the ROS name).
namespace topics {
constexpr const char* kWorldState = "rt/herding/world_state";
constexpr const char* kVelocityCommand = "rt/herding/cmd_vel";
constexpr const char* kImmuneSignal = "rt/herding/immune_signal";
constexpr const char* kArenaInfo = "rt/herding/arena_info";
constexpr const char* kClock = "rt/clock";
constexpr const char* kEpisodeEvent = "rt/herding/episode_event";
constexpr const char* kWorldControl = "rt/herding/world_control";
}  // namespace topics

// Self-contained OMG IDL text of a top-level type, by its DDS type name (e.g.
// "herding_msgs::msg::dds_::WorldState_"), with every type it uses: MCAP's `omgidl` schema.
// Empty for an unknown name.
std::string_view idl_schema(std::string_view dds_type_name);

// Sim time in seconds <-> builtin_interfaces/Time.
Time to_time(double seconds);
double to_seconds(const Time& time);

}  // namespace herding_msgs

#define HERDING_MSGS_TYPE_SUPPORT(CType)                                        \
  template <>                                                                   \
  struct herding_dds::TypeSupport<CType> {                                      \
    static const dds_topic_descriptor_t* descriptor() { return &CType##_desc; } \
  };
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__WorldState_)
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__VelocityCommand_)
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__ImmuneSignal_)
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__ArenaInfo_)
HERDING_MSGS_TYPE_SUPPORT(rosgraph_msgs_msg_dds__Clock_)
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__EpisodeEvent_)
HERDING_MSGS_TYPE_SUPPORT(herding_msgs_msg_dds__WorldControl_)
#undef HERDING_MSGS_TYPE_SUPPORT
