// The physical experiment (2 dogs, 1 sheep, circular zone) through robot_bridge against the
// fleet emulator in real time, every part its own process as on the real field:
//   fleet_emulator <-UDP-> robot_bridge <-DDS-> dog_agent x2, sheep_agent
// The test only watches WorldState and judges the episode like the scenario does (sheep inside
// the zone for hold_time_s). Fails when herding_agents' executables are not installed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_testing/child_process.hpp"

namespace {

using Child = herding_testing::ChildProcess;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

}  // namespace

// Tests that the unchanged agents herd the emulated sheep into the circular zone through the
// bridge in real time (2 dogs, 1 sheep: the paper's physical experiment).
TEST(PhysicalScenario, TwoDogsOneSheepThroughBridge) {
  // HERDING_AGENTS_BIN_DIR (set by hand) wins over the workspace's install (set by ctest).
  const std::string agents =
      env_or("HERDING_AGENTS_BIN_DIR", env_or("ROBOT_BRIDGE_DEFAULT_AGENTS_DIR", ""));
  const std::string dog = env_or("HERDING_DOG_AGENT_EXE", agents + "/dog_agent");
  const std::string sheep = env_or("HERDING_SHEEP_AGENT_EXE", agents + "/sheep_agent");
  if (!executable(dog) || !executable(sheep)) {
    FAIL() << "herding_agents executables not installed (" << dog << ", " << sheep
           << "): build herding_agents first (it is a test dependency of robot_bridge)";
  }
  const std::string bridge_exe = env_or("ROBOT_BRIDGE_EXE", "");
  const std::string emulator_exe = env_or("ROBOT_BRIDGE_EMULATOR_EXE", "");
  ASSERT_TRUE(executable(bridge_exe) && executable(emulator_exe))
      << "set ROBOT_BRIDGE_EXE and ROBOT_BRIDGE_EMULATOR_EXE (ctest does)";
  const std::string scenarios = std::string(ROBOT_BRIDGE_SOURCE_DIR) + "/../../scenarios/fleet";
  // The shipped fleet file with test ports (between DDS domains' port ranges), so a demo on
  // the default ports does not disturb the test.
  std::ifstream in(scenarios + "/physical_2dogs_1sheep.yaml");
  ASSERT_TRUE(in) << scenarios;
  std::stringstream text;
  text << in.rdbuf();
  std::string fleet = text.str();
  for (auto [from, to] :
       {std::pair<std::string, std::string>{"10120", "10096"}, {"10121", "10097"}}) {
    const auto at = fleet.find(from);
    ASSERT_NE(at, std::string::npos);
    fleet.replace(at, from.size(), to);
  }
  char dir_template[] = "/tmp/robot_bridge_scenario_XXXXXX";
  const std::string dir = mkdtemp(dir_template);
  const std::string fleet_path = dir + "/fleet.yaml";
  std::ofstream(fleet_path) << fleet;

  herding_dds::Participant participant;
  herding_dds::Reader<herding_msgs::WorldState> world(
      participant, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState);
  herding_dds::WaitSet arrived(participant);
  arrived.attach_reader(world.handle(), 1);

  Child emulator({emulator_exe, "--fleet", fleet_path});
  // Unsecured: this test's own participant watches the WorldState (test_bridge_security
  // covers the secured default).
  Child bridge({bridge_exe, "--fleet", fleet_path, "--stats-period-s", "5", "--insecure"});
  Child dog1({dog, "--config", scenarios + "/agent_dog.yaml", "--robot-id", "1", "--insecure"});
  Child dog2({dog, "--config", scenarios + "/agent_dog.yaml", "--robot-id", "2", "--insecure"});
  Child sheep11(
      {sheep, "--config", scenarios + "/agent_sheep.yaml", "--robot-ids", "11", "--insecure"});

  const double zone_x = 0.0, zone_y = 0.0, zone_r = 0.25, hold_s = 1.0, limit_s = 60.0;
  const auto start = std::chrono::steady_clock::now();
  double inside_since = -1.0, sheep_x = NAN, sheep_y = NAN, stamp = 0.0;
  bool success = false;
  std::uint64_t states = 0;
  double sheep_start_distance_m = NAN;
  double dog_moved_m[2] = {0.0, 0.0};  // farthest from the start pose (noise-free measure)
  double dog_start[2][2] = {{NAN, NAN}, {NAN, NAN}};
  while (!success &&
         std::chrono::steady_clock::now() - start < std::chrono::duration<double>(limit_s)) {
    world.take_valid([&](const herding_msgs::WorldState& ws) {
      ++states;
      stamp = herding_msgs::to_seconds(ws.stamp);
      for (std::uint32_t i = 0; i < ws.robots._length; ++i) {
        const auto& r = ws.robots._buffer[i];
        if ((r.robot_id == 1 || r.robot_id == 2) && r.alive) {
          double* s0 = dog_start[r.robot_id - 1];
          if (std::isnan(s0[0])) {
            s0[0] = r.x;
            s0[1] = r.y;
          }
          double& moved = dog_moved_m[r.robot_id - 1];
          moved = std::max(moved, std::hypot(r.x - s0[0], r.y - s0[1]));
        }
        if (r.robot_id != 11 || !r.alive) continue;
        if (std::isnan(sheep_start_distance_m)) {
          sheep_start_distance_m = std::hypot(r.x - zone_x, r.y - zone_y);
        }
        sheep_x = r.x;
        sheep_y = r.y;
        const bool inside = std::hypot(r.x - zone_x, r.y - zone_y) <= zone_r;
        if (!inside) {
          inside_since = -1.0;
        } else if (inside_since < 0) {
          inside_since = stamp;
        } else if (stamp - inside_since >= hold_s) {
          success = true;
        }
      }
    });
    arrived.wait(0.1);
    if (!emulator.running() || !bridge.running()) break;
  }
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool processes_ok = emulator.running() && bridge.running() && dog1.running() &&
                            dog2.running() && sheep11.running();
  RecordProperty("episode_s", std::to_string(took_s));
  std::printf(
      "scenario: success %d after %.1f s wall, %llu world states, sheep from %.3f m off the "
      "zone centre to (%.3f, %.3f), dogs went %.2f m and %.2f m from their starts\n",
      success, took_s, static_cast<unsigned long long>(states), sheep_start_distance_m, sheep_x,
      sheep_y, dog_moved_m[0], dog_moved_m[1]);
  // The sheep started well outside the zone and the dogs really drove: a success is herding.
  EXPECT_GT(sheep_start_distance_m, zone_r + 0.2);
  EXPECT_GT(std::max(dog_moved_m[0], dog_moved_m[1]), 0.2);
  EXPECT_TRUE(processes_ok) << "bridge:\n"
                            << bridge.output_tail() << "\nemulator:\n"
                            << emulator.output_tail() << "\ndog1:\n"
                            << dog1.output_tail();
  EXPECT_GT(states, 50u);
  EXPECT_TRUE(success) << "sheep at (" << sheep_x << ", " << sheep_y << ") after " << took_s
                       << " s\nbridge:\n"
                       << bridge.output_tail() << "\ndog1:\n"
                       << dog1.output_tail() << "\nsheep:\n"
                       << sheep11.output_tail();
}
