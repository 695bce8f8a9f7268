// The bus's heartbeat by flock size: which processes of a DDS episode heartbeat every 100 ms.
#include "dds_heartbeat.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "herding_dds/domain_config.hpp"

namespace experiment_runner {
namespace {

std::string heartbeat_env() {
  const char* v = std::getenv(herding_dds::kHeartbeatEnv);
  return v ? v : "";
}

// Tests that a dense flock's episode sets HERDING_DDS_HEARTBEAT_MS to 100 for itself and its
// children, and that a small flock leaves the built-in 5 ms alone.
TEST(DdsHeartbeat, DenseFlocksHeartbeatEvery100Ms) {
  unsetenv("CYCLONEDDS_URI");
  unsetenv(herding_dds::kHeartbeatEnv);
  EXPECT_EQ(choose_dds_heartbeat(4), 5);
  EXPECT_EQ(heartbeat_env(), "");
  EXPECT_EQ(choose_dds_heartbeat(kDenseFlockRobots - 1), 5);
  EXPECT_EQ(heartbeat_env(), "");
  EXPECT_EQ(choose_dds_heartbeat(510), 100);
  EXPECT_EQ(heartbeat_env(), "100");
  EXPECT_EQ(herding_dds::heartbeat_ms_from_environment(), 100);
  unsetenv(herding_dds::kHeartbeatEnv);
}

// Tests that the user's choice wins: their HERDING_DDS_HEARTBEAT_MS is kept (a bad one is an
// error naming it) and with their own CYCLONEDDS_URI nothing is set.
TEST(DdsHeartbeat, TheUsersChoiceWins) {
  unsetenv("CYCLONEDDS_URI");
  setenv(herding_dds::kHeartbeatEnv, "20", 1);
  EXPECT_EQ(choose_dds_heartbeat(510), 20);
  EXPECT_EQ(heartbeat_env(), "20");
  setenv(herding_dds::kHeartbeatEnv, "fast", 1);
  try {
    choose_dds_heartbeat(510);
    ADD_FAILURE() << "accepted HERDING_DDS_HEARTBEAT_MS=fast";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(herding_dds::kHeartbeatEnv), std::string::npos);
  }
  unsetenv(herding_dds::kHeartbeatEnv);
  setenv("CYCLONEDDS_URI", "<CycloneDDS/>", 1);
  EXPECT_EQ(choose_dds_heartbeat(510), 0);
  EXPECT_EQ(heartbeat_env(), "");
  unsetenv("CYCLONEDDS_URI");
}

}  // namespace
}  // namespace experiment_runner
