#include "herding_config/config_error.hpp"

#include <gtest/gtest.h>

using herding_config::ConfigError;

// Tests that what() reads file:line:column: key: message and the parts are kept.
TEST(ConfigError, FormatsFileLineColumnKeyMessage) {
  const ConfigError e("a.yaml", 3, 5, "dogs.perception.detection_range_m", "out of range");
  EXPECT_STREQ(e.what(), "a.yaml:3:5: dogs.perception.detection_range_m: out of range");
  EXPECT_EQ(e.file(), "a.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 5);
  EXPECT_EQ(e.key(), "dogs.perception.detection_range_m");
  EXPECT_EQ(e.message(), "out of range");
}

// Tests that an unknown position and an empty key are left out instead of printed as 0 or "".
TEST(ConfigError, LeavesOutUnknownPositionAndKey) {
  EXPECT_STREQ(ConfigError("a.yaml", 0, 0, "", "cannot open x").what(), "a.yaml: cannot open x");
  EXPECT_STREQ(ConfigError("a.yaml", 2, 1, "", "not valid YAML").what(),
               "a.yaml:2:1: not valid YAML");
}
