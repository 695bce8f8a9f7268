#include "herding_agents/strategy_plugins.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

// Tests that HERDING_AGENTS_PLUGINS is read as a colon-separated list, empty items skipped,
// and that no variable means no plugins.
TEST(StrategyPlugins, ReadsTheEnvironmentList) {
  unsetenv("HERDING_AGENTS_PLUGINS");
  EXPECT_TRUE(herding_agents::plugins_from_environment().empty());
  setenv("HERDING_AGENTS_PLUGINS", "/opt/a.so::libb.so:", 1);
  EXPECT_EQ(herding_agents::plugins_from_environment(),
            (std::vector<std::string>{"/opt/a.so", "libb.so"}));
  unsetenv("HERDING_AGENTS_PLUGINS");
}
