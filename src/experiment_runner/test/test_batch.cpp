#include "experiment_runner/batch.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "experiment_runner/inproc_episode.hpp"

namespace er = experiment_runner;
namespace fs = std::filesystem;

namespace {
int count_summaries(const std::string& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename() == "summary.json") ++n;
  }
  return n;
}
pid_t spawn(const std::vector<std::string>& argv) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    freopen("/dev/null", "w", stdout);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}
}  // namespace

// Tests the 95% Wilson interval against known values and the quantiles.
TEST(Batch, WilsonIntervalAndQuantiles) {
  const auto w = er::wilson_interval(8, 10);
  EXPECT_NEAR(w.low, 0.4902, 1e-3);
  EXPECT_NEAR(w.high, 0.9433, 1e-3);
  const auto all = er::wilson_interval(100, 100);
  EXPECT_NEAR(all.high, 1.0, 1e-12);
  EXPECT_NEAR(all.low, 0.963, 1e-3);
  EXPECT_DOUBLE_EQ(er::quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(er::quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_TRUE(std::isnan(er::quantile({}, 0.5)));
}

// Tests that a batch interrupted by Ctrl-C resumes: the second run skips finished episodes,
// runs only the missing ones, and merge counts every (strategy, seed) once, also across shards.
TEST(Batch, ResumesAfterInterruptionAndMergesShards) {
  ASSERT_TRUE(er::inproc_available()) << "built without the in-process engine (immune_core/ode_world missing)";
  const std::string out = ::testing::TempDir() + "/batch_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  const std::vector<std::string> argv = {EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "30",
                                         "--strategies", "immune,greedy", "--jobs", "2",
                                         "--engine", "point", "--out", out, "--no-figures"};
  // Interrupt once a few episodes are done.
  const pid_t pid = spawn(argv);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (count_summaries(out) < 4 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  const int partial = count_summaries(out);
  ASSERT_GE(partial, 4);
  ASSERT_LT(partial, 60) << "batch finished before the interruption: nothing to resume";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  // Remember one finished episode: resuming must not redo it.
  fs::path kept;
  for (const auto& e : fs::recursive_directory_iterator(out + "/episodes")) {
    if (e.path().filename() == "summary.json") {
      kept = e.path();
      break;
    }
  }
  const auto kept_time = fs::last_write_time(kept);
  const pid_t again = spawn(argv);
  waitpid(again, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(count_summaries(out + "/episodes"), 60);
  EXPECT_EQ(fs::last_write_time(kept), kept_time);
  const auto res = er::merge_batches({out}, out);
  EXPECT_EQ(res["strategies"]["immune"]["episodes"], 30);
  EXPECT_EQ(res["strategies"]["greedy"]["episodes"], 30);
  EXPECT_TRUE(fs::exists(out + "/table.md"));

  // Two shards of a fresh batch cover all episodes once.
  const std::string s0 = out + "_s0", s1 = out + "_s1";
  for (const auto& [dir, shard] : {std::pair<std::string, std::string>{s0, "0/2"}, {s1, "1/2"}}) {
    fs::remove_all(dir);
    const pid_t p = spawn({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "5", "--strategies",
                           "immune", "--engine", "point", "--shard", shard, "--out", dir,
                           "--no-figures"});
    waitpid(p, &status, 0);
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  EXPECT_EQ(count_summaries(s0 + "/episodes"), 3);
  EXPECT_EQ(count_summaries(s1 + "/episodes"), 2);
  const auto merged = er::merge_batches({s0, s1}, out + "_merged");
  EXPECT_EQ(merged["strategies"]["immune"]["episodes"], 5);
  for (const auto& d : {out, s0, s1, out + "_merged"}) fs::remove_all(d);
}
