#include "batch.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "herding_testing/child_process.hpp"
#include "herding_testing/poll_until.hpp"
#include "inproc_episode.hpp"

namespace er = experiment_runner;
namespace fs = std::filesystem;
using herding_testing::ChildProcess;
using herding_testing::run;

namespace {
int count_summaries(const std::string& dir) {
  int n = 0;
  if (!fs::exists(dir)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().filename() == "summary.json") ++n;
  }
  return n;
}
nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}
void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}
}  // namespace

// Tests that a batch interrupted by Ctrl-C resumes: the second run skips finished episodes,
// runs only the missing ones, and merge counts every (strategy, seed) once, also across shards.
TEST(Batch, ResumesAfterInterruptionAndMergesShards) {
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
  // Interrupt once a few episodes are done (their summary.json files appear).
  ChildProcess batch(argv);
  herding_testing::poll_until([&] { return count_summaries(out) >= 4; }, 60.0, 0.002);
  batch.signal(SIGINT);
  const int code = batch.wait_exit(60.0);
  const int partial = count_summaries(out);
  ASSERT_GE(partial, 4) << batch.output_tail();
  ASSERT_LT(partial, 60) << "batch finished before the interruption: nothing to resume";
  EXPECT_EQ(code, 130);
  // Remember one finished episode: resuming must not redo it.
  fs::path kept;
  // Every log: the episodes' own and the reused processes' (workers/).
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (e.path().filename() == "summary.json") {
      kept = e.path();
      break;
    }
  }
  const auto kept_time = fs::last_write_time(kept);
  std::string log;
  EXPECT_EQ(run(argv, 120.0, &log), 0) << log;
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
    EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "5", "--strategies",
                   "immune", "--engine", "point", "--shard", shard, "--out", dir, "--no-figures"},
                  60.0, &log),
              0)
        << log;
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
  std::string log;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "3", "--strategies",
                 "greedy,immune", "--jobs", "2", "--dds", "--out", out, "--no-figures"},
                300.0, &log),
            0)
      << log;
  ASSERT_EQ(count_summaries(out + "/episodes"), 6);
  // Every log: the episodes' own and the reused processes' (workers/).
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    if (e.path().filename() == "summary.json") {
      const auto j = read_json(e.path().string());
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
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "run", scenario, "--seed", "3", "--strategy", "greedy",
                 "--out", alone, "--quiet", "--no-figures"},
                120.0, &log),
            0)
      << log;
  EXPECT_EQ(read_json(alone + "/summary.json")["time_to_herd_s"],
            read_json(out + "/episodes/greedy/seed_3/summary.json")["time_to_herd_s"]);
  fs::remove_all(alone);
  fs::remove_all(out);
}

// Tests that resuming reruns an episode whose summary.json says "interrupted" (Ctrl-C on a
// batch stops its running episodes, and each keeps a partial summary) or cannot be read,
// and skips one with a result. Resume once skipped interrupted episodes, so the merged table
// lacked them (seen in CI: 29 of 30 immune episodes).
TEST(Batch, ResumeRerunsInterruptedEpisodes) {
  const std::string out = ::testing::TempDir() + "/batch_resume_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  const std::string episodes = out + "/episodes/immune/";
  write_text(episodes + "seed_1/summary.json", R"({"outcome": "interrupted", "seed": 1})");
  write_text(episodes + "seed_2/summary.json", "{\"outcome\": ");  // cut off mid-write
  write_text(episodes + "seed_3/summary.json",
             R"({"outcome": "time_limit", "seed": 3, "strategy": "immune", "marker": "kept"})");
  std::string log;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "3", "--strategies", "immune",
                 "--engine", "point", "--out", out, "--no-figures"},
                120.0, &log),
            0)
      << log;
  EXPECT_NE(read_json(episodes + "seed_1/summary.json")["outcome"], "interrupted");
  EXPECT_TRUE(read_json(episodes + "seed_2/summary.json").contains("time_to_herd_s"));
  EXPECT_EQ(read_json(episodes + "seed_3/summary.json")["marker"], "kept");  // not run again
  const auto res = er::merge_batches({out}, out);
  EXPECT_EQ(res["strategies"]["immune"]["episodes"], 3);
  fs::remove_all(out);
}

