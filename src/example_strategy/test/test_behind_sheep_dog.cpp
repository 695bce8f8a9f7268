#include <gtest/gtest.h>
#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "herding_testing/child_process.hpp"
#include "immune_core/plugin_loader.hpp"
#include "immune_core/registry.hpp"

using herding_testing::ChildProcess;

// Tests that loading the plugin registers "example-behind" and that it targets a point behind
// the nearest sheep outside the zone, away from the zone.
TEST(ExampleStrategy, PluginRegistersAndDecides) {
  immune_core::load_strategy_plugins({std::getenv("EXAMPLE_STRATEGY_PLUGIN")});
  auto dog = immune_core::make_dog_strategy("example-behind", {{"offset_m", 0.1}});
  ASSERT_TRUE(dog);
  immune_core::Observation o;
  o.arena.safety_zone = {1.0, 0.0, 0.2};
  o.sheep = {{10, {0.0, 0.0}}, {11, {0.95, 0.0}}};  // 11 is already in the zone
  const auto d = dog->decide(o, {});
  ASSERT_TRUE(d.has_target);
  EXPECT_EQ(d.target_sheep_id, 10u);
  EXPECT_NEAR(d.target_m.x(), -0.1, 1e-12);
  EXPECT_THROW(immune_core::make_dog_strategy("example-behind", {{"nope", 1}}),
               immune_core::ParameterError);
}

// Tests that dog_agent runs the plugin strategy its file names (strategy.name, with the
// library from --plugin) and exits cleanly on SIGTERM.
TEST(ExampleStrategy, DogAgentRunsItByName) {
  const std::string config = ::testing::TempDir() + "example_strategy.yaml";
  std::ofstream(config) << "strategy: {name: example-behind, params: {offset_m: 0.1}}\n";
  ChildProcess dog({std::getenv("HERDING_DOG_AGENT"), "--config", config, "--robot-id", "1",
                    "--insecure", "--plugin", std::getenv("EXAMPLE_STRATEGY_PLUGIN")});
  EXPECT_TRUE(dog.wait_for_line("\\(example-behind\\) running", 20.0)) << dog.output();
  EXPECT_EQ(dog.stop(SIGTERM, 5.0), 0) << dog.output();
}

namespace {
std::string read_text(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}
}  // namespace

// Tests that experiment_runner runs the plugin strategy from the package's own scenario (which
// names the library under plugins and the strategy by name) like a built-in one, in one process
// and over DDS, and that the dog herds the sheep with it.
TEST(ExampleStrategy, ExperimentRunnerRunsItFromItsScenario) {
  // The scenario names the plugin by file name: dlopen() finds it through LD_LIBRARY_PATH, as
  // the colcon install's setup script arranges for installed packages.
  const std::string plugin = std::getenv("EXAMPLE_STRATEGY_PLUGIN");
  const char* old_path = std::getenv("LD_LIBRARY_PATH");
  const std::string path =
      plugin.substr(0, plugin.rfind('/')) + (old_path ? std::string(":") + old_path : "");
  ChildProcess::Options options;
  options.env = {{"LD_LIBRARY_PATH", path}};
  for (const std::string mode : {"--inproc", ""}) {
    const std::string out =
        ::testing::TempDir() + "example_run" + (mode.empty() ? "_dds" : "_inproc");
    std::vector<std::string> argv{std::getenv("HERDING_EXPERIMENT_RUNNER"),
                                  "run",
                                  std::getenv("EXAMPLE_SCENARIO"),
                                  "--out",
                                  out,
                                  "--no-figures"};
    if (!mode.empty()) argv.push_back(mode);
    std::string log;
    EXPECT_EQ(herding_testing::run(argv, 55.0, &log, options), 0) << mode << "\n" << log;
    const std::string summary = read_text(out + "/summary.json");
    EXPECT_NE(summary.find("\"strategy\": \"example-behind\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"outcome\": \"success\""), std::string::npos) << mode << "\n" << log;
  }
}

