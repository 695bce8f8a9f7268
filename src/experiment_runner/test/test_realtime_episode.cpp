// A real-time episode of `experiment_runner run --realtime`, as a user runs it: every
// controller must answer (nearly) every tick the world published.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

int run(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    if (!freopen(log.c_str(), "w", stdout) || !freopen(log.c_str(), "a", stderr)) _exit(126);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Answers {
  std::string who;
  long ticks = 0;
  long skipped = 0;
};

// Every agent's exit line ("... <who> exiting: ticks=N resends=N skipped=N ...") in `dir`.
std::vector<Answers> exit_lines(const std::string& dir) {
  std::vector<Answers> out;
  const std::regex line(R"(\] (.+) exiting: ticks=(\d+) resends=\d+ skipped=(\d+))");
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string text = read(e.path().string());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), line);
         it != std::sregex_iterator(); ++it) {
      out.push_back({(*it)[1], std::stol((*it)[2]), std::stol((*it)[3])});
    }
  }
  return out;
}

}  // namespace

// Tests that in a real-time episode with two dogs exchanging signals every controller answers
// at least 90% of the world's ticks (a loaded machine makes a dog miss some; measured under a
// load average of 25: 95%, where the old peer wait gave 71-89% there and half on an idle one). A
// dog used to wait for each peer's signal of the previous tick as in lockstep; a peer that had
// skipped that tick never sent it, so the dog skipped the next one, and the two dogs went on
// skipping every other tick in turn (154 of 313). And that the record, on the secured bus (the
// default), starts at tick 0 with no tick missing: the world used to publish before the
// recorder had matched and lost ticks 0-19 (issue 28); it now waits for START as lockstep does.
TEST(RealtimeEpisode, EveryControllerAnswersNearlyEveryTick) {
  const std::string out = ::testing::TempDir() + "/realtime_" + std::to_string(getpid());
  fs::remove_all(out);
  ASSERT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--realtime", "--out", out},
          out + ".log"),
      0)
      << read(out + ".log");
  const std::string summary = read(out + "/summary.json");
  EXPECT_NE(summary.find("\"missing_ticks\": 0,"), std::string::npos) << summary;
  EXPECT_EQ(read(out + "/trajectories.csv").find("\n0,"),
            read(out + "/trajectories.csv").find('\n'))
      << "the first row is not tick 0";
  const std::string world = read(out + "/logs/ode_world.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(world, m, std::regex(R"(ode_world: (\d+) ticks)"))) << world;
  const long ticks = std::stol(m[1]);
  EXPECT_GT(ticks, 100);
  const auto answers = exit_lines(out + "/logs");
  ASSERT_EQ(answers.size(), 3u) << "two dogs and one sheep process";
  for (const Answers& a : answers) {
    SCOPED_TRACE(a.who);
    std::printf("%s: answered %ld of %ld ticks, skipped %ld\n", a.who.c_str(), a.ticks, ticks,
                a.skipped);
    EXPECT_GE(static_cast<double>(a.ticks), 0.90 * static_cast<double>(ticks));
    EXPECT_LE(static_cast<double>(a.skipped), 0.10 * static_cast<double>(ticks));
  }
}
