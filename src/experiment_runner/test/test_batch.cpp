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
  ASSERT_TRUE(er::inproc_available())
      << "built without the in-process engine (immune_core/ode_world missing)";
  const std::string out = ::testing::TempDir() + "/batch_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  const std::vector<std::string> argv = {EXPERIMENT_RUNNER_EXE,
                                         "batch",
                                         scenario,
                                         "--seeds",
                                         "30",
                                         "--strategies",
                                         "immune,greedy",
                                         "--jobs",
                                         "2",
                                         "--engine",
                                         "point",
                                         "--out",
                                         out,
                                         "--no-figures"};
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
    const pid_t p =
        spawn({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "5", "--strategies", "immune",
               "--engine", "point", "--shard", shard, "--out", dir, "--no-figures"});
    waitpid(p, &status, 0);
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  EXPECT_EQ(count_summaries(s0 + "/episodes"), 3);
  EXPECT_EQ(count_summaries(s1 + "/episodes"), 2);
  const auto merged = er::merge_batches({s0, s1}, out + "_merged");
  EXPECT_EQ(merged["strategies"]["immune"]["episodes"], 5);
  for (const auto& d : {out, s0, s1, out + "_merged"}) fs::remove_all(d);
}

// Tests that a DDS batch runs its parallel episodes on distinct domains. greedy episodes of
// the paper's 2/2 scenario end in ~10 s of sim time and immune ones in ~5 s, so with 2 jobs
// the immune episode started second finishes before the greedy one started first; the batch used to
// give the next episode the domain of the one still running, whose agents then heard a second world
// ("world session changed", seconds of stalls). Every agent must see exactly one world session,
// every episode succeed, and an episode herd in exactly the time its seed takes alone.
TEST(Batch, ParallelDdsEpisodesNeverShareADomain) {
  const std::string out = ::testing::TempDir() + "/batch_dds_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml";
  int status = 0;
  const pid_t pid = spawn({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "3", "--strategies",
                           "greedy,immune", "--jobs", "2", "--dds", "--out", out, "--no-figures"});
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  ASSERT_EQ(count_summaries(out + "/episodes"), 6);
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    nlohmann::json j;
    in >> j;
    return j;
  };
  for (const auto& e : fs::recursive_directory_iterator(out + "/episodes")) {
    if (e.path().filename() == "summary.json") {
      const auto j = read(e.path().string());
      EXPECT_EQ(j["outcome"], "success") << e.path() << ": " << j.dump(2);
    }
    if (e.path().extension() == ".log") {
      std::ifstream in(e.path());
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      EXPECT_EQ(text.find("world session changed"), std::string::npos)
          << e.path() << " heard another episode's world:\n"
          << text;
    }
  }
  const std::string alone = out + "_alone";
  const pid_t p = spawn({EXPERIMENT_RUNNER_EXE, "run", scenario, "--seed", "3", "--strategy",
                         "greedy", "--out", alone, "--quiet", "--no-figures"});
  waitpid(p, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(read(alone + "/summary.json")["time_to_herd_s"],
            read(out + "/episodes/greedy/seed_3/summary.json")["time_to_herd_s"]);
  fs::remove_all(alone);
  fs::remove_all(out);
}

// Tests that resuming reruns an episode whose summary.json says "interrupted" (Ctrl-C on a
// batch stops its running episodes, and each keeps a partial summary) or cannot be read,
// and skips one with a result. Resume once skipped interrupted episodes, so the merged table
// lacked them (seen in CI: 29 of 30 immune episodes).
TEST(Batch, ResumeRerunsInterruptedEpisodes) {
  ASSERT_TRUE(er::inproc_available()) << "built without the in-process engine";
  const std::string out = ::testing::TempDir() + "/batch_resume_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  const std::string episodes = out + "/episodes/immune/";
  auto write = [](const std::string& path, const std::string& text) {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << text;
  };
  write(episodes + "seed_1/summary.json", R"({"outcome": "interrupted", "seed": 1})");
  write(episodes + "seed_2/summary.json", "{\"outcome\": ");  // cut off mid-write
  write(episodes + "seed_3/summary.json",
        R"({"outcome": "time_limit", "seed": 3, "strategy": "immune", "marker": "kept"})");
  int status = 0;
  const pid_t pid = spawn({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "3", "--strategies",
                           "immune", "--engine", "point", "--out", out, "--no-figures"});
  waitpid(pid, &status, 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    nlohmann::json j;
    in >> j;
    return j;
  };
  EXPECT_NE(read(episodes + "seed_1/summary.json")["outcome"], "interrupted");
  EXPECT_TRUE(read(episodes + "seed_2/summary.json").contains("time_to_herd_s"));
  EXPECT_EQ(read(episodes + "seed_3/summary.json")["marker"], "kept");  // not run again
  const auto res = er::merge_batches({out}, out);
  EXPECT_EQ(res["strategies"]["immune"]["episodes"], 3);
  fs::remove_all(out);
}
