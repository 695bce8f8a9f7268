#include "process_configs.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace er = experiment_runner;

namespace {
const std::string kBase = R"(format_version: 1
name: t
seed: 3
safety_zone: {x_m: 0.75, y_m: 0.5, radius_m: 0.25}
robots:
  - {id: 1, role: dog, pose: {x_m: -0.9, y_m: 0.0}}
  - {id: 11, role: sheep, pose: {x_m: 0.0, y_m: -0.4}}
dogs:
  strategy: immune
  params: {immune: {alpha: 0.7}}
episode: {time_limit_s: 60}
)";

// The plan of `text` as `configs` makes it: processes started by hand, no recorder.
er::EpisodePlan unrecorded_plan(const std::string& text, const std::string& strategy = "") {
  er::EpisodeRequest request;
  request.recorded = false;
  request.strategy = strategy;
  return er::plan_episode(er::parse_scenario(text, "t.yaml"), request);
}
}  // namespace

// Tests that robot_model.dynamics reaches the world as physics.robot_dynamics.
TEST(ProcessConfigs, RobotDynamicsReachesTheWorld) {
  const auto w = er::ProcessConfigs::make(unrecorded_plan(kBase));
  EXPECT_NE(w.world_model_yaml.find("robot_dynamics: wheeled"), std::string::npos)
      << w.world_model_yaml;
  const auto p =
      er::ProcessConfigs::make(unrecorded_plan(kBase + "robot_model: {dynamics: planar}\n"));
  EXPECT_NE(p.world_model_yaml.find("robot_dynamics: planar"), std::string::npos)
      << p.world_model_yaml;
}

// Tests that the scenario's named wheel joints are handed to the world with its URDF.
TEST(ProcessConfigs, WheelJointsReachTheWorld) {
  const std::string shipped =
      std::string(SCENARIO_DIR) + "/../src/ode_world/urdf/mirosot_robot.urdf";
  const auto c = er::ProcessConfigs::make(
      unrecorded_plan(kBase + "robot_model: {urdf: " + shipped +
                      ", left_wheel_joint: left_wheel_joint, right_wheel_joint: "
                      "right_wheel_joint}\n"));
  EXPECT_NE(c.world_model_yaml.find("right_wheel_joint: right_wheel_joint"), std::string::npos)
      << c.world_model_yaml;
}

// Tests that the dogs' file names the planned strategy with its own parameters only (the one
// place a DDS dog learns it from), and that the seed reaches the world's and the agents' files.
TEST(ProcessConfigs, DogsFileNamesThePlannedStrategyAndSeeds) {
  const auto immune = er::ProcessConfigs::make(unrecorded_plan(kBase));
  EXPECT_NE(immune.dog_agent_yaml.find("name: immune"), std::string::npos) << immune.dog_agent_yaml;
  EXPECT_NE(immune.dog_agent_yaml.find("alpha: 0.7"), std::string::npos) << immune.dog_agent_yaml;
  const auto greedy = er::ProcessConfigs::make(unrecorded_plan(kBase, "greedy"));
  EXPECT_NE(greedy.dog_agent_yaml.find("name: greedy"), std::string::npos) << greedy.dog_agent_yaml;
  EXPECT_EQ(greedy.dog_agent_yaml.find("alpha"), std::string::npos) << greedy.dog_agent_yaml;
  EXPECT_NE(greedy.world_model_yaml.find("seed: 3"), std::string::npos);
  EXPECT_NE(greedy.dog_agent_yaml.find("seed: 3"), std::string::npos);
  EXPECT_NE(greedy.sheep_agent_yaml.find("seed: 3"), std::string::npos);
}