// Tests that resuming into a batch folder written with other settings (here engine point, now
// ode) is an error naming the field and both values, and runs nothing. Resume used to skip the
// finished point episodes, run the missing ones with ODE and print the mix as one table.
TEST(Batch, ResumeRefusesAFolderOfOtherSettings) {
  const std::string out = ::testing::TempDir() + "/batch_other_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  auto batch = [&](const std::string& seeds, const std::string& engine) {
    return std::vector<std::string>{EXPERIMENT_RUNNER_EXE,
                                    "batch",
                                    scenario,
                                    "--seeds",
                                    seeds,
                                    "--strategies",
                                    "immune",
                                    "--engine",
                                    engine,
                                    "--out",
                                    out,
                                    "--no-figures"};
  };
  ASSERT_EQ(run(batch("2", "point"), 120.0), 0);
  const auto kept_time = fs::last_write_time(out + "/episodes/immune/seed_1/summary.json");
  std::string err;
  EXPECT_EQ(run(batch("3", "ode"), 120.0, &err), 2);
  EXPECT_NE(err.find("engine"), std::string::npos) << err;
  EXPECT_NE(err.find("\"point\""), std::string::npos) << err;
  EXPECT_NE(err.find("\"ode\""), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out + "/episodes/immune/seed_3")) << "an episode ran";
  EXPECT_EQ(fs::last_write_time(out + "/episodes/immune/seed_1/summary.json"), kept_time);
  // The same settings resume.
  EXPECT_EQ(run(batch("3", "point"), 120.0), 0);
  EXPECT_TRUE(fs::exists(out + "/episodes/immune/seed_3/summary.json"));
  fs::remove_all(out);
}

// Tests that merging batch folders of different scenarios (2 dogs/2 sheep and 1 dog/1 sheep)
// is an error naming the field and both values, and that a folder without batch.json (an older
// version's) merges with a warning. Merge used to drop the second folder's seeds as
// duplicates and label the table 2/2.
TEST(Batch, MergeRefusesFoldersOfDifferentBatches) {
  const std::string out = ::testing::TempDir() + "/batch_mix_" + std::to_string(::getpid());
  const std::string a = out + "_2dogs", b = out + "_1dog";
  for (const auto& [dir, name] :
       {std::pair<std::string, std::string>{a, "paper_2dogs_2sheep"}, {b, "paper_1dog_1sheep"}}) {
    fs::remove_all(dir);
    ASSERT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", std::string(SCENARIO_DIR) + "/" + name + ".yaml",
                   "--seeds", "2", "--strategies", "immune", "--engine", "point", "--out", dir,
                   "--no-figures"},
                  120.0),
              0);
  }
  try {
    const auto res = er::merge_batches({a, b}, out);
    ADD_FAILURE() << "merged " << res["strategies"]["immune"]["episodes"] << " episodes as "
                  << res["scenario"];
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenario"), std::string::npos) << what;
    EXPECT_NE(what.find("\"paper_2dogs_2sheep\""), std::string::npos) << what;
    EXPECT_NE(what.find("\"paper_1dog_1sheep\""), std::string::npos) << what;
  }
  // Without a manifest (an older version's folder) the folder merges, with a warning.
  fs::remove(b + "/batch.json");
  const auto res = er::merge_batches({b}, out);
  EXPECT_EQ(res["strategies"]["immune"]["episodes"], 2);
  EXPECT_EQ(res["scenario"], "paper_1dog_1sheep");
  for (const auto& d : {out, a, b}) fs::remove_all(d);
}

