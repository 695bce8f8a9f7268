// Real agent processes over real DDS against the test-only lockstep test world
// (lockstep_test_world, point kinematics): two dog_agents and one sheep_agent.
#include <gtest/gtest.h>

#include <memory>

#include "agents_test_util.hpp"

using namespace agents_test;

namespace {
const char* kConfig = R"(
seed: 3
strategy: {name: immune}
sheep_model: {name: paper}
perception: {detection_range_m: 3.0}
comm: {liveliness_lease_s: 0.5, peer_wait_timeout_s: 0.2, start_with_dogs: [1, 2]}
)";

std::vector<std::string> world_args(const std::string& trace, std::uint32_t session,
                                    std::uint64_t max_ticks) {
  return {env("HERDING_TEST_WORLD"),
          "--dog",
          "1,-0.5,-0.3,0",
          "--dog",
          "2,-0.5,0.3,0",
          "--sheep",
          "10,0.0,0.0,0",
          "--wait-for",
          "3",
          "--max-ticks",
          std::to_string(max_ticks),
          "--session",
          std::to_string(session),
          "--trace",
          trace,
          "--deadline",
          "2.0"};
}

struct Agents {
  std::vector<std::unique_ptr<ChildProcess>> processes;  // the dogs' first
  // dogs_in_one_process: one dog_agent --robot-ids 1,2 instead of one process per dog.
  explicit Agents(const std::string& config, bool dogs_in_one_process = false) {
    const auto start = [this](std::vector<std::string> argv) {
      processes.push_back(std::make_unique<ChildProcess>(argv));
    };
    if (dogs_in_one_process) {
      start({env("HERDING_DOG_AGENT"), "--config", config, "--robot-ids", "1,2", "--insecure"});
    } else {
      for (const char* id : {"1", "2"}) {
        start({env("HERDING_DOG_AGENT"), "--config", config, "--robot-id", id, "--insecure"});
      }
    }
    start({env("HERDING_SHEEP_AGENT"), "--config", config, "--robot-ids", "10", "--insecure"});
  }
  // Stops them all; what they said, their exit lines too, stays readable.
  void stop() {
    for (auto& p : processes) p->stop(SIGTERM, 5.0);
  }
  std::string first_dog_output() const { return processes[0]->output(); }
};
}  // namespace

// Tests that two dog processes and one sheep process bring the sheep into the zone in lockstep,
// with no peer-wait timeout, and that a second identical run (agents started afresh) produces a
// bit-identical command trace: lockstep decisions are deterministic.
TEST(AgentsLockstep, TwoDogsOneSheepPenInZoneDeterministically) {
  const std::string config = write_file("lockstep.yaml", kConfig);
  std::string traces[2];
  for (int run = 0; run < 2; ++run) {
    traces[run] = tmp("trace" + std::to_string(run) + ".txt");
    ChildProcess world(world_args(traces[run], 1, 3000));
    std::string log;
    {
      Agents agents(config);
      ASSERT_EQ(world.wait_exit(60.0), 0) << world.output();
      agents.stop();
      log = agents.first_dog_output();
    }
    const std::string out = world.output();
    EXPECT_NE(out.find("RESULT penned=1"), std::string::npos) << out;
    EXPECT_NE(out.find("deadline_misses=0"), std::string::npos) << out;
    EXPECT_NE(log.find("peer dog 2 joined"), std::string::npos) << log;
    EXPECT_NE(log.find("peer_wait_timeouts=0"), std::string::npos) << log;
  }
  const std::string a = slurp(traces[0]), b = slurp(traces[1]);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "two lockstep runs of the same episode differ";
}

// Tests that agents survive a world restart: a first world (session 1) is stopped mid-episode,
// a second one (session 2) starts from tick 0 and the same agent processes rejoin its lockstep
// and finish the episode.
TEST(AgentsLockstep, AgentsRejoinAfterWorldRestart) {
  const std::string config = write_file("restart.yaml", kConfig);
  Agents agents(config);
  ChildProcess first(world_args(tmp("trace_s1.txt"), 1, 40));
  EXPECT_EQ(first.wait_exit(60.0), 3) << first.output();  // max ticks reached mid-episode
  EXPECT_NE(first.output().find("RESULT penned=0 tick=40"), std::string::npos) << first.output();
  ChildProcess second(world_args(tmp("trace_s2.txt"), 2, 3000));
  EXPECT_EQ(second.wait_exit(60.0), 0) << second.output();
  EXPECT_NE(second.output().find("RESULT penned=1"), std::string::npos) << second.output();
  agents.stop();
  const std::string log = agents.first_dog_output();
  EXPECT_NE(log.find("world session changed 1 -> 2"), std::string::npos) << log;
  EXPECT_NE(log.find("sessions=2"), std::string::npos) << log;
}

// Tests that two dogs run by one dog_agent process (--robot-ids 1,2) herd like two dog
// processes: they hear each other as peers, pen the sheep with no peer-wait timeout, and the
// command trace is bit-identical to the one of two processes.
TEST(AgentsLockstep, TwoDogsInOneProcessMatchTwoProcesses) {
  const std::string config = write_file("one_process.yaml", kConfig);
  std::string traces[2];
  for (int run = 0; run < 2; ++run) {
    const bool one_process = run == 1;
    traces[run] = tmp("trace_mode" + std::to_string(run) + ".txt");
    ChildProcess world(world_args(traces[run], 1, 3000));
    std::string dog_log;
    {
      Agents agents(config, one_process);
      ASSERT_EQ(world.wait_exit(60.0), 0) << world.output();
      agents.stop();
      dog_log = agents.first_dog_output();
    }
    EXPECT_NE(world.output().find("RESULT penned=1"), std::string::npos) << world.output();
    if (one_process) {
      EXPECT_NE(dog_log.find("2 dogs in one process"), std::string::npos) << dog_log;
      EXPECT_NE(dog_log.find("peer dog 2 joined"), std::string::npos) << dog_log;
      EXPECT_NE(dog_log.find("peer dog 1 joined"), std::string::npos) << dog_log;
      // Both dogs' exit lines, each without a peer-wait timeout.
      std::size_t exits = 0;
      for (std::size_t at = dog_log.find("peer_wait_timeouts=0"); at != std::string::npos;
           at = dog_log.find("peer_wait_timeouts=0", at + 1)) {
        ++exits;
      }
      EXPECT_EQ(exits, 2u) << dog_log;
    }
  }
  const std::string a = slurp(traces[0]), b = slurp(traces[1]);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, b) << "two dogs in one process decided differently from two processes";
}
