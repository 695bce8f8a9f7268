// The in-process engine against the deployed system: the same scenario seeds run in one
// process and as DDS processes in lockstep must give identical results (engine_parity.hpp
// says why exactness is the right bar).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "dds_heartbeat.hpp"
#include "engine_parity.hpp"
#include "herding_dds/domain_config.hpp"
#include "herding_scenario/episode_plan.hpp"
#include "inproc_episode.hpp"

namespace er = experiment_runner;
namespace fs = std::filesystem;

namespace {

std::string out_dir(const std::string& name) {
  return ::testing::TempDir() + "/parity_" + std::to_string(::getpid()) + "_" + name;
}

er::Scenario parity_scenario(const std::string& file) {
  return er::load_scenario(std::string(PARITY_DIR) + "/" + file);
}

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

er::DdsEpisodeOptions dds_options() {
  er::DdsEpisodeOptions o;
  o.verbose = false;
  o.record = false;
  return o;
}

// The plan of `seed` with `strategy` on `s`, as experiment_runner parity makes it.
er::EpisodePlan plan(const er::Scenario& s, std::uint64_t seed, const std::string& strategy) {
  er::EpisodeRequest request;
  request.seed = seed;
  request.strategy = strategy;
  return er::plan_episode(s, request);
}

const std::vector<std::string> kStrategies = {"immune", "immune-dynamic", "greedy", "strombom",
                                              "lama2023"};

// Runs every built-in strategy on `file` for seeds 1..3 and expects identical results.
void expect_parity(const std::string& file) {
  const er::Scenario s = parity_scenario(file);
  const std::string dir = out_dir(s.name);
  for (const auto& strategy : kStrategies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const er::ParityResult r =
          er::check_engine_parity(plan(s, seed, strategy), dir, dds_options());
      std::string why;
      for (const auto& d : r.differences) why += "\n  " + d;
      EXPECT_TRUE(r.agree()) << file << " " << strategy << " seed " << seed << ":" << why;
    }
  }
}

}  // namespace

// Tests that noisy perception, a limited detection range, a sensor-noise window and lost
// signals give the same episode in process and over DDS, for every built-in strategy.
TEST(EngineParity, NoisyPerceptionAndLimitedRange) { expect_parity("noisy_limited_range.yaml"); }

// Tests that a dog that fails (an obstacle only the dogs that perceive it avoid) and comes
// back gives the same episode in process and over DDS.
TEST(EngineParity, DogFailure) { expect_parity("dog_failure.yaml"); }

// Tests that a sheep joining mid-episode, with a seeded sheep model, gives the same episode in
// process and over DDS (the seeds of the sheep models are derived once, by the agents' code).
TEST(EngineParity, JoiningSheepWithSeededModel) { expect_parity("sheep_joins.yaml"); }

// Tests that a layout drawn per seed (dogs, sheep and the safety zone) is the same in process
// and over DDS, and that the zone does move between seeds.
TEST(EngineParity, RandomZoneAndPlacement) {
  expect_parity("random_layout.yaml");
  const er::Scenario s = parity_scenario("random_layout.yaml");
  const auto a = er::scenario_for_seed(s, 1).arena.safety_zone,
             b = er::scenario_for_seed(s, 2).arena.safety_zone;
  EXPECT_NE(a.x_m, b.x_m);
  const auto j = summary(out_dir(s.name) + "/immune_seed1/dds");
  EXPECT_EQ(j["zone"]["x_m"].get<double>(), a.x_m);
  EXPECT_EQ(j["zone"]["y_m"].get<double>(), a.y_m);
}

// Tests that planar robots (one body each on the floor plane) give the same episode in process
// and over DDS, in a start dense enough that they push each other, and that the world both
// engines built is the planar one.
TEST(EngineParity, PlanarRobots) {
  const er::Scenario s = parity_scenario("planar_robots.yaml");
  const std::string dir = out_dir(s.name);
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const er::ParityResult r = er::check_engine_parity(plan(s, seed, "immune"), dir, dds_options());
    std::string why;
    for (const auto& d : r.differences) why += "\n  " + d;
    EXPECT_TRUE(r.agree()) << "seed " << seed << ":" << why;
  }
  for (const char* engine : {"inproc", "dds"}) {
    std::ifstream in(dir + "/immune_seed1/" + engine + "/config/world_model.yaml");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("robot_dynamics: planar"), std::string::npos) << engine;
  }
}