// Tests that tool failures (outcome error or child_failed: the runner or a process failed, no
// herding result) are rerun by resume and left out of merge's success rate and Wilson interval,
// which report them per strategy as failed runs instead. They used to count as unsuccessful
// herding episodes and resume never retried them.
TEST(Batch, ToolFailuresAreRerunAndNotCountedAsHerdingFailures) {
  const std::string out = ::testing::TempDir() + "/batch_failed_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  const std::string episodes = out + "/episodes/immune/";
  write_text(episodes + "seed_1/summary.json",
             R"({"outcome": "error", "seed": 1, "strategy": "immune"})");
  write_text(episodes + "seed_2/summary.json",
             R"({"outcome": "child_failed", "seed": 2, "strategy": "immune"})");
  write_text(episodes + "seed_3/summary.json",
             R"({"outcome": "time_limit", "seed": 3, "strategy": "immune", "marker": "kept"})");
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "3", "--strategies", "immune",
                 "--engine", "point", "--out", out, "--no-figures"},
                120.0),
            0);
  for (const char* seed : {"seed_1", "seed_2"}) {
    const auto j = read_json(episodes + seed + "/summary.json");
    EXPECT_TRUE(j["outcome"] == "success" || j["outcome"] == "time_limit") << seed << ": " << j;
  }
  EXPECT_EQ(read_json(episodes + "seed_3/summary.json")["marker"], "kept");  // not run again

  // Merge: 2 successes, 1 time limit, 1 error, 1 child_failed -> 2 of 3 herding episodes.
  const std::string m = out + "_merge", me = m + "/episodes/greedy/";
  fs::remove_all(m);
  const char* outcomes[] = {"success", "success", "time_limit", "error", "child_failed"};
  for (int i = 0; i < 5; ++i) {
    nlohmann::json j = {{"outcome", outcomes[i]}, {"seed", i + 1}, {"strategy", "greedy"}};
    if (j["outcome"] == "success") j["time_to_herd_s"] = 4.0 + i;
    write_text(me + "seed_" + std::to_string(i + 1) + "/summary.json", j.dump());
  }
  const auto res = er::merge_batches({m}, m);
  const auto& g = res["strategies"]["greedy"];
  EXPECT_EQ(g["episodes"], 3);
  EXPECT_EQ(g["successes"], 2);
  EXPECT_DOUBLE_EQ(g["success_rate"].get<double>(), 2.0 / 3.0);
  const auto w = er::wilson_interval(2, 3);
  EXPECT_DOUBLE_EQ(g["wilson95"][0].get<double>(), w.low);
  EXPECT_DOUBLE_EQ(g["wilson95"][1].get<double>(), w.high);
  EXPECT_EQ(g["failed_runs"], 2) << g;
  std::ifstream md(m + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("failed runs"), std::string::npos) << table;
  EXPECT_NE(table.find("| greedy | 3 | 2 | 67% |"), std::string::npos) << table;
  fs::remove_all(m);
  fs::remove_all(out);
}

