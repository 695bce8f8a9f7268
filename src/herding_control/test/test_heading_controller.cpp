#include <gtest/gtest.h>

#include <cmath>

#include "herding_control/heading_controller.hpp"

using namespace herding_control;

// Tests that a robot facing its desired direction drives straight at the desired speed,
// capped at the speed limit.
TEST(HeadingController, AlignedDrivesStraight) {
  ControlConfig c;
  HeadingController h(c);
  Twist t = h.track_velocity(0.0, {0.3, 0.0});
  EXPECT_NEAR(t.linear_mps, 0.3, 1e-12);
  EXPECT_NEAR(t.angular_radps, 0.0, 1e-12);
  t = h.track_velocity(M_PI_2, {0.0, 5.0});
  EXPECT_NEAR(t.linear_mps, c.max_linear_mps, 1e-12);
}

// Tests that a heading error turns counter-clockwise for a goal on the left (REP-103), with the
// angular rate saturated, and that a goal behind is driven backwards or turned to.
TEST(HeadingController, TurnsTowardsGoalWithinLimits) {
  ControlConfig c;
  c.max_angular_radps = 2.0;
  HeadingController h(c);
  Twist t = h.track_velocity(0.0, {0.1, 0.1});  // 45 deg to the left
  EXPECT_GT(t.angular_radps, 0.0);
  EXPECT_LE(t.angular_radps, 2.0);
  EXPECT_NEAR(t.linear_mps, std::hypot(0.1, 0.1) * std::cos(M_PI_4), 1e-12);
  t = h.track_velocity(0.0, {0.1, -0.1});
  EXPECT_LT(t.angular_radps, 0.0);
  t = h.track_velocity(0.0, {-0.2, 0.0});  // straight behind
  EXPECT_NEAR(t.linear_mps, -0.2, 1e-12);
  c.allow_reverse = false;
  t = HeadingController(c).track_velocity(0.0, {-0.2, 0.01});
  EXPECT_NEAR(t.linear_mps, 0.0, 1e-12);  // turns on the spot first
  EXPECT_NEAR(std::abs(t.angular_radps), 2.0, 1e-12);
}

// Tests that a target point is approached at gain * distance and reached (stop) within tolerance.
TEST(HeadingController, TracksPoint) {
  ControlConfig c;
  c.position_gain = 2.0;
  HeadingController h(c);
  Twist t = h.track_point({0, 0}, 0.0, {0.1, 0.0});
  EXPECT_NEAR(t.linear_mps, 0.2, 1e-12);
  t = h.track_point({0, 0}, 0.0, {0.001, 0.0});
  EXPECT_EQ(t.linear_mps, 0.0);
  EXPECT_EQ(t.angular_radps, 0.0);
  t = h.track_velocity(0.0, {NAN, 0.0});
  EXPECT_EQ(t.linear_mps, 0.0);
}
