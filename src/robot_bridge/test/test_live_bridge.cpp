// `robot_bridge --live` watched with Foxglove's own client library, as test_live_view watches
// an episode (the same Node client, experiment_runner/test/live/check_live_view.js --bridge).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "herding_testing/child_process.hpp"

namespace fs = std::filesystem;
using Child = herding_testing::ChildProcess;

namespace {

// A fleet of two udp robots that nobody drives: the bridge still publishes WorldState at its
// rate, ArenaInfo once, and the live view draws them.
const char* kFleet =
    "udp:\n"
    "  vision_bind: 127.0.0.1:10084\n"
    "  radio_target: 127.0.0.1:10085\n"
    "robots:\n"
    "  - {id: 1, role: dog, transport: udp}\n"
    "  - {id: 10, role: sheep, transport: udp}\n";

}  // namespace

// Tests that robot_bridge --live serves its bus to Foxglove's client: serverInfo with the
// time capability, every channel decodable with Foxglove's decoders, WorldState, ArenaInfo
// (latched, published before the client came) and a scene per state matching it; and that
// the bridge stops serving when it stops.
TEST(LiveBridge, FoxgloveClientSeesTheFleet) {
  const fs::path modules = fs::path(LIVE_CLIENT_DIR) / "node_modules" / "@foxglove" / "ws-protocol";
  ASSERT_TRUE(fs::exists(modules))
      << modules << " is missing: run tools/setup (npm ci in " << LIVE_CLIENT_DIR << ")";
  ASSERT_EQ(access("/usr/bin/node", X_OK), 0) << "node is not installed: run tools/setup";
  char dir_template[] = "/tmp/robot_bridge_live_XXXXXX";
  const std::string fleet = std::string(mkdtemp(dir_template)) + "/fleet.yaml";
  std::ofstream(fleet) << kFleet;
  Child bridge({ROBOT_BRIDGE_EXE, "--fleet", fleet, "--live", "127.0.0.1:0", "--duration-s", "4",
                "--stats-period-s", "0", "--insecure"});
  const auto line = bridge.wait_for_line(R"(live view on ws://127\.0\.0\.1:\d+)", 30);
  ASSERT_TRUE(line) << bridge.output_tail();
  std::string url = line->substr(line->find("ws://"));
  url = url.substr(0, url.find(' '));
  Child client(
      {"/usr/bin/node", std::string(LIVE_CLIENT_DIR) + "/check_live_view.js", url, "--bridge"});
  EXPECT_EQ(client.wait_exit(60), 0) << client.output_tail() << "\nbridge:\n"
                                     << bridge.output_tail();
  EXPECT_EQ(bridge.wait_exit(30), 0) << bridge.output_tail();
  fs::remove_all(fs::path(fleet).parent_path());
}