// Tests that merge reports partial success per cell: the mean fraction in the zone at the end
// with its interval, and the median time to 50% and 90% in with "never" where fewer than half
// of the episodes got there; the all-or-nothing success column stays as it was.
TEST(Batch, MergeReportsPartialSuccessPerCell) {
  const std::string m = ::testing::TempDir() + "/batch_partial_" + std::to_string(::getpid());
  fs::remove_all(m);
  for (int i = 0; i < 4; ++i) {
    const bool all = i == 0;
    nlohmann::json j = {{"outcome", all ? "success" : "time_limit"},
                        {"seed", i + 1},
                        {"strategy", "immune"},
                        {"fraction_in_zone_at_end", all ? 1.0 : 0.5},
                        {"time_to_fraction_s",
                         {{"50", 2.0 + i},
                          {"90", all ? nlohmann::json(6.0) : nlohmann::json()},
                          {"100", all ? nlohmann::json(6.0) : nlohmann::json()}}}};
    if (all) j["time_to_herd_s"] = 6.0;
    write_text(m + "/episodes/immune/seed_" + std::to_string(i + 1) + "/summary.json", j.dump());
  }
  const auto res = er::merge_batches({m}, m);
  const auto& c = res["strategies"]["immune"];
  EXPECT_EQ(c["successes"], 1);
  EXPECT_DOUBLE_EQ(c["fraction_in_zone_at_end"]["mean"].get<double>(), 0.625);
  EXPECT_DOUBLE_EQ(c["time_to_fraction_s"]["50"]["median"].get<double>(), 3.5);
  EXPECT_EQ(c["time_to_fraction_s"]["50"]["reached"], 4);
  EXPECT_EQ(c["time_to_fraction_s"]["90"]["median"], "never");
  EXPECT_EQ(c["time_to_fraction_s"]["90"]["reached"], 1);
  std::ifstream md(m + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| 62% ["), std::string::npos) << table;
  EXPECT_NE(table.find("| 3.5 [2.0-5.0] | never ["), std::string::npos) << table;
  fs::remove_all(m);
}

// Tests that --carry-memory K runs each strategy's seeds in sequences of K, each episode but a
// sequence's first starting from the memory base its predecessor saved (its dogs.yaml names
// that folder), that summaries report the memory, that batch.json records K, and that a
// strategy without a memory base is refused before anything runs.
TEST(Batch, CarryMemoryChainsEpisodesInOrder) {
  const std::string out = ::testing::TempDir() + "/batch_carry_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml";
  ASSERT_EQ(run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "4", "--strategies", "immune",
                 "--engine", "point", "--carry-memory", "2", "--jobs", "2", "--start-jitter-m",
                 "0.05", "--out", out, "--no-figures"},
                120.0),
            0);
  const std::string ep = out + "/episodes/immune/seed_";
  auto dogs_yaml = [&](int seed) {
    std::ifstream in(ep + std::to_string(seed) + "/config/dogs.yaml");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  for (int seed = 1; seed <= 4; ++seed) {
    EXPECT_TRUE(fs::exists(ep + std::to_string(seed) + "/memory/dog_1.memory")) << seed;
    const auto j = read_json(ep + std::to_string(seed) + "/summary.json");
    ASSERT_TRUE(j.contains("memory")) << j;
    EXPECT_GT(j["memory"]["lookups_total"].get<int>(), 0);
  }
  EXPECT_EQ(dogs_yaml(1).find("load:"), std::string::npos);  // sequence starts: fresh
  EXPECT_EQ(dogs_yaml(3).find("load:"), std::string::npos);
  EXPECT_NE(dogs_yaml(2).find("seed_1/memory"), std::string::npos) << dogs_yaml(2);
  EXPECT_NE(dogs_yaml(4).find("seed_3/memory"), std::string::npos) << dogs_yaml(4);
  EXPECT_EQ(read_json(out + "/batch.json")["carry_memory"], 2);
  std::string err;
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "batch", scenario, "--seeds", "2", "--strategies", "greedy",
           "--engine", "point", "--carry-memory", "2", "--out", out + "_greedy", "--no-figures"},
          120.0, &err),
      2);
  EXPECT_NE(err.find("no memory base"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out + "_greedy/episodes"));
  fs::remove_all(out);
}

// Tests that --keep failed keeps trajectories only of episodes that did not succeed (here all
// succeed: none is kept, the summaries are), and --keep all keeps them with their figures
// unless --no-figures is given (a 600 s episode of 56 robots took over 8 min to plot).
TEST(Batch, KeepsTrajectoriesOfTheEpisodesAsked) {
  const std::string out = ::testing::TempDir() + "/batch_keep_" + std::to_string(::getpid());
  fs::remove_all(out);
  const std::string scenario = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  struct Case {
    const char* keep;
    bool figures;
  };
  for (const Case c : {Case{"failed", false}, Case{"all", false}, Case{"all", true}}) {
    const std::string dir = out + "_" + c.keep + (c.figures ? "_figures" : "");
    std::vector<std::string> argv = {EXPERIMENT_RUNNER_EXE,
                                     "batch",
                                     scenario,
                                     "--seeds",
                                     "2",
                                     "--strategies",
                                     "immune",
                                     "--engine",
                                     "point",
                                     "--keep",
                                     c.keep,
                                     "--out",
                                     dir};
    if (!c.figures) argv.push_back("--no-figures");
    ASSERT_EQ(run(argv, 120.0), 0) << dir;
    for (const char* seed : {"seed_1", "seed_2"}) {
      const std::string ep = dir + "/episodes/immune/" + seed;
      ASSERT_EQ(read_json(ep + "/summary.json")["outcome"], "success");
      EXPECT_EQ(fs::exists(ep + "/trajectories.csv"), std::string(c.keep) == "all") << ep;
      EXPECT_EQ(fs::exists(ep + "/figures/episode.png"), c.figures) << ep;
    }
    fs::remove_all(dir);
  }
}