// Tests that a dense flock (210 robots) gives the same episode over DDS with the bus's
// heartbeat at 100 ms, as experiment_runner chooses for it: no WorldState lost on the way
// (the runner once missed ticks of a 510-robot flock so, and judged a degraded episode).
TEST(EngineParity, DenseFlockWithTheSlowHeartbeat) {
  const er::Scenario s = parity_scenario("dense_flock.yaml");
  unsetenv("CYCLONEDDS_URI");
  unsetenv(herding_dds::kHeartbeatEnv);
  ASSERT_EQ(er::choose_dds_heartbeat(s.robots.size()), er::kDenseFlockHeartbeatMs);
  const er::ParityResult r =
      er::check_engine_parity(plan(s, 1, "immune_plus"), out_dir(s.name), dds_options());
  unsetenv(herding_dds::kHeartbeatEnv);
  std::string why;
  for (const auto& d : r.differences) why += "\n  " + d;
  EXPECT_TRUE(r.agree()) << why;
}

// Tests that greedy dogs' allocation switches come from what they decided, identically in
// both engines, and are not the zero an empty heartbeat used to report over DDS.
TEST(EngineParity, GreedyAllocationSwitchesAreCountedOverDds) {
  const er::Scenario s = parity_scenario("noisy_limited_range.yaml");
  const std::string dir = out_dir("greedy_switches");
  int switches = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto r = er::check_engine_parity(plan(s, seed, "greedy"), dir, dds_options());
    ASSERT_TRUE(r.agree()) << r.differences.front();
    const std::string base = dir + "/greedy_seed" + std::to_string(seed);
    const int dds = summary(base + "/dds")["allocation_switches_total"].get<int>();
    EXPECT_EQ(dds, summary(base + "/inproc")["allocation_switches_total"].get<int>());
    for (const auto& [name, dog] : summary(base + "/dds")["dogs"].items()) {
      EXPECT_FALSE(dog["allocation_switches"].is_null()) << name;
    }
    switches += dds;
  }
  EXPECT_GT(switches, 0) << "greedy never switched in 3 noisy episodes: no target on the bus?";
}

// Tests that the comparison catches a change on one side only: the DDS agents perceive with
// other noise than the in-process run, which must show as a difference.
TEST(EngineParity, APerceptionChangeOnOneSideIsCaught) {
  er::Scenario s = parity_scenario("noisy_limited_range.yaml");
  const std::string dir = out_dir("one_sided");
  er::InprocEpisodeOptions in;
  in.out_dir = dir + "/inproc";
  ASSERT_NE(er::run_inproc_episode(plan(s, 1, ""), in).outcome, er::Outcome::kError);
  s.dogs.perception.bearing_noise_std_rad *= 1.01;
  er::DdsEpisodeOptions d = dds_options();
  d.out_dir = dir + "/dds";
  ASSERT_NE(er::run_dds_episode(plan(s, 1, ""), d).outcome, er::Outcome::kError);
  EXPECT_FALSE(er::compare_episode_results(in.out_dir, d.out_dir).empty());
}

// Tests that the comparison reads every trajectory row exactly: one changed digit is a
// difference, and identical folders have none.
TEST(EngineParity, ComparisonIsExact) {
  const std::string a = out_dir("exact_a"), b = out_dir("exact_b");
  for (const auto& d : {a, b}) {
    fs::create_directories(d);
    std::ofstream(d + "/summary.json") << R"({"outcome":"success","ticks":3,"wall_time_s":1})";
  }
  std::ofstream(a + "/trajectories.csv") << "tick,x\n0,0.100000001\n";
  std::ofstream(b + "/trajectories.csv") << "tick,x\n0,0.100000002\n";
  EXPECT_EQ(er::compare_episode_results(a, b).size(), 1u);
  std::ofstream(b + "/trajectories.csv") << "tick,x\n0,0.100000001\n";
  EXPECT_TRUE(er::compare_episode_results(a, b).empty()) << "wall_time_s is not the episode";
}

