// DDS batches on reused processes (ReusedProcesses, dds_episode.hpp): the same results as
// fresh processes, and a batch that survives a killed agent.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "herding_testing/child_process.hpp"
#include "herding_testing/episode_files.hpp"
#include "herding_testing/poll_until.hpp"
#include "immune_core/registry.hpp"

namespace fs = std::filesystem;
using herding_testing::ChildProcess;
using herding_testing::read_text;
using herding_testing::result_fields;
using herding_testing::run;
using herding_testing::summaries;

namespace {

// Log files under `dir` whose name ends with `suffix` (e.g. ".2.log": a second set).
std::set<std::string> logs_ending(const std::string& dir, const std::string& suffix) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.insert(e.path().string());
    }
  }
  return out;
}

// The pid of the running `exe` whose command line names `text` (a test's own folder).
pid_t find_process(const std::string& exe, const std::string& text) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(exe) != std::string::npos && cmdline.find(text) != std::string::npos &&
        cmdline.find("--episodes") != std::string::npos) {
      return static_cast<pid_t>(std::stol(pid));
    }
  }
  return 0;
}

std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/" + name + "_" + std::to_string(::getpid());
  fs::remove_all(d);
  return d;
}

}  // namespace

// Tests that a DDS batch on reused processes gives, episode for episode, the trajectories and
// results of the same batch on fresh processes: seeds that move the robots and the zone, two
// strategies interleaved on the same dogs, two jobs; and that the processes were reused (one
// set per worker).
TEST(ReusedProcesses, GiveTheResultsOfFreshProcesses) {
  const std::string scenario = std::string(SCENARIO_DIR) + "/generalisation/gen_2dogs_2sheep.yaml";
  const std::string reused = temp_dir("reused"), fresh = temp_dir("fresh");
  const std::vector<std::string> batch = {
      EXPERIMENT_RUNNER_EXE, "batch",  scenario, "--seeds", "3",           "--strategies",
      "immune_plus,greedy",  "--jobs", "2",      "--dds",   "--no-figures"};
  std::string log;
  auto with = [&](std::vector<std::string> argv, std::vector<std::string> more) {
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  ASSERT_EQ(run(with(batch, {"--out", reused}), 300.0, &log), 0) << log;
  ASSERT_EQ(run(with(batch, {"--out", fresh, "--fresh-processes"}), 300.0, &log), 0) << log;
  const auto episodes = summaries(reused + "/episodes");
  ASSERT_EQ(episodes.size(), 6U);
  for (const fs::path& s : episodes) {
    const fs::path twin = fresh / fs::relative(s, reused);
    ASSERT_TRUE(fs::exists(twin)) << twin;
    EXPECT_EQ(result_fields(s), result_fields(twin)) << s;
    const std::string traj = read_text(s.parent_path() / "trajectories.csv");
    EXPECT_GT(traj.size(), 1000U) << s;
    EXPECT_TRUE(traj == read_text(twin.parent_path() / "trajectories.csv"))
        << s.parent_path() << ": trajectories differ from fresh processes'";
  }
  // Two workers, each with the one set of processes it started for its first episode.
  EXPECT_EQ(logs_ending(reused + "/workers", ".1.log").size(), 8U);  // 2 x world, 2 dogs, sheep
  EXPECT_TRUE(logs_ending(reused + "/workers", ".2.log").empty());
  const std::string worker_logs =
      read_text(reused + "/workers/worker_0.log") + read_text(reused + "/workers/worker_1.log");
  EXPECT_EQ(worker_logs.find("starting new ones"), std::string::npos) << worker_logs;
  fs::remove_all(reused);
  fs::remove_all(fresh);
}

// Tests that an agent killed in the middle of a batch costs at most the episode it was in:
// the worker starts a new set of processes for the next one, the batch runs to its end, and
// rerunning it redoes only what was lost.
TEST(ReusedProcesses, AKilledAgentIsRestartedAndTheBatchGoesOn) {
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml";
  const std::string out = temp_dir("killed");
  const std::vector<std::string> batch = {
      EXPERIMENT_RUNNER_EXE, "batch",  scenario, "--seeds", "8",
      "--strategies",        "greedy", "--jobs", "1",       "--dds",
      "--no-figures",        "--out",  out};
  {
    ChildProcess runner(batch);
    ASSERT_TRUE(herding_testing::poll_until(
        [&] { return summaries(out + "/episodes").size() >= 2; }, 120.0))
        << runner.output_tail();
    const pid_t dog = find_process("dog_agent", out);
    ASSERT_GT(dog, 0) << "no reused dog_agent of " << out;
    ASSERT_EQ(::kill(dog, SIGKILL), 0);
    const int code = runner.wait_exit(120.0);
    // 3: an episode without a herding result (the one the dog died in), if it died in one.
    EXPECT_TRUE(code == 0 || code == 3) << code << "\n" << runner.output_tail();
  }
  const auto episodes = summaries(out + "/episodes");
  ASSERT_EQ(episodes.size(), 8U);
  int lost = 0;
  for (const fs::path& s : episodes) {
    const auto j = nlohmann::json::parse(read_text(s));
    if (j["outcome"] == "success") continue;
    ++lost;
    EXPECT_EQ(j["outcome"], "child_failed") << s << ": " << j.dump(2);
  }
  EXPECT_LE(lost, 1);
  EXPECT_TRUE(fs::exists(out + "/workers/worker_0/logs/dog_1.2.log"))
      << "no second set of processes was started";
  std::string log;
  ASSERT_EQ(run(batch, 120.0, &log), 0) << log;
  for (const fs::path& s : summaries(out + "/episodes")) {
    EXPECT_EQ(nlohmann::json::parse(read_text(s))["outcome"], "success") << s;
  }
  fs::remove_all(out);
}

// Tests that reused processes give the results of fresh ones for every registered strategy in
// episodes that all end at the time limit (issue 28): a reused dog's ImmuneSignal writer kept
// the last episode's signals as its transient-local history, each new recorder got them, and
// their ticks, the last ones of an episode as long, became ~50 extra allocation events at the
// end of every time-limit episode after a worker's first.
TEST(ReusedProcesses, TimeLimitEpisodesOfEveryStrategyMatchFreshProcesses) {
  std::string yaml = read_text(std::string(SCENARIO_DIR) + "/generalisation/gen_2dogs_2sheep.yaml");
  const std::string limit = "time_limit_s: 90";
  ASSERT_NE(yaml.find(limit), std::string::npos);
  yaml.replace(yaml.find(limit), limit.size(), "time_limit_s: 2");  // none herds in 2 s
  const std::string dir = temp_dir("time_limit");
  fs::create_directories(dir);
  const std::string scenario = dir + "/gen_2dogs_2sheep_2s.yaml";
  std::ofstream(scenario) << yaml;
  std::string strategies;
  for (const auto& name : immune_core::StrategyRegistry::instance().dog_strategy_names())
    strategies += (strategies.empty() ? "" : ",") + name;
  const std::string reused = dir + "/reused", fresh = dir + "/fresh";
  const std::vector<std::string> batch = {
      EXPERIMENT_RUNNER_EXE, "batch",    scenario, "--seeds", "2",
      "--strategies",        strategies, "--jobs", "1",       "--dds",
      "--no-figures"};
  auto with = [&](std::vector<std::string> argv, std::vector<std::string> more) {
    argv.insert(argv.end(), more.begin(), more.end());
    return argv;
  };
  std::string log;
  ASSERT_EQ(run(with(batch, {"--out", reused}), 300.0, &log), 0) << log;
  ASSERT_EQ(run(with(batch, {"--out", fresh, "--fresh-processes"}), 300.0, &log), 0) << log;
  const auto episodes = summaries(reused + "/episodes");
  ASSERT_GE(episodes.size(), 2U * 5U) << strategies;
  for (const fs::path& s : episodes) {
    const fs::path twin = fresh / fs::relative(s, reused);
    ASSERT_TRUE(fs::exists(twin)) << twin;
    const auto a = result_fields(s), b = result_fields(twin);
    EXPECT_EQ(a["outcome"], "time_limit") << s;
    EXPECT_EQ(a["allocation_switches_total"], b["allocation_switches_total"]) << s;
    EXPECT_EQ(a, b) << s;
    EXPECT_TRUE(read_text(s.parent_path() / "trajectories.csv") ==
                read_text(twin.parent_path() / "trajectories.csv"))
        << s.parent_path() << ": trajectories differ from fresh processes'";
  }
  EXPECT_TRUE(logs_ending(reused + "/workers", ".2.log").empty()) << "processes not reused";
  fs::remove_all(dir);
}
