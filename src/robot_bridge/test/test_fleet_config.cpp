#include "robot_bridge/fleet_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

using robot_bridge::FleetConfigError;
using robot_bridge::FrameKey;
using robot_bridge::parse_fleet_config;

namespace {
// The error text of parsing `yaml`, or "" when it parses.
std::string error_of(const std::string& yaml) {
  try {
    parse_fleet_config(yaml, "fleet.yaml");
  } catch (const FleetConfigError& e) {
    return e.what();
  }
  return "";
}
const char* kMinimal = "robots:\n  - {id: 1, role: dog, transport: udp}\n";
}  // namespace

// Tests that the shipped example fleets load with the documented values.
TEST(FleetConfig, LoadsShippedExamples) {
  const auto udp = robot_bridge::load_fleet_config(std::string(ROBOT_BRIDGE_SOURCE_DIR) +
                                                   "/config/fleet_udp_example.yaml");
  ASSERT_EQ(udp.robots.size(), 3u);
  EXPECT_EQ(udp.robots[2].id, 10u);
  EXPECT_EQ(udp.robots[2].role, robot_bridge::Role::kSheep);
  EXPECT_DOUBLE_EQ(udp.robots[2].limits.max_linear_mps, 0.3);
  EXPECT_EQ(udp.udp.vision_bind.port, 10120);
  EXPECT_EQ(udp.udp.radio_target.address, "127.0.0.1");
  EXPECT_DOUBLE_EQ(udp.emulator.start_poses.at(2).y_m, -0.5);
  EXPECT_NEAR(udp.safety.geofence.x_max_m, 1.1 - 0.04, 1e-12);
  const auto ros = robot_bridge::load_fleet_config(std::string(ROBOT_BRIDGE_SOURCE_DIR) +
                                                   "/config/fleet_ros2_example.yaml");
  ASSERT_EQ(ros.robots.size(), 3u);
  EXPECT_EQ(ros.robots[1].ros_namespace, "dog2");
  EXPECT_EQ(ros.robots[1].pose_source, robot_bridge::PoseSource::kPoseStamped);
  EXPECT_EQ(ros.robots[0].pose_source, robot_bridge::PoseSource::kOdometry);
}

// Tests that defaults apply when only robots are given (watchdog 0.5 s, loopback UDP).
TEST(FleetConfig, DefaultsAreDocumentedOnes) {
  const auto c = parse_fleet_config(kMinimal, "fleet.yaml");
  EXPECT_DOUBLE_EQ(c.safety.command_timeout_s, 0.5);
  EXPECT_EQ(c.udp.vision_bind.address, "127.0.0.1");
  EXPECT_EQ(c.safety.stale_frames, 5);
  EXPECT_DOUBLE_EQ(c.udp.resync_silence_s, 1.0);
  EXPECT_EQ(c.udp.max_vision_jump(), 100u);  // 2 x 50 Hz x 1 s
  EXPECT_FALSE(c.udp.auth_key.has_value());
  EXPECT_DOUBLE_EQ(c.bridge.world_state_max_rate_hz, 100.0);
}