namespace {

// A one-dog, one-sheep scene with `teams` (the dogs:/sheep: sections and more), the throwing
// plugin loaded: the fault cases' scenario.
er::Scenario fault_scenario(const std::string& name, const std::string& teams) {
  return er::parse_scenario(
      "format_version: 1\nname: " + name +
          "\nseed: 1\n"
          "arena: {x_min_m: -1.1, x_max_m: 1.1, y_min_m: -0.9, y_max_m: 0.9}\n"
          "safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}\n"
          "plugins: [\"" THROWING_PLUGIN
          "\"]\n"
          "robots:\n"
          "  - {id: 1, role: dog, name: D1, pose: {x_m: -0.9, y_m: 0.0}}\n"
          "  - {id: 11, role: sheep, name: S1, pose: {x_m: 0.0, y_m: -0.4}}\n"
          "episode: {time_limit_s: 5, hold_time_s: 1.0}\n" +
          teams,
      name + ".yaml");
}

// Runs `s` in both engines and expects the same fault ending: `outcome` in both, the same
// reason (holding `reason_part`), degraded alike.
void expect_fault_parity(const er::Scenario& s, er::Outcome outcome, const std::string& reason_part,
                         er::DdsEpisodeOptions dds) {
  const std::string dir = out_dir(s.name);
  const er::ParityResult r = er::check_engine_parity(plan(s, 1, ""), dir, dds);
  EXPECT_EQ(r.inproc, outcome) << er::to_string(r.inproc);
  EXPECT_EQ(r.dds, outcome) << er::to_string(r.dds);
  std::string why;
  for (const auto& d : r.differences) why += "\n  " + d;
  EXPECT_TRUE(r.agree()) << s.name << ":" << why;
  const std::string base = dir + "/" + s.dogs.strategy + "_seed1";
  for (const char* engine : {"inproc", "dds"}) {
    const auto j = summary(base + "/" + engine);
    EXPECT_NE(j["reason"].get<std::string>().find(reason_part), std::string::npos)
        << engine << ": " << j["reason"];
  }
}

}  // namespace

// Tests that a dog strategy that throws in decide() ends the episode `error` (exit 4) with the
// same reason in both engines, naming the strategy, the robot and the tick; over DDS it ran on
// to the time limit with every command a stop (issue 28).
TEST(EngineParity, ThrowingStrategyEndsBothEnginesAsError) {
  const er::Scenario s =
      fault_scenario("fault_throwing_strategy",
                     "dogs: {strategy: test-throws, params: {test-throws: {throw_at_s: 0.3}}}\n");
  expect_fault_parity(s, er::Outcome::kError,
                      "dog strategy 'test-throws' (robot 1) threw at tick 15: decide() failed",
                      dds_options());
}

// Tests that a sheep model that throws ends the episode `error` with the same reason in both
// engines, naming the model, its robots and the tick.
TEST(EngineParity, ThrowingSheepModelEndsBothEnginesAsError) {
  const er::Scenario s = fault_scenario(
      "fault_throwing_sheep",
      "sheep: {model: test-throws-sheep, params: {test-throws-sheep: {throw_at_s: 0.3}}}\n");
  expect_fault_parity(s, er::Outcome::kError,
                      "sheep model 'test-throws-sheep' (robot 11) threw at tick 15", dds_options());
}

// Tests that a world that stalls (a tick of 10000 physics steps, longer than a 20 ms stall
// limit) ends both engines `error` with the same reason, at the same tick.
TEST(EngineParity, WorldThatStallsEndsBothEnginesAsError) {
  const er::Scenario s =
      fault_scenario("fault_world_stalls", "clock: {physics_rate_hz: 10000, control_rate_hz: 1}\n");
  er::DdsEpisodeOptions dds = dds_options();
  dds.stall_timeout_s = 0.02;
  expect_fault_parity(s, er::Outcome::kError, "world stalled: no new tick for 20 ms", dds);
}

// Tests that an agent process killed by the scenario (events: kill_agent) ends both engines
// `child_failed` (exit 3) at the same tick with the same reason, the fault counted.
TEST(EngineParity, KilledAgentEndsBothEnginesAsChildFailed) {
  const er::Scenario s = fault_scenario("fault_killed_agent",
                                        "events:\n  - {at_s: 0.5, action: kill_agent, robot: 1}\n");
  expect_fault_parity(s, er::Outcome::kChildFailed, "dog_agent[1] killed at tick 25",
                      dds_options());
  const std::string base = out_dir(s.name) + "/immune_seed1";
  for (const char* engine : {"inproc", "dds"}) {
    const auto j = summary(base + "/" + engine);
    EXPECT_EQ(j["faults"].value("agent_killed", 0), 1) << engine << ": " << j["faults"];
    EXPECT_EQ(j["ticks"], 26) << engine << ": judged up to the kill's tick, no further";
  }
}
