#include <gtest/gtest.h>

#include <string>

#include "ode_world/server_config.hpp"

using ode_world::ConfigError;
using ode_world::parse_server_config;

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse_server_config(yaml, "server.yaml", ".");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// Tests that a complete server file is read into the config with its robots and clock.
TEST(ServerConfig, ReadsRobotsAndClock) {
  const auto c = parse_server_config(
      "clock: {mode: realtime, realtime_factor: 2.0}\n"
      "max_ticks: 100\n"
      "expected_controllers: [1, 2]\n"
      "robots:\n"
      "  - {id: 1, role: dog, x_m: -0.5, y_m: 0.2, yaw_rad: 0.5}\n"
      "  - {id: 2, role: sheep, x_m: 0.1, y_m: -0.2}\n",
      "server.yaml", ".");
  EXPECT_EQ(c.clock, ode_world::ClockMode::kRealtime);
  EXPECT_DOUBLE_EQ(c.realtime_factor, 2.0);
  EXPECT_EQ(c.max_ticks, 100u);
  ASSERT_EQ(c.robots.size(), 2u);
  EXPECT_EQ(c.robots[0].role, ode_world::Role::kDog);
  EXPECT_DOUBLE_EQ(c.robots[0].yaw_rad, 0.5);
  EXPECT_EQ(c.robots[1].role, ode_world::Role::kSheep);
  EXPECT_EQ(c.expected_controllers, (std::vector<std::uint32_t>{1, 2}));
}

// Tests that bad input names the file, line and key and says what was expected.
TEST(ServerConfig, BadInputNamesFileLineAndKey) {
  const std::string unknown = error_of("clock: {mode: lockstep}\nspeed: 3\n");
  EXPECT_NE(unknown.find("server.yaml:2:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("server.yaml:2:1: speed: unknown key"), std::string::npos) << unknown;
  const std::string mode = error_of("clock:\n  mode: fast\n");
  EXPECT_NE(mode.find("server.yaml:2:"), std::string::npos) << mode;
  EXPECT_NE(mode.find("clock.mode"), std::string::npos) << mode;
  const std::string role = error_of("robots:\n  - {id: 1, role: cat, x_m: 0, y_m: 0}\n");
  EXPECT_NE(role.find("robots[0].role"), std::string::npos) << role;
  const std::string outside = error_of("robots:\n  - {id: 1, role: dog, x_m: 5.0, y_m: 0}\n");
  EXPECT_NE(outside.find("outside the arena"), std::string::npos) << outside;
  const std::string dup = error_of(
      "robots:\n  - {id: 1, role: dog, x_m: 0, y_m: 0}\n  - {id: 1, role: dog, x_m: 0.3, y_m: "
      "0}\n");
  EXPECT_NE(dup.find("duplicate robot id 1"), std::string::npos) << dup;
  const std::string missing = error_of("robots:\n  - {id: 1, role: dog, x_m: 0}\n");
  EXPECT_NE(missing.find("robots[0].y_m"), std::string::npos) << missing;
  const std::string negative = error_of("clock: {command_deadline_s: -1}\n");
  EXPECT_NE(negative.find("clock.command_deadline_s: out of range: expected a number > 0"),
            std::string::npos)
      << negative;
  const std::string type = error_of("max_ticks: many\n");
  EXPECT_NE(type.find("max_ticks"), std::string::npos) << type;
  const std::string syntax = error_of("robots: [\n");
  EXPECT_NE(syntax.find("server.yaml:"), std::string::npos) << syntax;
}
