// The by-hand path of issue 30, as a user takes it: `experiment_runner configs` prints the
// commands, each is run as printed (recorder, world, agents), they all end with the world, and
// the printed `judge` line gives the outcome, summary and figures of a simulated episode.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "herding_testing/child_process.hpp"

using herding_testing::ChildProcess;

namespace {

std::string read_text(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

// The command lines configs printed (not its comments), in order.
std::vector<std::string> command_lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#' && line.rfind("wrote ", 0) != 0) lines.push_back(line);
  }
  return lines;
}

}  // namespace

// Tests that configs' printed commands run as printed on the secured bus (each process with its
// identity), that the recorder, the agents (--exit-with-world) and the world all exit 0 once
// the world reaches its time limit, and that the printed judge line judges the recording like
// a simulated episode: the outcome, time to herd and ticks of the same seed run in process,
// with summary.json, the text summary and the figures.
TEST(HandRun, ConfigsCommandsRunEndAndAreJudged) {
  const std::string dir = ::testing::TempDir() + "hand_run";
  std::filesystem::remove_all(dir);
  const std::string scenario = std::string(SCENARIO_DIR) + "/physical_2dogs_1sheep.yaml";
  std::string printed;
  ASSERT_EQ(herding_testing::run({EXPERIMENT_RUNNER_EXE, "configs", scenario, "--out", dir,
                                  "--seed", "1", "--secure", dir + "_credentials"},
                                 120.0, &printed),
            0)
      << printed;
  EXPECT_NE(printed.find("DDS Security with the credentials in " + dir + "_credentials"),
            std::string::npos)
      << printed;
  const std::vector<std::string> lines = command_lines(printed);
  ASSERT_EQ(lines.size(), 6u) << printed;  // record, world, 2 dogs, sheep, judge
  EXPECT_NE(lines[2].find("HERDING_DDS_IDENTITY=dog_1 "), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find(" --exit-with-world"), std::string::npos) << lines[2];
  auto shell = [](const std::string& line) {
    return std::make_unique<ChildProcess>(std::vector<std::string>{"/bin/bash", "-c", line});
  };
  auto recorder = shell(lines[0]);
  ASSERT_TRUE(recorder->wait_for_line("start the world", 30.0)) << recorder->output();
  std::vector<std::unique_ptr<ChildProcess>> processes;
  for (std::size_t i = 1; i < 5; ++i) processes.push_back(shell(lines[i]));
  // Lockstep at full speed: the 4550 ticks of the time limit take a few seconds alone.
  for (auto& p : processes) EXPECT_EQ(p->wait_exit(150.0), 0) << p->output_tail();
  EXPECT_EQ(recorder->wait_exit(30.0), 0) << recorder->output_tail();
  EXPECT_NE(recorder->output().find("the world ended"), std::string::npos);

  std::string report;
  ASSERT_EQ(herding_testing::run({"/bin/bash", "-c", lines[5]}, 120.0, &report), 0) << report;
  EXPECT_NE(report.find("outcome: success"), std::string::npos) << report;
  const nlohmann::json judged = nlohmann::json::parse(read_text(dir + "/summary.json"));
  EXPECT_EQ(judged["mode"], "recording");
  EXPECT_EQ(judged["recording"]["time"], "sim time");
  EXPECT_TRUE(std::filesystem::exists(dir + "/trajectories.csv"));
  if (report.find("figures/") != std::string::npos) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/figures/episode.png"));
  }

  const std::string inproc = ::testing::TempDir() + "hand_run_inproc";
  std::string log;
  ASSERT_EQ(herding_testing::run({EXPERIMENT_RUNNER_EXE, "run", scenario, "--seed", "1", "--inproc",
                                  "--out", inproc, "--no-figures", "--quiet"},
                                 120.0, &log),
            0)
      << log;
  const nlohmann::json simulated = nlohmann::json::parse(read_text(inproc + "/summary.json"));
  EXPECT_EQ(judged["outcome"], simulated["outcome"]);
  EXPECT_EQ(judged["time_to_herd_s"], simulated["time_to_herd_s"]);
  EXPECT_EQ(judged["ticks"], simulated["ticks"]);
  EXPECT_EQ(judged["missing_ticks"], 0);
}
