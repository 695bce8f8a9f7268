// The runner's records under a CPU hog: issue 19 saw WorldStates missing from
// trajectories.csv and the summary's tick count on a loaded machine (load average 3) while
// ode_world stepped every tick. The start was fixed by gating tick 0 on the recorder; this
// runs a whole DDS episode with every core busy and the runner at a lower priority than the
// world and agents, so it falls behind them, and requires every tick in its records.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine_parity.hpp"
#include "herding_scenario/episode_plan.hpp"
#include "inproc_episode.hpp"

namespace fs = std::filesystem;
namespace er = experiment_runner;

namespace {

// One busy child per core, killed (by pid) when the hog goes out of scope.
class CpuHog {
 public:
  explicit CpuHog(long count) {
    for (long i = 0; i < count; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        volatile unsigned long spin = 0;
        for (;;) spin = spin + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~CpuHog() {
    for (pid_t pid : pids_) kill(pid, SIGKILL);
    for (pid_t pid : pids_) waitpid(pid, nullptr, 0);
  }
  std::size_t size() const { return pids_.size(); }

 private:
  std::vector<pid_t> pids_;
};

// Runs argv with its priority lowered by `nice_increment`, output to `log`; its exit code.
int run_niced(const std::vector<std::string>& argv, int nice_increment, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpriority(PRIO_PROCESS, 0, nice_increment);
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

}  // namespace

// Tests that a DDS episode run while every core is busy, with the runner below the world's
// and the agents' priority, records every world state: ticks 0..last in trajectories.csv,
// the summary's tick count, and no missing ticks marked.
TEST(RecordingUnderLoad, EveryTickIsRecordedUnderACpuHog) {
  const std::string out = ::testing::TempDir() + "under_load_" + std::to_string(getpid());
  fs::remove_all(out);
  int exit_code = -1;
  std::size_t hogs = 0;
  {
    const CpuHog hog(sysconf(_SC_NPROCESSORS_ONLN));
    hogs = hog.size();
    exit_code = run_niced(
        {EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
         "--seed", "2", "--out", out, "--no-figures"},
        5, out + ".log");
  }
  ASSERT_GE(hogs, 1u);
  const std::string log = read_text(out + ".log");
  ASSERT_EQ(exit_code, 0) << log;
  const auto summary = nlohmann::json::parse(read_text(out + "/summary.json"));
  EXPECT_EQ(summary["missing_ticks"], 0) << summary["missing_tick_ranges"].dump() << "\n" << log;
  std::set<long> ticks;
  std::istringstream csv(read_text(out + "/trajectories.csv"));
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) ticks.insert(std::stol(line.substr(0, line.find(','))));
  ASSERT_FALSE(ticks.empty()) << log;
  EXPECT_EQ(*ticks.begin(), 0);
  EXPECT_EQ(static_cast<std::size_t>(*ticks.rbegin() + 1), ticks.size()) << "a tick is missing";
  EXPECT_EQ(summary["ticks"].get<std::size_t>(), ticks.size());
}

// Tests that lockstep loses no tick under any load (issue 28): the same short DDS episode, on
// new processes each time, repeated 30 times while every core runs a busy child, records
// ticks 0..last every time and gives exactly the in-process episode. Not timed: the hogs only
// make the start race (a writer matching the recorder after tick 0) and late samples likely.
TEST(RecordingUnderLoad, RepeatedLockstepEpisodesLoseNoTickAndMatchInProcess) {
  er::Scenario s = er::load_scenario(std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml");
  s.time_limit_s = 1.0;  // 50 ticks: the start is what is under test, and 30 of them
  er::EpisodeRequest request;
  request.seed = 2;
  const er::EpisodePlan plan = er::plan_episode(s, request);
  const std::string out = ::testing::TempDir() + "lockstep_x30_" + std::to_string(getpid());
  fs::remove_all(out);
  er::InprocEpisodeOptions in;
  in.out_dir = out + "/inproc";
  ASSERT_EQ(er::run_inproc_episode(plan, in).outcome, er::Outcome::kTimeLimit);
  constexpr int kRepeats = 30;
  int lost_ticks = 0, different = 0;
  std::string why;
  {
    // Two per core: more runnable processes than cores, as on the loaded machine of the issue.
    const CpuHog hog(2 * sysconf(_SC_NPROCESSORS_ONLN));
    ASSERT_GE(hog.size(), 2u);
    for (int i = 0; i < kRepeats; ++i) {
      er::DdsEpisodeOptions dds;
      dds.verbose = false;
      dds.out_dir = out + "/dds" + std::to_string(i);
      const er::EpisodeResult r = er::run_dds_episode(plan, dds);
      ASSERT_EQ(r.outcome, er::Outcome::kTimeLimit) << "episode " << i << ": " << r.report;
      const auto summary = nlohmann::json::parse(read_text(dds.out_dir + "/summary.json"));
      const auto missing = summary["missing_ticks"].get<int>();
      if (missing > 0) {
        lost_ticks += missing;
        why +=
            "\nepisode " + std::to_string(i) + ": missing " + summary["missing_tick_ranges"].dump();
        EXPECT_TRUE(summary["degraded"].get<bool>()) << "a tick lost, yet not degraded";
      }
      const auto differences = er::compare_episode_results(in.out_dir, dds.out_dir, 3);
      if (!differences.empty()) {
        ++different;
        why += "\nepisode " + std::to_string(i) + ": " + differences.front();
      }
    }
  }
  EXPECT_EQ(lost_ticks, 0) << why;
  EXPECT_EQ(different, 0) << why;
}
