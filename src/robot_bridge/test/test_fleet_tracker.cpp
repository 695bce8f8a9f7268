#include "robot_bridge/fleet_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace robot_bridge;

namespace {
std::vector<RobotConfig> robots() {
  RobotConfig a;
  a.id = 1;
  a.role = Role::kDog;
  RobotConfig b;
  b.id = 2;
  RobotConfig c;
  c.id = 3;
  c.transport = Transport::kRos2;
  return {a, b, c};
}
VisionFrame frame(std::uint32_t n, std::vector<Detection> d) {
  VisionFrame f;
  f.sequence = n;
  f.frame_number = n;
  f.capture_time_ns = static_cast<std::uint64_t>(n) * 20000000ull;  // 50 Hz
  f.detections = std::move(d);
  return f;
}
}  // namespace

// Tests that a robot unseen for stale_frames camera frames is no longer alive.
TEST(FleetTracker, StaleAfterNFrames) {
  FleetTracker t(robots(), 3, 10.0);
  t.on_vision_frame(frame(1, {{1, 0.1f, 0.2f, 0.3f}, {2, 0.0f, 0.0f, 0.0f}}), 0.02, 0.02);
  EXPECT_TRUE(t.robot(1)->alive);
  EXPECT_FALSE(t.robot(3)->seen);
  t.on_vision_frame(frame(2, {{2, 0.0f, 0.0f, 0.0f}}), 0.04, 0.04);
  t.on_vision_frame(frame(3, {{2, 0.0f, 0.0f, 0.0f}}), 0.06, 0.06);
  EXPECT_TRUE(t.robot(1)->alive);  // 2 frames missed
  t.on_vision_frame(frame(4, {{2, 0.0f, 0.0f, 0.0f}}), 0.08, 0.08);
  EXPECT_FALSE(t.robot(1)->alive);  // 3 frames missed
  EXPECT_TRUE(t.robot(2)->alive);
  EXPECT_EQ(t.counters().went_stale, 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(t.robot(1)->x_m), 0.1f);  // last pose kept
  t.on_vision_frame(frame(5, {{1, 0.1f, 0.2f, 0.3f}}), 0.10, 0.10);
  EXPECT_TRUE(t.robot(1)->alive);
}

// Tests that frames lost in transit count as missed frames (frame numbers jump).
TEST(FleetTracker, DroppedFramesCountAsMissed) {
  FleetTracker t(robots(), 3, 10.0);
  t.on_vision_frame(frame(1, {{1, 0, 0, 0}}), 0.02, 0.02);
  t.on_vision_frame(frame(5, {{2, 0, 0, 0}}), 0.10, 0.10);
  EXPECT_FALSE(t.robot(1)->alive);
}

// Tests that a silent camera makes robots stale after the time bound.
TEST(FleetTracker, StaleAfterTimeout) {
  FleetTracker t(robots(), 3, 0.1);
  t.on_vision_frame(frame(1, {{1, 0, 0, 0}}), 0.0, 0.0);
  t.refresh(0.09);
  EXPECT_TRUE(t.robot(1)->alive);
  t.refresh(0.11);
  EXPECT_FALSE(t.robot(1)->alive);
}

// Tests that velocities are estimated from successive detections in the robot's frame.
TEST(FleetTracker, EstimatesBodyVelocity) {
  FleetTracker t(robots(), 3, 10.0);
  const double yaw = M_PI / 2;  // facing +y, driving straight
  std::uint32_t n = 1;
  for (; n <= 20; ++n) {
    const double time = n * 0.02;
    const float y = static_cast<float>(0.2 * time);  // 0.2 m/s forward
    t.on_vision_frame(frame(n, {{1, 0.0f, y, static_cast<float>(yaw)}}), time, time);
  }
  EXPECT_NEAR(t.robot(1)->linear_mps, 0.2, 1e-3);
  EXPECT_NEAR(t.robot(1)->angular_radps, 0.0, 1e-3);
  for (; n <= 40; ++n) {  // turning in place at 0.5 rad/s, across the +-pi seam
    const double time = n * 0.02;
    t.on_vision_frame(frame(n, {{1, 0.0f, 0.08f, static_cast<float>(3.0 + 0.5 * (time - 0.4))}}),
                      time, time);
  }
  EXPECT_NEAR(t.robot(1)->linear_mps, 0.0, 1e-3);
  EXPECT_NEAR(t.robot(1)->angular_radps, 0.5, 1e-3);
}

// Tests that unknown ids, duplicates and ROS 2 robots' ids in vision frames are counted and
// ignored.
TEST(FleetTracker, CountsBadDetections) {
  FleetTracker t(robots(), 3, 10.0);
  t.on_vision_frame(frame(1, {{77, 0, 0, 0}, {1, 0.5f, 0, 0}, {1, -0.5f, 0, 0}, {3, 0, 0, 0}}),
                    0.02, 0.02);
  EXPECT_EQ(t.counters().unknown_id, 1u);
  EXPECT_EQ(t.counters().duplicate_id, 1u);
  EXPECT_EQ(t.counters().wrong_transport, 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(t.robot(1)->x_m), 0.5f);
  EXPECT_FALSE(t.robot(3)->seen);
}

// Tests that ROS 2 poses update the robot and NaN poses are refused.
TEST(FleetTracker, RosPoses) {
  FleetTracker t(robots(), 3, 0.1);
  t.on_pose(3, 0.3, -0.2, 4.0, 0.1, 0.2, 1.0);
  ASSERT_TRUE(t.robot(3)->alive);
  EXPECT_NEAR(t.robot(3)->yaw_rad, 4.0 - 2 * M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(t.robot(3)->linear_mps, 0.1);
  t.on_pose(3, std::numeric_limits<double>::quiet_NaN(), 0, 0, {}, {}, 1.01);
  EXPECT_EQ(t.counters().not_finite, 1u);
  EXPECT_DOUBLE_EQ(t.robot(3)->x_m, 0.3);
  t.refresh(1.2);
  EXPECT_FALSE(t.robot(3)->alive);
}
