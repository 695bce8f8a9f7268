// robot_bridge --record against the fleet emulator, both as programs: the MCAP file it leaves
// after SIGTERM holds every topic of the run, decodable with nothing but the file's schemas.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include "agents_side.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/cdr_decoder.hpp"
#include "herding_recording/mcap_reader.hpp"
#include "herding_testing/child_process.hpp"
#include "robot_bridge/ros2_types.hpp"

using Child = herding_testing::ChildProcess;
using namespace robot_bridge;
namespace hr = herding_recording;

namespace {
std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

// Udp robots 1 (dog) and 10 (sheep) behind the emulator; ports between DDS domains' ranges.
const char* kUdpFleet =
    "udp:\n"
    "  vision_bind: 127.0.0.1:10098\n"
    "  radio_target: 127.0.0.1:10099\n"
    "robots:\n"
    "  - {id: 1, role: dog, transport: udp}\n"
    "  - {id: 10, role: sheep, transport: udp}\n"
    "emulator:\n"
    "  start_poses: {1: [-0.6, -0.3, 0.0], 10: [0.5, 0.4, 0.0]}\n";

// The fleet files of one run in a fresh folder: the emulator's udp robots, and the bridge's,
// which also drives a ROS 2 robot (sheep 3, played by the test).
struct RunFiles {
  std::string dir, emulator_fleet, bridge_fleet, mcap;
};

RunFiles write_run_files() {
  char dir_template[] = "/tmp/robot_bridge_record_XXXXXX";
  RunFiles files;
  files.dir = mkdtemp(dir_template);
  files.emulator_fleet = files.dir + "/emulator.yaml";
  files.bridge_fleet = files.dir + "/fleet.yaml";
  files.mcap = files.dir + "/fleet.mcap";
  std::ofstream(files.emulator_fleet) << kUdpFleet;
  std::string bridge_fleet = kUdpFleet;
  bridge_fleet.insert(bridge_fleet.find("emulator:"),
                      "  - {id: 3, role: sheep, transport: ros2, namespace: sheep3}\n");
  std::ofstream(files.bridge_fleet) << bridge_fleet;
  return files;
}

// What the ROS 2 robot sheep 3 reports: standing at (0.3, -0.2).
Odometry sheep3_odometry() {
  static char frame[] = "odom";
  Odometry o{};
  o.header.frame_id = frame;
  o.child_frame_id = frame;
  o.pose.pose.position.x = 0.3;
  o.pose.pose.position.y = -0.2;
  o.pose.pose.orientation.w = 1.0;
  return o;
}

// What the recording holds, topic by topic, as the test checks it.
struct Recorded {
  std::set<std::string> channels;
  std::map<std::string, int> per_topic;
  std::vector<std::uint64_t> ticks;
  std::set<std::pair<int, std::uint64_t>> commands;  // (robot, tick)
  bool saw_twist = false;
  double last_twist_linear_mps = 0.0, last_twist_angular_radps = 0.0;
  double fastest_twist_mps = 0.0;
  bool estop_true = false;
};

// Decodes every message of `f` with the file's own schemas into `out`, checking the values
// the run fixed (command angular speed, arena, sheep 3's pose) on the way.
void decode_recording(const hr::McapFile& f, Recorded* out) {
  for (const auto& [id, ch] : f.channels) out->channels.insert(ch.topic);
  for (const auto& m : f.messages) {
    const auto& ch = f.channels.at(m.channel_id);
    const auto& schema = f.schemas.at(ch.schema_id);
    nlohmann::json j;
    ASSERT_NO_THROW(j = hr::CdrDecoder::of_schema(schema.encoding, schema.name, schema.data)
                            .decode(schema.name, m.data))
        << ch.topic;
    ++out->per_topic[ch.topic];
    if (ch.topic == "/herding/world_state") {
      out->ticks.push_back(j["tick"].get<std::uint64_t>());
    } else if (ch.topic == "/herding/cmd_vel") {
      EXPECT_DOUBLE_EQ(j["angular"].get<double>(), 0.5);
      out->commands.insert({j["robot_id"].get<int>(), j["tick"].get<std::uint64_t>()});
    } else if (ch.topic == "/herding/estop") {
      out->estop_true = out->estop_true || j["data"].get<bool>();
    } else if (ch.topic == "/herding/arena_info") {
      EXPECT_DOUBLE_EQ(j["x_min"].get<double>(), -1.1);  // the fleet file's default arena
    } else if (ch.topic == "/sheep3/odom") {
      EXPECT_DOUBLE_EQ(j["pose"]["pose"]["position"]["x"].get<double>(), 0.3);
    } else if (ch.topic == "/sheep3/cmd_vel") {
      out->saw_twist = true;
      out->last_twist_linear_mps = j["linear"]["x"].get<double>();
      out->last_twist_angular_radps = j["angular"]["z"].get<double>();
      out->fastest_twist_mps = std::max(out->fastest_twist_mps, j["linear"]["x"].get<double>());
    }
  }
}

}  // namespace