// Tests that udp.auth_key_file loads the key, resolved against the fleet file's folder.
TEST(FleetConfig, LoadsTheAuthKeyFileBesideTheFleetFile) {
  const std::string dir = ::testing::TempDir() + "fleet_key_test";
  std::filesystem::create_directories(dir);
  const std::string key_path = dir + "/fleet.key";
  std::ofstream(key_path) << std::string(64, 'e') << "\n";
  std::filesystem::permissions(
      key_path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const auto c = parse_fleet_config(
      "udp: {auth_key_file: fleet.key}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
      "fleet.yaml", dir);
  EXPECT_EQ(c.udp.auth_key_file, key_path);
  ASSERT_TRUE(c.udp.auth_key.has_value());
  const std::uint8_t byte = 7;
  EXPECT_EQ(c.udp.auth_key->mac(&byte, 1), FrameKey::from_hex(std::string(64, 'e')).mac(&byte, 1));
  // With the key, a link off loopback is accepted (without one it is refused: the table below).
  const auto off_loopback = parse_fleet_config(
      "udp: {auth_key_file: fleet.key, vision_bind: 0.0.0.0:9000, allow_non_loopback: true}\n"
      "robots:\n  - {id: 1, role: dog, transport: udp}\n",
      "fleet.yaml", dir);
  EXPECT_EQ(off_loopback.udp.vision_bind.address, "0.0.0.0");
  std::filesystem::remove_all(dir);
}

// Tests that errors name the file, the line and the key.
TEST(FleetConfig, ErrorsNameFileLineAndKey) {
  const std::string e = error_of(
      "robots:\n"
      "  - id: 1\n"
      "    role: dog\n"
      "    transport: udp\n"
      "    limits: {max_linear_mps: fast}\n");
  EXPECT_NE(e.find("fleet.yaml:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("robots[0].limits.max_linear_mps"), std::string::npos) << e;
  EXPECT_NE(e.find("fast"), std::string::npos) << e;
}

// Tests that unknown keys are rejected instead of ignored.
TEST(FleetConfig, RejectsUnknownKeys) {
  const std::string e = error_of(std::string(kMinimal) + "safety: {comand_timeout_s: 1}\n");
  EXPECT_NE(e.find("fleet.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("safety.comand_timeout_s"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

// Tests that each kind of bad value is refused with its key named.
TEST(FleetConfig, RejectsBadValues) {
  struct Case {
    const char* yaml;
    const char* expect;
  };
  const Case cases[] = {
      {"robots: []\n", "robots"},
      {"bridge: {rate_hz: 1}\n", "fleet.yaml:1:1: robots: missing (required)"},
      {"robots:\n  - {id: 1, role: cat, transport: udp}\n", "expected dog or sheep"},
      {"robots:\n  - {id: 1, role: dog, transport: wifi}\n", "expected ros2 or udp"},
      {"robots:\n  - {id: 1, role: dog, transport: udp}\n  - {id: 1, role: dog, transport: udp}\n",
       "duplicate robot id 1"},
      {"robots:\n  - {id: -3, role: dog, transport: udp}\n", "robots[0].id"},
      {"robots:\n  - {id: 1.5, role: dog, transport: udp}\n",
       "robots[0].id: expected a whole number"},
      {"robots:\n  - {id: 1, role: dog, transport: ros2}\n", "robots[0].namespace"},
      {"robots:\n  - {id: 1, role: dog, transport: ros2, namespace: '9bad'}\n",
       "not a valid ROS 2 namespace"},
      {"robots:\n  - {id: 1, role: dog, transport: udp, limits: {max_linear_mps: .nan}}\n",
       "got '.nan'"},
      {"robots:\n  - {id: 1, role: dog, transport: udp, limits: {max_linear_mps: -1}}\n",
       "out of range"},
      {"udp: {vision_bind: 10.0.0.5:9000}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "allow_non_loopback"},
      {"udp: {vision_bind: 10.0.0.5:9000, allow_non_loopback: true}\nrobots:\n  - {id: 1, role: "
       "dog, transport: udp}\n",
       "udp.auth_key_file: required on a non-loopback link (vision_bind 10.0.0.5"},
      {"udp: {vision_bind: '127.0.0.1:99999'}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "port"},
      {"udp: {vision_bind: localhost}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "address:port"},
      {"arena: {x_min_m: 1, x_max_m: 0}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "x_min_m must be < x_max_m"},
      {"emulator: {start_poses: {7: [0, 0, 0]}}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "no robot with this id"},
      {"emulator: {start_poses: {1: [0, 0]}}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "[x_m, y_m, yaw_rad]"},
      {"robots: {id: 1}\n", "non-empty list"},
      {"robots:\n  - [1, 2]\n", "fleet.yaml:2:5: robots[0]: expected a map, got a list"},
      {"robots:\n  - {id: 1, role: dog, transport: udp\n", "not valid YAML"},
      {"a: &x [*x]\n", "fleet.yaml"},
      {"udp: {auth_key_file: /nonexistent/fleet.key}\nrobots:\n  - {id: 1, role: dog, transport: "
       "udp}\n",
       "fleet.yaml:1:22: udp.auth_key_file: /nonexistent/fleet.key: cannot read key file"},
      {"udp: {resync_silence_s: 0}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "udp.resync_silence_s"},
      {"bridge: {world_state_max_rate_hz: 30}\nrobots:\n  - {id: 1, role: dog, transport: udp}\n",
       "bridge.world_state_max_rate_hz: below udp.camera_rate_hz"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.yaml);
    EXPECT_NE(e.find(c.expect), std::string::npos) << "yaml:\n" << c.yaml << "error: " << e;
    EXPECT_EQ(e.rfind("fleet.yaml", 0), 0u) << e;
  }
}

// Tests that a missing file is a clear error, not a crash.
TEST(FleetConfig, MissingFileIsAnError) {
  try {
    robot_bridge::load_fleet_config("/nonexistent/fleet.yaml");
    FAIL() << "no error";
  } catch (const FleetConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/fleet.yaml"), std::string::npos);
  }
}

// Tests that an emulator world path is resolved against the fleet file's directory.
TEST(FleetConfig, ResolvesEmulatorWorldPath) {
  const auto c = parse_fleet_config(std::string(kMinimal) + "emulator: {world_config: w.yaml}\n",
                                    "fleet.yaml", "/etc/herding");
  EXPECT_EQ(c.emulator.world_config, "/etc/herding/w.yaml");
}

// Tests that the arena takes ode_world's keys (corner triangles, obstacles with an optional
// height), and that a bad obstacle or an impossible corner is an error naming its key.
TEST(FleetConfig, ArenaTakesCornersAndObstaclesLikeTheWorldFile) {
  const auto c = parse_fleet_config(std::string("arena:\n  corner_triangle_m: 0.05\n"
                                                "  obstacles:\n"
                                                "    - {x_m: -0.3, y_m: 0.1, radius_m: 0.05}\n"
                                                "    - {x_m: 0.2, y_m: -0.3, radius_m: 0.07, "
                                                "height_m: 0.1}\n") +
                                        kMinimal,
                                    "fleet.yaml");
  EXPECT_DOUBLE_EQ(c.arena.corner_triangle_m, 0.05);
  ASSERT_EQ(c.arena.obstacles.size(), 2u);
  EXPECT_DOUBLE_EQ(c.arena.obstacles[0].circle.y_m, 0.1);
  EXPECT_DOUBLE_EQ(c.arena.obstacles[0].height_m, 0.05);  // ode_world's default
  EXPECT_DOUBLE_EQ(c.arena.obstacles[1].circle.radius_m, 0.07);
  EXPECT_DOUBLE_EQ(c.arena.obstacles[1].height_m, 0.1);
  const auto d = parse_fleet_config(kMinimal, "fleet.yaml");
  EXPECT_DOUBLE_EQ(d.arena.corner_triangle_m, 0.07);  // the MiroSot field, as in ode_world
  EXPECT_TRUE(d.arena.obstacles.empty());

  struct Case {
    const char* yaml;
    const char* expect;
  };
  const Case cases[] = {
      {"arena: {obstacles: {x_m: 0}}\n", "fleet.yaml:1:20: arena.obstacles: expected a list"},
      {"arena: {obstacles: [{x_m: 0, y_m: 0}]}\n",
       "fleet.yaml:1:21: arena.obstacles[0].radius_m: missing"},
      {"arena: {obstacles: [{x_m: 0, y_m: 0, radius_m: -1}]}\n",
       "fleet.yaml:1:48: arena.obstacles[0].radius_m: out of range"},
      {"arena: {obstacles: [{x_m: 0, y_m: 0, radius_m: 0.1, colour: red}]}\n",
       "fleet.yaml:1:53: arena.obstacles[0].colour: unknown key"},
      {"arena: {corner_triangle_m: 1.0}\n", "fleet.yaml: arena: corner_triangle_m must be"},
      {"arena: {wall_thickness_m: 0}\n", "arena.wall_thickness_m: out of range"},
  };
  for (const Case& k : cases) {
    const std::string e = error_of(std::string(k.yaml) + kMinimal);
    EXPECT_NE(e.find(k.expect), std::string::npos) << "yaml:\n" << k.yaml << "error: " << e;
  }
}

// Tests that a ros2 robot's odom_frame (the pose of its odometry frame in the arena) is read,
// defaults to the identity, and is refused on a udp robot.
TEST(FleetConfig, ReadsOdomFrameOfRos2Robots) {
  const auto c = parse_fleet_config(
      "robots:\n"
      "  - {id: 1, role: dog, transport: ros2, namespace: d1,\n"
      "     odom_frame: {x_m: -0.8, y_m: 0.5, yaw_rad: 1.5707963267948966}}\n"
      "  - {id: 2, role: dog, transport: ros2, namespace: d2}\n",
      "fleet.yaml");
  EXPECT_DOUBLE_EQ(c.robots[0].odom_frame.x_m, -0.8);
  EXPECT_DOUBLE_EQ(c.robots[0].odom_frame.yaw_rad, 1.5707963267948966);
  EXPECT_DOUBLE_EQ(c.robots[1].odom_frame.x_m, 0.0);
  EXPECT_NE(error_of("robots:\n  - {id: 1, role: dog, transport: udp,\n"
                     "     odom_frame: {x_m: 0, y_m: 0}}\n")
                .find("odom_frame: only for ros2 robots"),
            std::string::npos);
  EXPECT_NE(error_of("robots:\n  - {id: 1, role: dog, transport: ros2, namespace: d,\n"
                     "     odom_frame: {x_m: 0}}\n")
                .find("y_m"),
            std::string::npos);
}

// Tests that an odometry pose is composed with its frame's pose in the arena, as map->odom.
TEST(OdomFrame, ComposesOdometryWithTheFramePose) {
  const robot_bridge::OdomFrame f{-0.8, 0.5, M_PI / 2};
  const auto origin = f.to_arena(0.0, 0.0, 0.0);
  EXPECT_NEAR(origin.x_m, -0.8, 1e-12);
  EXPECT_NEAR(origin.y_m, 0.5, 1e-12);
  EXPECT_NEAR(origin.yaw_rad, M_PI / 2, 1e-12);
  const auto ahead = f.to_arena(0.1, 0.0, M_PI);  // 10 cm along odom x = arena +y
  EXPECT_NEAR(ahead.x_m, -0.8, 1e-12);
  EXPECT_NEAR(ahead.y_m, 0.6, 1e-12);
  EXPECT_NEAR(ahead.yaw_rad, -M_PI / 2, 1e-12);  // wrapped into (-pi, pi]
  const auto same = robot_bridge::OdomFrame{}.to_arena(0.3, 0.1, 0.5);
  EXPECT_DOUBLE_EQ(same.x_m, 0.3);
  EXPECT_DOUBLE_EQ(same.y_m, 0.1);
  EXPECT_DOUBLE_EQ(same.yaw_rad, 0.5);
}
