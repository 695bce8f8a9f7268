#include "herding_control/world_snapshot.hpp"

#include <gtest/gtest.h>

using herding_control::RobotSnapshot;
using herding_control::WorldSnapshot;

// Tests that find() returns the robot of an id from the sorted list, and nullptr for an id
// between, before or after the ones present, and in an empty world.
TEST(WorldSnapshot, FindsRobotsByIdAndOnlyThose) {
  WorldSnapshot w;
  EXPECT_EQ(w.find(1), nullptr);
  for (std::uint32_t id : {2u, 5u, 11u}) {
    RobotSnapshot r;
    r.id = id;
    w.robots.push_back(r);
  }
  ASSERT_NE(w.find(5), nullptr);
  EXPECT_EQ(w.find(5)->id, 5u);
  EXPECT_EQ(w.find(2)->id, 2u);
  EXPECT_EQ(w.find(11)->id, 11u);
  EXPECT_EQ(w.find(1), nullptr);
  EXPECT_EQ(w.find(6), nullptr);
  EXPECT_EQ(w.find(12), nullptr);
}