// Tests that `robot_bridge --record FILE` leaves, after SIGTERM, a complete FILE (no
// FILE.partial) with every topic the bridge publishes and reads - WorldState, Clock, ArenaInfo,
// VelocityCommand, e-stop, a ROS 2 robot's odom and cmd_vel - every WorldState tick from 0 on
// without a gap, every command the test sent, and the e-stop's all-zero Twist at the end; and
// that FILE is a ROS 2 bag as bus.mcap is, which Foxglove's ROS 2 decoders read whole
// (tools/js/ros2_bag: every ros2msg schema parsed, every message decoded to its bytes).
TEST(BridgeRecord, RecordsFleetRunUntilSigterm) {
  const std::string bridge_exe = env_or("ROBOT_BRIDGE_EXE", "");
  const std::string emulator_exe = env_or("ROBOT_BRIDGE_EMULATOR_EXE", "");
  ASSERT_TRUE(access(bridge_exe.c_str(), X_OK) == 0 && access(emulator_exe.c_str(), X_OK) == 0)
      << "set ROBOT_BRIDGE_EXE and ROBOT_BRIDGE_EMULATOR_EXE (ctest does)";
  const RunFiles files = write_run_files();
  const std::string& mcap = files.mcap;

  AgentsSide agents;
  herding_dds::Writer<Bool> estop(agents.participant, kEStopTopic,
                                  herding_dds::QosProfile::kEvents);
  herding_dds::Writer<Odometry> odom(agents.participant, "rt/sheep3/odom",
                                     herding_dds::QosProfile::kSensorData);
  herding_dds::Reader<Twist> cmd_vel(agents.participant, "rt/sheep3/cmd_vel",
                                     herding_dds::QosProfile::kCommands);

  Child emulator({emulator_exe, "--fleet", files.emulator_fleet});
  // Unsecured: the agents' side above is this test's own participant.
  Child bridge({bridge_exe, "--fleet", files.bridge_fleet, "--record", mcap, "--stats-period-s",
                "0", "--insecure"});
  // The bridge and its recorder: both must hear every command, e-stop and odom.
  ASSERT_TRUE(agents.commands.wait_for_readers(2, 10.0)) << bridge.output_tail();
  ASSERT_TRUE(estop.wait_for_readers(2, 10.0));
  ASSERT_TRUE(odom.wait_for_readers(2, 10.0));
  ASSERT_TRUE(agents.world.wait_for_writers(1, 10.0));
  ASSERT_TRUE(cmd_vel.wait_for_writers(1, 10.0));

  std::uint64_t states = 0, last_tick = 0;
  std::set<std::pair<int, std::uint64_t>> commanded;  // (robot, tick)
  bool saw_ros2_robot = false;
  // Drives robots 1 and 3 from each state, noting whether the ROS 2 robot is seen.
  auto drive = [&](const herding_msgs::WorldState& ws) {
    ++states;
    last_tick = ws.tick;
    for (std::uint32_t i = 0; i < ws.robots._length; ++i) {
      if (ws.robots._buffer[i].robot_id == 3 && ws.robots._buffer[i].alive) saw_ros2_robot = true;
    }
    for (const int robot : {1, 3}) {
      herding_msgs::VelocityCommand c{};
      c.robot_id = static_cast<std::uint32_t>(robot);
      c.tick = ws.tick;
      c.linear = 0.05;
      c.angular = 0.5;
      agents.commands.write(c);
      commanded.insert({robot, ws.tick});
    }
  };
  agents.answer_until(
      drive,
      [&] {
        odom.write(sheep3_odometry());  // the ROS 2 robot reports every period while we wait
        return states >= 30 && saw_ros2_robot;
      },
      20.0, 0.01);
  ASSERT_GE(states, 30u) << bridge.output_tail();
  ASSERT_TRUE(saw_ros2_robot);
  Bool engage{};
  engage.data = true;
  estop.write(engage);
  // Acknowledged by the recorder's reader: in its cache, which the shutdown drains.
  ASSERT_TRUE(agents.commands.wait_for_acks(5.0));
  ASSERT_TRUE(estop.wait_for_acks(5.0));

  ASSERT_EQ(bridge.stop(SIGTERM, 2.0), 0) << bridge.output_tail();
  emulator.stop(SIGTERM, 2.0);
  EXPECT_NE(access(mcap.c_str(), F_OK), -1) << "no " << mcap << "\n" << bridge.output_tail();
  EXPECT_EQ(access((mcap + ".partial").c_str(), F_OK), -1) << "partial file left";

  const hr::McapFile f = hr::McapReader::read(mcap);
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.library, "robot_bridge");
  EXPECT_EQ(f.profile, "ros2");
  for (const auto& [id, schema] : f.schemas) EXPECT_EQ(schema.encoding, "ros2msg") << schema.name;
  const std::string js_dir = std::string(ROS2_BAG_JS_DIR);
  EXPECT_TRUE(access((js_dir + "/node_modules/@mcap/core").c_str(), F_OK) == 0)
      << js_dir << "/node_modules is missing: tools/setup runs npm ci there";
  std::string report;
  EXPECT_EQ(herding_testing::run({"node", js_dir + "/check_ros2_bag.js", mcap}, 60, &report), 0)
      << report;
  EXPECT_NE(report.find("/sheep3/odom "), std::string::npos) << report;
  Recorded r;
  decode_recording(f, &r);
  for (const char* t : {"/herding/world_state", "/clock", "/herding/arena_info", "/herding/cmd_vel",
                        "/herding/estop", "/sheep3/odom", "/sheep3/cmd_vel"}) {
    EXPECT_TRUE(r.channels.count(t)) << t;
  }
  ASSERT_FALSE(r.ticks.empty());
  EXPECT_EQ(r.ticks.front(), 0u);
  for (std::size_t i = 1; i < r.ticks.size(); ++i) ASSERT_EQ(r.ticks[i], r.ticks[i - 1] + 1) << i;
  EXPECT_GE(r.ticks.back(), last_tick);
  EXPECT_EQ(r.per_topic["/clock"], r.per_topic["/herding/world_state"]);
  EXPECT_EQ(r.per_topic["/herding/arena_info"], 1);
  EXPECT_EQ(r.commands, commanded);
  EXPECT_TRUE(r.estop_true);
  EXPECT_GE(r.per_topic["/sheep3/odom"], 1);
  EXPECT_GT(r.fastest_twist_mps, 0.0);  // the robot was driven before the e-stop
  ASSERT_TRUE(r.saw_twist);
  EXPECT_EQ(r.last_twist_linear_mps, 0.0);
  EXPECT_EQ(r.last_twist_angular_radps, 0.0);
}