// Tests that the plan's memory folders reach the dogs' file, and that an unrecorded plan asks
// no agent to wait for a recorder.
TEST(ProcessConfigs, MemoryFoldersAndRecorderWait) {
  er::EpisodeRequest request;
  request.recorded = false;
  request.memory_load_dir = "mem/in";
  const auto plan = er::plan_episode(er::parse_scenario(kBase, "t.yaml"), request);
  const auto c = er::ProcessConfigs::make(plan);
  EXPECT_NE(c.dog_agent_yaml.find(plan.memory_load_dir), std::string::npos) << c.dog_agent_yaml;
  EXPECT_NE(c.dog_agent_yaml.find("command_readers: 0"), std::string::npos) << c.dog_agent_yaml;
  EXPECT_EQ(c.world_server_yaml.find("wait_for_start"), std::string::npos) << c.world_server_yaml;
}

// Tests that a real-time plan's rate (run --rate-factor) reaches the world's clock, and that a
// lockstep plan, or real time at 1, writes no rate.
TEST(ProcessConfigs, RateFactorReachesTheWorldsClock) {
  er::EpisodeRequest request;
  request.realtime = true;
  request.realtime_factor = 4.0;
  const auto fast =
      er::ProcessConfigs::make(er::plan_episode(er::parse_scenario(kBase, "t.yaml"), request));
  EXPECT_NE(fast.world_server_yaml.find("mode: realtime"), std::string::npos)
      << fast.world_server_yaml;
  EXPECT_NE(fast.world_server_yaml.find("realtime_factor: 4"), std::string::npos)
      << fast.world_server_yaml;
  request.realtime_factor = 1.0;
  const auto wall =
      er::ProcessConfigs::make(er::plan_episode(er::parse_scenario(kBase, "t.yaml"), request));
  EXPECT_EQ(wall.world_server_yaml.find("realtime_factor"), std::string::npos)
      << wall.world_server_yaml;
  EXPECT_EQ(
      er::ProcessConfigs::make(unrecorded_plan(kBase)).world_server_yaml.find("realtime_factor"),
      std::string::npos);
}

// Tests that lockstep dogs wait for a peer's previous-tick signal as long as that peer may be
// live (its liveliness lease), not the agents' default 0.05 s that a loaded machine overran,
// and that real-time dogs keep the default (a real-time world does not wait for them).
TEST(ProcessConfigs, LockstepDogsWaitForPeersAsLongAsTheirLease) {
  er::EpisodeRequest request;
  const auto lockstep =
      er::ProcessConfigs::make(er::plan_episode(er::parse_scenario(kBase, "t.yaml"), request));
  EXPECT_NE(lockstep.dog_agent_yaml.find("first_peer_wait_s: 0.5"), std::string::npos)
      << lockstep.dog_agent_yaml;
  EXPECT_EQ(lockstep.dog_agent_yaml.find("peer_wait_timeout_s"), std::string::npos)
      << "later ticks keep the short bound: " << lockstep.dog_agent_yaml;
  EXPECT_EQ(lockstep.sheep_agent_yaml.find("first_peer_wait_s"), std::string::npos);
  request.realtime = true;
  const auto realtime =
      er::ProcessConfigs::make(er::plan_episode(er::parse_scenario(kBase, "t.yaml"), request));
  EXPECT_EQ(realtime.dog_agent_yaml.find("first_peer_wait_s"), std::string::npos)
      << realtime.dog_agent_yaml;
}

// Tests that both agents' files list every robot of the scenario, a robot joining later too:
// what the agents refuse a WorldState of more or other robots by.
TEST(ProcessConfigs, AgentsKnowEveryRobotOfTheWorld) {
  std::string text = kBase;
  const std::string sheep = "  - {id: 11, role: sheep, pose: {x_m: 0.0, y_m: -0.4}}\n";
  text.insert(text.find(sheep) + sheep.size(),
              "  - {id: 12, role: sheep, joins_later: true, pose: {x_m: 0.1, y_m: 0.1}}\n");
  text += "events:\n  - {at_s: 3.0, action: spawn, robot: 12}\n";
  const auto c = er::ProcessConfigs::make(unrecorded_plan(text));
  EXPECT_NE(c.dog_agent_yaml.find("world_robots: [1, 11, 12]"), std::string::npos)
      << c.dog_agent_yaml;
  EXPECT_NE(c.sheep_agent_yaml.find("world_robots: [1, 11, 12]"), std::string::npos)
      << c.sheep_agent_yaml;
}