// Tests that batch.json fingerprints the code: the workspace's libraries loaded into the
// runner and its executable (not the system's; the runner's own libraries are static, in the
// executable), so that a rebuilt runner is another batch.
TEST(Batch, ManifestFingerprintsTheWorkspaceBuild) {
  const std::string exe = ::testing::TempDir() + "/runner_copy_" + std::to_string(::getpid());
  write_text(exe, "a build");
  er::BatchOptions o;
  o.scenario_path = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  o.self_exe = exe;
  const auto before = er::batch_manifest(o);
  const auto& build = before["build"];
  for (const char* lib : {"libherding_scenario.so", "libimmune_core.so", "libherding_control.so"}) {
    EXPECT_TRUE(build.contains(lib)) << lib << " in " << build.dump();
  }
  EXPECT_FALSE(build.contains("libc.so.6")) << build.dump();
  EXPECT_TRUE(before["plugins"].empty()) << before.dump();
  EXPECT_EQ(before["parameters"]["sheep_model"], "paper");
  EXPECT_EQ(er::batch_manifest(o), before);  // the same code: the same batch
  write_text(exe, "another build");
  const auto after = er::batch_manifest(o);
  EXPECT_NE(after["build"][fs::path(exe).filename().string()],
            before["build"][fs::path(exe).filename().string()]);
  fs::remove(exe);
}