// Tests that the dogs.yaml `experiment_runner configs` writes names the scenario's plugin by
// the file it loaded (the scenario gives a bare name, found through LD_LIBRARY_PATH), so the
// printed dog_agent command loads it without the overlay sourced (no LD_LIBRARY_PATH at all).
TEST(ExampleStrategy, ConfigsWritesAPluginPathThatLoadsUnsourced) {
  const std::string plugin = std::getenv("EXAMPLE_STRATEGY_PLUGIN");
  ChildProcess::Options sourced;
  sourced.env = {{"LD_LIBRARY_PATH", plugin.substr(0, plugin.rfind('/'))}};
  const std::string out = ::testing::TempDir() + "example_configs";
  std::string printed;
  ASSERT_EQ(herding_testing::run({std::getenv("HERDING_EXPERIMENT_RUNNER"), "configs",
                                  std::getenv("EXAMPLE_SCENARIO"), "--out", out, "--insecure"},
                                 60.0, &printed, sourced),
            0)
      << printed;
  const std::string dogs = read_text(out + "/dogs.yaml");
  EXPECT_NE(dogs.find("plugins:\n    - " + plugin + "\n"), std::string::npos) << dogs;
  const auto dog_at = printed.find("/dog_agent ");
  ASSERT_NE(dog_at, std::string::npos) << printed;
  const auto line_at = printed.rfind('\n', dog_at) + 1;
  const std::string dog_line = printed.substr(line_at, printed.find('\n', dog_at) - line_at);
  ChildProcess::Options unsourced;
  unsourced.env = {{"LD_LIBRARY_PATH", ""}};
  ChildProcess dog({"/bin/bash", "-c", dog_line}, unsourced);
  EXPECT_TRUE(dog.wait_for_line("\\(example-behind\\) running", 20.0)) << dog.output();
  EXPECT_EQ(dog.stop(SIGTERM, 5.0), 0) << dog.output();
}

namespace {
struct Command {
  int exit_code = -1;
  std::string output;
};
Command run_command(const std::string& cmd, const std::string& log) {
  const int status = std::system((cmd + " > '" + log + "' 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}
}  // namespace

// Tests that a batch rerun after the plugin library changed (rebuilt) does not reuse the
// episodes of the old one: it refuses, naming the library, and runs nothing; unchanged, the
// same command resumes. It used to print "1 already done, 0 run" with the old numbers.
TEST(ExampleStrategy, BatchRefusesEpisodesOfAChangedPlugin) {
  const std::string dir = ::testing::TempDir() + "batch_plugin_" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string plugin = dir + "/libexample_copy.so";
  std::filesystem::copy_file(std::getenv("EXAMPLE_STRATEGY_PLUGIN"), plugin);
  std::string scenario = read_text(std::getenv("EXAMPLE_SCENARIO"));
  const std::string named = "plugins: [libexample_strategy.so]";
  ASSERT_NE(scenario.find(named), std::string::npos);
  scenario.replace(scenario.find(named), named.size(), "plugins: [./libexample_copy.so]");
  std::ofstream(dir + "/scenario.yaml") << scenario;
  const std::string batch = std::string(std::getenv("HERDING_EXPERIMENT_RUNNER")) + " batch '" +
                            dir + "/scenario.yaml' --seeds 1 --strategies example-behind " +
                            "--engine point --no-figures --out '" + dir + "/out'";
  const std::string summary = dir + "/out/episodes/example-behind/seed_1/summary.json";
  const Command first = run_command(batch, dir + "/first.log");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(std::filesystem::exists(summary)) << first.output;
  const Command again = run_command(batch, dir + "/again.log");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("1 already done, 0 run"), std::string::npos) << again.output;

  const auto written = std::filesystem::last_write_time(summary);
  std::ofstream(plugin, std::ios::app) << "rebuilt";  // other bytes, still a loadable library
  const Command changed = run_command(batch, dir + "/changed.log");
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("plugins.libexample_copy.so"), std::string::npos) << changed.output;
  EXPECT_NE(changed.output.find("nothing was run"), std::string::npos) << changed.output;
  EXPECT_EQ(std::filesystem::last_write_time(summary), written) << "an episode ran again";
}
