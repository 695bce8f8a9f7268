// The plugin strategy in a DDS batch on reused worker processes (experiment_runner's
// ReusedProcesses covers the built-in strategies only: this package builds after it).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "herding_testing/child_process.hpp"
#include "herding_testing/episode_files.hpp"

namespace fs = std::filesystem;

using herding_testing::read_text;
using herding_testing::result_fields;
using herding_testing::summaries;

// Tests that a DDS batch of the plugin strategy on reused processes gives, episode for
// episode, the results and trajectories of the same batch on fresh processes, in episodes that
// all end at their time limit, and that the processes were reused (one set for the batch).
// Issue 28: a reused dog's last signals reached the next episode's recorder as ~30 allocation
// switches a dog; 12 seeds, as an episode shows that only when its dogs' targets differ from
// those the episode before ended with, and not in every run (4-7 of the 12 did without the fix).
TEST(ReusedPluginWorkers, TimeLimitEpisodesMatchFreshProcesses) {
  const std::string plugin = std::getenv("EXAMPLE_STRATEGY_PLUGIN");
  const char* old_path = std::getenv("LD_LIBRARY_PATH");
  herding_testing::ChildProcess::Options options;
  options.env = {{"LD_LIBRARY_PATH", plugin.substr(0, plugin.rfind('/')) +
                                         (old_path ? std::string(":") + old_path : "")}};
  const fs::path dir = ::testing::TempDir() + "reused_plugin_workers_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const std::vector<std::string> batch = {std::getenv("HERDING_EXPERIMENT_RUNNER"),
                                          "batch",
                                          std::getenv("TIME_LIMIT_SCENARIO"),
                                          "--seeds",
                                          "12",
                                          "--strategies",
                                          "example-behind",
                                          "--jobs",
                                          "1",
                                          "--dds",
                                          "--no-figures"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> argv = batch;
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  const fs::path reused = dir / "reused", fresh = dir / "fresh";
  std::string log;
  ASSERT_EQ(herding_testing::run(with({"--out", reused.string()}), 240.0, &log, options), 0) << log;
  ASSERT_EQ(herding_testing::run(with({"--out", fresh.string(), "--fresh-processes"}), 240.0, &log,
                                 options),
            0)
      << log;
  const auto episodes = summaries(reused / "episodes");
  ASSERT_EQ(episodes.size(), 12U);
  for (const fs::path& s : episodes) {
    const fs::path twin = fresh / fs::relative(s, reused);
    ASSERT_TRUE(fs::exists(twin)) << twin;
    const auto a = result_fields(s), b = result_fields(twin);
    EXPECT_EQ(a["strategy"], "example-behind") << s;
    EXPECT_EQ(a["outcome"], "time_limit") << s;
    EXPECT_EQ(a["allocation_switches_total"], b["allocation_switches_total"]) << s;
    EXPECT_EQ(a, b) << s;
    const std::string trajectories = read_text(s.parent_path() / "trajectories.csv");
    EXPECT_GT(trajectories.size(), 1000U) << s;
    EXPECT_TRUE(trajectories == read_text(twin.parent_path() / "trajectories.csv"))
        << s.parent_path() << ": trajectories differ from fresh processes'";
  }
  // One worker, whose first set of processes ran every episode (no second set, dog_1.2.log).
  EXPECT_TRUE(fs::exists(reused / "workers/worker_0/logs/dog_1.1.log"));
  EXPECT_FALSE(fs::exists(reused / "workers/worker_0/logs/dog_1.2.log")) << "not reused";
  if (!HasFailure()) fs::remove_all(dir);  // kept to look at when something failed
}