// Tests that a batch whose stderr is not a terminal reports progress as whole lines, about
// one per tenth of the batch, not as carriage-return updates of a bar.
TEST(Batch, ProgressOffATerminalIsAFewLines) {
  const std::string out = ::testing::TempDir() + "/batch_lines_" + std::to_string(::getpid());
  fs::remove_all(out);
  std::string err;
  {
    herding_testing::ChildProcess batch({EXPERIMENT_RUNNER_EXE, "batch",
                                         std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml",
                                         "--seeds", "10", "--strategies", "greedy", "--engine",
                                         "point", "--out", out, "--no-figures"});
    const int rc = batch.wait_exit(120.0);
    err = batch.output(herding_testing::ChildProcess::Stream::kStderr);
    ASSERT_EQ(rc, 0) << err;
  }
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;
  std::size_t lines = 0;
  for (std::size_t at = err.find("batch: "); at != std::string::npos;
       at = err.find("batch: ", at + 1)) {
    ++lines;
  }
  EXPECT_GE(lines, 2u) << err;   // the start and the end at least
  EXPECT_LE(lines, 12u) << err;  // 10 episodes: at most one a tenth, plus the start
  EXPECT_NE(err.find("10/10 episodes done"), std::string::npos) << err;
  // Resumed with --no-figures: the table is named, the figure that was not drawn is not.
  std::string text;
  {
    herding_testing::ChildProcess batch({EXPERIMENT_RUNNER_EXE, "batch",
                                         std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml",
                                         "--seeds", "10", "--strategies", "greedy", "--engine",
                                         "point", "--no-figures", "--out", out});
    ASSERT_EQ(batch.wait_exit(120.0), 0);
    text = batch.output(herding_testing::ChildProcess::Stream::kStdout);
  }
  EXPECT_NE(text.find("table: " + out + "/table.md"), std::string::npos) << text;
  EXPECT_EQ(text.find("comparison.png"), std::string::npos) << text;
  fs::remove_all(out);
}
// Tests that merged tables tell degraded successes (a controller lost or a deadline missed)
// from plain ones: counted in results.json, shown in table.md, flagged in episodes.csv.
TEST(Batch, MergeCountsDegradedEpisodes) {
  const std::string m = ::testing::TempDir() + "/batch_degraded_" + std::to_string(::getpid());
  const std::string me = m + "/episodes/immune/";
  fs::remove_all(m);
  for (int i = 0; i < 3; ++i) {
    nlohmann::json j = {{"outcome", "success"},
                        {"seed", i + 1},
                        {"strategy", "immune"},
                        {"time_to_herd_s", 5.0},
                        {"degraded", i == 1}};
    write_text(me + "seed_" + std::to_string(i + 1) + "/summary.json", j.dump());
  }
  const auto res = er::merge_batches({m}, m);
  EXPECT_EQ(res["strategies"]["immune"]["successes"], 3);
  EXPECT_EQ(res["strategies"]["immune"]["degraded"], 1);
  std::ifstream md(m + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| immune | 3 | 0 | 100% (1 degraded) |"), std::string::npos) << table;
  std::ifstream csv(m + "/episodes.csv");
  const std::string rows((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(rows.find(",degraded\n"), std::string::npos) << rows;
  EXPECT_NE(rows.find("immune,2,success,"), std::string::npos) << rows;
  EXPECT_NE(rows.find(",true\n"), std::string::npos) << rows;
  fs::remove_all(m);
}

// Tests that merged tables report stalls: each episode's stalled_s in episodes.csv, the cell's
// median, maximum and count over 5 s in results.json and table.md, "-" for older summaries.
TEST(Batch, MergeReportsStalledTime) {
  const std::string m = ::testing::TempDir() + "/batch_stalled_" + std::to_string(::getpid());
  fs::remove_all(m);
  const double stalled_s[] = {0.0, 1.5, 7.25, 30.0};
  for (int i = 0; i < 4; ++i) {
    nlohmann::json j = {{"outcome", i < 2 ? "success" : "time_limit"},
                        {"seed", i + 1},
                        {"strategy", "immune_plus"},
                        {"stalled_s", stalled_s[i]}};
    if (i < 2) j["time_to_herd_s"] = 5.0;
    write_text(m + "/episodes/immune_plus/seed_" + std::to_string(i + 1) + "/summary.json",
               j.dump());
  }
  write_text(m + "/episodes/greedy/seed_1/summary.json",
             R"({"outcome": "success", "seed": 1, "strategy": "greedy", "time_to_herd_s": 4})");
  const auto res = er::merge_batches({m}, m);
  const auto& st = res["strategies"]["immune_plus"]["stalled_s"];
  EXPECT_DOUBLE_EQ(st["median"].get<double>(), (1.5 + 7.25) / 2);
  EXPECT_DOUBLE_EQ(st["max"].get<double>(), 30.0);
  EXPECT_EQ(st["over_5s"], 2);
  EXPECT_TRUE(res["strategies"]["greedy"]["stalled_s"]["max"].is_null());
  std::ifstream md(m + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| stalled > 5 s (max s) |"), std::string::npos) << table;
  EXPECT_NE(table.find(" 2 (30.0) |\n"), std::string::npos) << table;
  EXPECT_NE(table.find("| greedy |"), std::string::npos) << table;
  std::ifstream csv(m + "/episodes.csv");
  const std::string rows((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(rows.find(",stalled_s,degraded\n"), std::string::npos) << rows;
  EXPECT_NE(rows.find(",7.250000,false\n"), std::string::npos) << rows;
  fs::remove_all(m);
}

// Tests that a batch whose seeds all gave the same episode (no source of randomness) says so,
// on stderr, in results.json and under table.md, naming --start-jitter-m; and that seeds
// giving different episodes raise no warning (issue 28).
TEST(Batch, MergeWarnsWhenEverySeedGivesTheSameEpisode) {
  const std::string m = ::testing::TempDir() + "/batch_same_" + std::to_string(::getpid());
  fs::remove_all(m);
  for (const char* st : {"immune", "greedy"}) {
    for (int i = 0; i < 3; ++i) {
      nlohmann::json j = {{"outcome", "success"},
                          {"seed", i + 1},
                          {"strategy", st},
                          {"wall_time_s", 1.0 + i},  // the run, not the episode
                          {"time_to_herd_s", std::string(st) == "immune" ? 5.0 : 5.0 + i}};
      write_text(m + "/episodes/" + st + "/seed_" + std::to_string(i + 1) + "/summary.json",
                 j.dump());
    }
  }
  const auto res = er::merge_batches({m}, m);
  EXPECT_EQ(res["strategies"]["immune"]["distinct_episodes"], 1);
  EXPECT_EQ(res["strategies"]["greedy"]["distinct_episodes"], 3);
  ASSERT_EQ(res["warnings"].size(), 1u) << res["warnings"];
  const std::string warning = res["warnings"][0].get<std::string>();
  EXPECT_EQ(warning.rfind("immune: all 3 seeds gave the same episode", 0), 0u) << warning;
  EXPECT_NE(warning.find("--start-jitter-m"), std::string::npos) << warning;
  std::ifstream md(m + "/table.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("**Warning:** immune: all 3 seeds"), std::string::npos) << table;
  fs::remove_all(m);
}
