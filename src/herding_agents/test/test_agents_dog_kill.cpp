// A dog process is SIGKILLed mid-episode: its peer must notice within the liveliness lease and
// finish the job alone, the world must stop waiting for it.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "process_util.hpp"

using namespace agents_test;

// Tests that killing one dog process mid-run is detected by the other dog within the lease
// (plus a margin) and that the other dog still brings the sheep into the zone.
TEST(AgentsDogKill, SurvivorDetectsWithinLeaseAndFinishes) {
  constexpr double kLease_s = 0.5;
  constexpr double kMargin_s = 0.5;
  const std::string config = write_file("kill.yaml", R"(
seed: 5
strategy: {name: immune}
perception: {detection_range_m: 3.0}
comm: {liveliness_lease_s: 0.5, peer_wait_timeout_s: 0.05, start_with_dogs: [1, 2]}
)");
  const std::string out = tmp("kill_world.out"), log1 = tmp("kill_dog1.err"),
                    log2 = tmp("kill_dog2.err");
  // 10 ms of wall time per tick so the kill lands mid-episode; sheep far from the zone.
  const pid_t world = spawn({env("HERDING_TEST_WORLD"), "--dog", "1,-0.9,-0.3,0", "--dog",
                             "2,-0.9,0.3,0", "--sheep", "10,-0.5,-0.5,0", "--wait-for", "3",
                             "--max-ticks", "6000", "--min-tick-wall", "0.01", "--deadline", "0.3"},
                            out);
  const pid_t dog1 =
      spawn({env("HERDING_DOG_AGENT"), "--config", config, "--robot-id", "1"}, "", log1);
  const pid_t dog2 =
      spawn({env("HERDING_DOG_AGENT"), "--config", config, "--robot-id", "2"}, "", log2);
  const pid_t sheep = spawn({env("HERDING_SHEEP_AGENT"), "--config", config, "--robot-ids", "10"});
  // Let the episode run with both dogs (they must have met), then kill dog 2.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (slurp(log1).find("peer dog 2 joined") == std::string::npos &&
         std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  const double killed_at_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  kill(dog2, SIGKILL);
  waitpid(dog2, nullptr, 0);
  EXPECT_EQ(wait_exit(world, 90.0), 0) << slurp(out);
  stop(dog1);
  stop(sheep);
  EXPECT_NE(slurp(out).find("RESULT penned=1"), std::string::npos) << slurp(out);
  const std::string log = slurp(log1);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("peer dog 2 left .* monotonic_s=([0-9.]+)")))
      << log;
  const double detected_after_s = std::stod(m[1]) - killed_at_s;
  EXPECT_GT(detected_after_s, 0.0) << "peer dropped before it was killed:\n" << log;
  EXPECT_LE(detected_after_s, kLease_s + kMargin_s) << log;
}
