// bus.mcap read as a ROS 2 bag by Foxglove's own ROS 2 libraries (tools/js/ros2_bag: @mcap/core,
// @foxglove/rosmsg, @foxglove/rosmsg2-serialization), from a real DDS episode.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "herding_testing/child_process.hpp"

namespace fs = std::filesystem;
using herding_testing::run;

namespace {
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/ros2_bag_" + std::to_string(::getpid()) + "_" + name;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// node on PATH, or empty.
std::string find_node() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path p = fs::path(dir) / "node";
    if (!dir.empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}
}  // namespace

// Tests that a short DDS episode's bus.mcap passes Foxglove's ROS 2 decoders: profile ros2,
// every schema ros2msg and parsed by @foxglove/rosmsg, every message decoded by
// rosmsg2-serialization's MessageReader to exactly its bytes, the QoS and rosbag2 metadata in
// rosbag2's form, and every position of trajectories.csv what the bag's WorldState of that tick
// says; and that the check fails, naming the row, when one position in the CSV is wrong.
TEST(Ros2Bag, DdsEpisodeRecordingPassesFoxglovesRos2Decoders) {
  const std::string node = find_node();
  ASSERT_FALSE(node.empty()) << "node not found on PATH: tools/setup installs nodejs";
  const std::string checker = std::string(ROS2_BAG_JS_DIR) + "/check_ros2_bag.js";
  ASSERT_TRUE(fs::is_directory(std::string(ROS2_BAG_JS_DIR) + "/node_modules/@mcap/core"))
      << ROS2_BAG_JS_DIR << "/node_modules is missing: tools/setup runs npm ci there";

  // The 1-dog scenario cut to 4 s: about 200 ticks of every topic.
  std::string scenario = slurp(std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml");
  const std::string limit = "time_limit_s: 60";
  const auto at = scenario.find(limit);
  ASSERT_NE(at, std::string::npos) << "paper_1dog_1sheep.yaml has no '" << limit << "'";
  scenario.replace(at, limit.size(), "time_limit_s: 4");
  const std::string scenario_path = tmp("short.yaml");
  std::ofstream(scenario_path) << scenario;
  const std::string out = tmp("episode");
  std::string log;
  ASSERT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "run", scenario_path, "--out", out, "--no-figures"}, 120, &log),
      0)
      << log;

  std::string report;
  EXPECT_EQ(run({node, checker, out + "/bus.mcap", out + "/trajectories.csv"}, 60, &report), 0)
      << report;
  EXPECT_NE(report.find("check_ros2_bag: ok:"), std::string::npos) << report;
  EXPECT_NE(report.find("/herding/world_state "), std::string::npos) << report;
  EXPECT_EQ(report.find(" 0 trajectory rows agree"), std::string::npos) << report;

  // One sheep x off by 1e-5 m in a copy of the CSV: the check names it.
  std::istringstream rows(slurp(out + "/trajectories.csv"));
  std::string header, first, changed;
  std::getline(rows, header);
  std::getline(rows, first);
  std::vector<std::string> fields;
  std::istringstream f(first);
  for (std::string field; std::getline(f, field, ',');) fields.push_back(field);
  ASSERT_GE(fields.size(), 7u) << first;
  char x[32];
  std::snprintf(x, sizeof(x), "%.5f", std::stod(fields[5]) + 1e-5);
  fields[5] = x;
  for (std::size_t i = 0; i < fields.size(); ++i) changed += (i ? "," : "") + fields[i];
  const std::string bad_csv = tmp("bad.csv");
  std::ofstream(bad_csv) << header << "\n" << changed << "\n" << rows.rdbuf();
  std::string bad_report;
  EXPECT_EQ(run({node, checker, out + "/bus.mcap", bad_csv}, 60, &bad_report), 1) << bad_report;
  EXPECT_NE(bad_report.find("tick " + fields[0] + " robot " + fields[2] + ": bag x "),
            std::string::npos)
      << bad_report;
}
