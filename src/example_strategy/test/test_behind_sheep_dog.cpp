#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "herding_agents/strategy_plugins.hpp"
#include "immune_core/registry.hpp"

// Tests that loading the plugin registers "example-behind" and that it targets a point behind
// the nearest sheep outside the zone, away from the zone.
TEST(ExampleStrategy, PluginRegistersAndDecides) {
  herding_agents::load_strategy_plugins({std::getenv("EXAMPLE_STRATEGY_PLUGIN")});
  auto dog = immune_core::make_dog_strategy("example-behind", {{"offset_m", 0.1}});
  ASSERT_TRUE(dog);
  immune_core::Observation o;
  o.zone.centre_m = {1.0, 0.0};
  o.zone.radius_m = 0.2;
  o.sheep = {{10, {0.0, 0.0}}, {11, {0.95, 0.0}}};  // 11 is already in the zone
  const auto d = dog->decide(o, {});
  ASSERT_TRUE(d.has_target);
  EXPECT_EQ(d.target_sheep_id, 10u);
  EXPECT_NEAR(d.target_m.x(), -0.1, 1e-12);
  EXPECT_THROW(immune_core::make_dog_strategy("example-behind", {{"nope", 1}}),
               immune_core::ParameterError);
}

// Tests that dog_agent runs the plugin strategy by name (--plugin + --strategy) and exits
// cleanly on SIGTERM.
TEST(ExampleStrategy, DogAgentRunsItByName) {
  const std::string config = ::testing::TempDir() + "example_strategy.yaml";
  const std::string log = ::testing::TempDir() + "example_strategy.err";
  std::ofstream(config) << "strategy: {params: {offset_m: 0.1}}\n";
  const pid_t pid = fork();
  if (pid == 0) {
    freopen(log.c_str(), "w", stderr);
    execl(std::getenv("HERDING_DOG_AGENT"), "dog_agent", "--config", config.c_str(), "--robot-id",
          "1", "--strategy", "example-behind", "--plugin", std::getenv("EXAMPLE_STRATEGY_PLUGIN"),
          nullptr);
    _exit(127);
  }
  std::string text;
  for (int i = 0; i < 200 && text.find("running") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::stringstream s;
    s << std::ifstream(log).rdbuf();
    text = s.str();
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_NE(text.find("(example-behind) running"), std::string::npos) << text;
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
}
