#include "ode_world/arena.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ode_world {
namespace {

// Tests that the default arena is the MiroSot middle-league field.
TEST(Arena, DefaultIsMiroSotField) {
  const Arena a{ArenaConfig{}};
  EXPECT_DOUBLE_EQ(a.length_m(), 2.2);
  EXPECT_DOUBLE_EQ(a.width_m(), 1.8);
  EXPECT_DOUBLE_EQ(a.config().wall_height_m, 0.05);
}

// Tests that inside() honours walls, margins and the 45 degree corner triangles.
TEST(Arena, InsideHonoursWallsAndCorners) {
  const Arena a{ArenaConfig{}};
  EXPECT_TRUE(a.inside(0, 0));
  EXPECT_TRUE(a.inside(1.09, 0));
  EXPECT_FALSE(a.inside(1.11, 0));
  EXPECT_FALSE(a.inside(1.05, 0, 0.06));
  EXPECT_FALSE(a.inside(1.09, 0.89));  // inside the corner triangle
  EXPECT_TRUE(a.inside(1.05, 0.80));
}

// Tests that the safety zone and obstacles are circles.
TEST(Arena, SafetyZoneAndObstaclesAreCircles) {
  ArenaConfig c;
  c.safety_zone = {0.5, 0.2, 0.1};
  c.obstacles.push_back({{-0.3, 0.0, 0.05}, 0.05});
  const Arena a{c};
  EXPECT_TRUE(a.in_safety_zone(0.55, 0.25));
  EXPECT_FALSE(a.in_safety_zone(0.6, 0.3));
  EXPECT_TRUE(a.hits_obstacle(-0.3, 0.04));
  EXPECT_TRUE(a.hits_obstacle(-0.3, 0.08, 0.04));
  EXPECT_FALSE(a.hits_obstacle(-0.3, 0.08));
}

// Tests that inconsistent arena figures are refused with the field named.
TEST(Arena, RejectsInconsistentConfig) {
  ArenaConfig c;
  c.x_max_m = -2.0;
  EXPECT_THROW(Arena{c}, std::invalid_argument);
  ArenaConfig d;
  d.safety_zone.radius_m = std::nan("");
  try {
    Arena a{d};
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("safety_zone"), std::string::npos);
  }
}

}  // namespace
}  // namespace ode_world
