#include "herding_geometry/role.hpp"

#include <gtest/gtest.h>

#include <string>

namespace herding_geometry {
namespace {

// Tests that roles print as the configuration files spell them and keep the message's values
// (RobotState ROLE_DOG = 0, ROLE_SHEEP = 1).
TEST(Role, PrintsAsConfigFilesSpellItAndMatchesTheMessage) {
  EXPECT_EQ(std::string(to_string(Role::kDog)), "dog");
  EXPECT_EQ(std::string(to_string(Role::kSheep)), "sheep");
  EXPECT_EQ(static_cast<int>(Role::kDog), 0);
  EXPECT_EQ(static_cast<int>(Role::kSheep), 1);
}

}  // namespace
}  // namespace herding_geometry
