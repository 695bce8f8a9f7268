// A dog process is SIGKILLed mid-episode: its peer must notice within the liveliness lease and
// finish the job alone, the world must stop waiting for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "agents_test_util.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_msgs/msgs.hpp"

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
  herding_dds::Participant participant;
  herding_dds::Reader<herding_msgs::WorldState> states(
      participant, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState);
  herding_dds::WaitSet waitset(participant);
  waitset.attach_reader(states.handle(), 1);
  // 10 ms of wall time per tick so the kill lands mid-episode; sheep far from the zone.
  ChildProcess world({env("HERDING_TEST_WORLD"), "--dog", "1,-0.9,-0.3,0", "--dog", "2,-0.9,0.3,0",
                      "--sheep", "10,-0.5,-0.5,0", "--wait-for", "3", "--max-ticks", "6000",
                      "--min-tick-wall", "0.01", "--deadline", "0.3"});
  ChildProcess dog1(
      {env("HERDING_DOG_AGENT"), "--config", config, "--robot-id", "1", "--insecure"});
  ChildProcess dog2(
      {env("HERDING_DOG_AGENT"), "--config", config, "--robot-id", "2", "--insecure"});
  ChildProcess sheep(
      {env("HERDING_SHEEP_AGENT"), "--config", config, "--robot-ids", "10", "--insecure"});
  // Kill dog 2 once dog 1 has heard it and the lockstep world (which steps a tick only when
  // every live controller answered it) has run 50 ticks with both dogs.
  ASSERT_TRUE(dog1.wait_for_line("peer dog 2 joined", 30.0)) << dog1.output_tail();
  std::uint64_t tick = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (tick < 50 && std::chrono::steady_clock::now() < give_up) {
    waitset.wait(0.5);
    states.take_valid(
        [&](const herding_msgs::WorldState& s) { tick = std::max<std::uint64_t>(tick, s.tick); });
  }
  ASSERT_GE(tick, 50u) << "the episode did not run with both dogs:\n" << world.output_tail();
  const double killed_at_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  dog2.signal(SIGKILL);
  dog2.wait_exit(5.0);
  EXPECT_EQ(world.wait_exit(90.0), 0) << world.output();
  dog1.stop(SIGTERM, 5.0);
  sheep.stop(SIGTERM, 5.0);
  EXPECT_NE(world.output().find("RESULT penned=1"), std::string::npos) << world.output();
  const std::string log = dog1.output();
  const auto left_at_s = peer_left_at_s(log, 2);
  ASSERT_TRUE(left_at_s) << log;
  const double detected_after_s = *left_at_s - killed_at_s;
  EXPECT_GT(detected_after_s, 0.0) << "peer dropped before it was killed:\n" << log;
  EXPECT_LE(detected_after_s, kLease_s + kMargin_s) << log;
}
