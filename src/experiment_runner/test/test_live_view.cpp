// `experiment_runner run --live` watched as Foxglove watches it: Foxglove's own client library
// (@foxglove/ws-protocol, in Node) connects, subscribes to every channel and decodes each with
// Foxglove's decoders (test/live/check_live_view.js).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "herding_testing/child_process.hpp"

namespace fs = std::filesystem;
using herding_testing::ChildProcess;

namespace {

std::string out_dir(const std::string& name) {
  const std::string out = ::testing::TempDir() + "/live_" + name + "_" + std::to_string(getpid());
  fs::remove_all(out);
  return out;
}

// Node and the client's packages, installed by tools/setup (npm ci in test/live), not here.
std::string node_or_fail() {
  const fs::path modules = fs::path(LIVE_CLIENT_DIR) / "node_modules" / "@foxglove" / "ws-protocol";
  if (!fs::exists(modules)) {
    ADD_FAILURE() << modules << " is missing: run tools/setup, which runs `npm ci` in "
                  << LIVE_CLIENT_DIR;
    return {};
  }
  for (const char* node : {"/usr/bin/node", "/usr/local/bin/node", "/usr/bin/nodejs"})
    if (access(node, X_OK) == 0) return node;
  ADD_FAILURE() << "node is not installed: run tools/setup (Debian's nodejs)";
  return {};
}

// The TCP sockets `pid` listens on (its fds that are LISTEN entries of /proc/net/tcp{,6}).
std::set<std::string> listening_sockets(pid_t pid) {
  std::set<std::string> listening;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string sl, local, remote, state, queues, timer, retr, uid, timeout, inode;
      fields >> sl >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >>
          inode;
      if (state == "0A") listening.insert("socket:[" + inode + "]");
    }
  }
  std::set<std::string> mine;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code ec;
    const std::string target = fs::read_symlink(fd.path(), ec).string();
    if (!ec && listening.count(target)) mine.insert(target);
  }
  return mine;
}

}  // namespace

// Tests that a live episode can be watched with Foxglove's client library: it gets serverInfo
// with the time capability, every channel advertised with a schema its decoders read (each of
// the recorded topics, the scene and the status), at least one message decoded on each, time
// messages that never go back, and every scene matching the WorldState of its tick (same
// robots and roles, positions within 1 mm, the same sim-time stamp), with the dogs' labels
// carrying their concentrations; that every topic and message path of the shipped Foxglove
// layout (docs/foxglove_layout.json) is advertised and resolves; the episode starts once the
// client watches (--live-wait), runs paced (--rate-factor) and ends as usual.
TEST(LiveView, FoxgloveClientDecodesEveryChannelAndTheSceneMatchesWorldState) {
  const std::string node = node_or_fail();
  ASSERT_FALSE(node.empty());
  const std::string out = out_dir("episode");
  ChildProcess runner(
      {EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
       "--live", "127.0.0.1:0", "--live-wait", "--rate-factor", "4", "--no-figures", "--out", out});
  const auto announced = runner.wait_for_line(R"(live view on ws://127\.0\.0\.1:(\d+))", 60);
  ASSERT_TRUE(announced) << runner.output_tail();
  const std::string url = announced->substr(announced->find("ws://"), std::string::npos);
  const std::string address = url.substr(0, url.find(' '));
  ChildProcess client({node, std::string(LIVE_CLIENT_DIR) + "/check_live_view.js", address,
                       "--layout", FOXGLOVE_LAYOUT});
  const int client_exit = client.wait_exit(150);
  const std::string said = client.output(ChildProcess::Stream::kStdout);
  EXPECT_EQ(client_exit, 0) << said << "\n"
                            << client.output_tail() << "\nrunner:\n"
                            << runner.output_tail();
  EXPECT_NE(runner.wait_exit(60), ChildProcess::kRunning) << runner.output_tail();
  const auto report = nlohmann::json::parse(said.substr(said.find('{')), nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << said;
  for (const char* topic : {"/herding/world_state", "/herding/cmd_vel", "/herding/immune_signal",
                            "/herding/arena_info", "/clock", "/herding/episode_event",
                            "/herding/world_control", "/herding/scene", "/herding/live_status"}) {
    EXPECT_GT(report["counts"].value(topic, 0), 0) << topic << ": " << said;
  }
  EXPECT_GT(report["scenes_checked"].get<int>(), 50) << said;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

// Tests that without --live nothing listens: a running DDS episode's runner has no listening
// TCP socket (Cyclone's loopback configuration is UDP; the live view is the only server).
TEST(LiveView, NothingListensWithoutLive) {
  const std::string out = out_dir("quiet");
  ChildProcess runner({EXPERIMENT_RUNNER_EXE, "run",
                       std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml", "--rate-factor", "2",
                       "--no-figures", "--out", out});
  ASSERT_TRUE(runner.wait_for_line("started \\d+ processes", 60)) << runner.output_tail();
  EXPECT_TRUE(listening_sockets(runner.pid()).empty());
  runner.signal(SIGINT);
  EXPECT_NE(runner.wait_exit(60), ChildProcess::kRunning);
}

// Tests that a non-loopback address is refused (a bad command line) unless allowed, saying so.
TEST(LiveView, RefusesNonLoopbackUnlessAllowed) {
  std::string said;
  EXPECT_EQ(herding_testing::run(
                {EXPERIMENT_RUNNER_EXE, "run",
                 std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml", "--live", "0.0.0.0:8765"},
                60, &said),
            2)
      << said;
  EXPECT_NE(said.find("--live-allow-remote"), std::string::npos) << said;
  EXPECT_EQ(herding_testing::run({EXPERIMENT_RUNNER_EXE, "run",
                                  std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml", "--live",
                                  "8765", "--inproc"},
                                 60, &said),
            2)
      << said;
}
