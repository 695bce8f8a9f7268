#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "herding_agents/bus_diagnostics.hpp"

// Tests that drops are all counted but warned about at most once per interval and kind, the
// next warning reporting how many were suppressed.
TEST(BusDiagnostics, CountsEverythingWarnsRateLimited) {
  std::vector<std::string> lines;
  herding_agents::BusDiagnostics d(3600.0, [&](const std::string& l) { lines.push_back(l); });
  for (int i = 0; i < 100; ++i) d.drop("world_state.nan_pose", "robot 3");
  d.drop("immune_signal.malformed", "x");
  EXPECT_EQ(d.count("world_state.nan_pose"), 100u);
  EXPECT_EQ(d.count("immune_signal.malformed"), 1u);
  EXPECT_EQ(d.total(), 101u);
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_NE(d.summary().find("world_state.nan_pose=100"), std::string::npos);

  herding_agents::BusDiagnostics fast(0.0, [&](const std::string& l) { lines.push_back(l); });
  lines.clear();
  fast.drop("k", "a");
  fast.drop("k", "b");
  EXPECT_EQ(lines.size(), 2u);
}
