#include "robot_bridge/safety_filter.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace robot_bridge;

namespace {
SafetyConfig make_config() {
  SafetyConfig c;
  c.command_timeout_s = 0.5;
  c.reject_factor = 1.5;
  c.geofence = {-1.0, 1.0, -0.8, 0.8};
  return c;
}
std::vector<RobotConfig> make_robots() {
  RobotConfig a;
  a.id = 1;
  a.limits = {0.5, 8.0, 1000.0, 1000.0};  // effectively no acceleration limit
  RobotConfig b;
  b.id = 2;
  b.limits = {0.4, 4.0, 2.0, 20.0};
  return {a, b};
}
// A filter with both robots measured at the origin, heading +x.
SafetyFilter make_filter() {
  SafetyFilter f(make_config(), make_robots());
  f.set_pose(1, SafetyFilter::Pose{0.0, 0.0, 0.0});
  f.set_pose(2, SafetyFilter::Pose{0.0, 0.0, 0.0});
  return f;
}
const SafeCommand& out(SafetyFilter& f, std::uint32_t id, double now_s) {
  const auto& all = f.update(now_s);
  for (const auto& c : all) {
    if (c.robot_id == id) return c;
  }
  throw std::runtime_error("no robot");
}
}  // namespace

// Tests that nothing moves before the first command.
TEST(SafetyFilter, StopsBeforeFirstCommand) {
  SafetyFilter f = make_filter();
  const auto& c = out(f, 1, 0.0);
  EXPECT_EQ(c.reason, StopReason::kNoCommand);
  EXPECT_EQ(c.linear_mps, 0.0);
}

// Tests that the watchdog zeroes a robot exactly command_timeout_s after its last fresh command.
TEST(SafetyFilter, WatchdogZeroesAfterTimeout) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  ASSERT_EQ(f.submit(1, 0.3, 1.0, 0.0), CommandVerdict::kAccepted);
  EXPECT_DOUBLE_EQ(out(f, 1, 0.01).linear_mps, 0.3);
  EXPECT_DOUBLE_EQ(out(f, 1, 0.49).linear_mps, 0.3);
  const auto& stopped = out(f, 1, 0.5);
  EXPECT_EQ(stopped.reason, StopReason::kWatchdog);
  EXPECT_EQ(stopped.linear_mps, 0.0);
  EXPECT_EQ(stopped.angular_radps, 0.0);
  EXPECT_EQ(f.counters().watchdog_stops, 1u);
  // A fresh command revives it, and restarts the 0.5 s.
  f.submit(1, 0.2, 0.0, 0.6);
  EXPECT_DOUBLE_EQ(out(f, 1, 0.61).linear_mps, 0.2);
  EXPECT_DOUBLE_EQ(out(f, 1, 1.09).linear_mps, 0.2);
  EXPECT_EQ(out(f, 1, 1.1).linear_mps, 0.0);
}

// Tests that commands above the limits are clamped and far above them rejected (robot brakes).
TEST(SafetyFilter, ClampsAndRejectsOutOfRange) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  EXPECT_EQ(f.submit(1, 0.6, -9.0, 0.0), CommandVerdict::kClamped);
  const auto& c = out(f, 1, 0.01);
  EXPECT_DOUBLE_EQ(c.linear_mps, 0.5);
  EXPECT_DOUBLE_EQ(c.angular_radps, -8.0);
  EXPECT_EQ(f.submit(1, 0.76, 0.0, 0.02), CommandVerdict::kOutOfRange);
  const auto& r = out(f, 1, 0.03);
  EXPECT_EQ(r.reason, StopReason::kRejected);
  EXPECT_EQ(r.linear_mps, 0.0);
  EXPECT_EQ(f.counters().out_of_range, 1u);
  EXPECT_EQ(f.counters().clamped, 1u);
}

// Tests that NaN and infinite commands are rejected and brake the robot.
TEST(SafetyFilter, RejectsNonFinite) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  f.submit(1, 0.3, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(out(f, 1, 0.01).linear_mps, 0.3);
  EXPECT_EQ(f.submit(1, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.02),
            CommandVerdict::kNotFinite);
  EXPECT_EQ(out(f, 1, 0.03).linear_mps, 0.0);
  EXPECT_EQ(f.submit(1, 0.0, -std::numeric_limits<double>::infinity(), 0.04),
            CommandVerdict::kNotFinite);
  EXPECT_EQ(out(f, 1, 0.05).reason, StopReason::kRejected);
  EXPECT_EQ(f.counters().not_finite, 2u);
  EXPECT_EQ(f.submit(99, 0.1, 0.0, 0.05), CommandVerdict::kUnknownRobot);
}

// Tests that the acceleration limit ramps speed up (and down) at the configured rate.
TEST(SafetyFilter, LimitsAcceleration) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  f.submit(2, 0.4, 0.0, 0.0);
  EXPECT_NEAR(out(f, 2, 0.05).linear_mps, 0.1, 1e-12);  // 2 m/s^2 x 0.05 s
  EXPECT_NEAR(out(f, 2, 0.10).linear_mps, 0.2, 1e-12);
  EXPECT_NEAR(out(f, 2, 0.20).linear_mps, 0.4, 1e-12);
  f.submit(2, -0.4, 0.0, 0.2);
  EXPECT_NEAR(out(f, 2, 0.30).linear_mps, 0.2, 1e-12);
  // A long gap between updates does not allow a jump (dt capped at 0.1 s).
  f.submit(2, 0.4, 0.0, 0.3);
  EXPECT_NEAR(out(f, 2, 0.65).linear_mps, 0.4, 1e-12);
}

// Tests that a robot outside the geofence is stopped unless it heads back in.
TEST(SafetyFilter, GeofenceStopsLeavingRobot) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  f.set_pose(1, SafetyFilter::Pose{1.05, 0.0, 0.0});  // beyond x_max, facing out
  f.submit(1, 0.3, 0.5, 0.0);
  const auto& c = out(f, 1, 0.01);
  EXPECT_EQ(c.reason, StopReason::kGeofence);
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_DOUBLE_EQ(c.angular_radps, 0.5);  // may turn in place
  EXPECT_EQ(f.counters().geofence_stops, 1u);
  f.submit(1, -0.3, 0.0, 0.02);  // reversing goes back in
  EXPECT_DOUBLE_EQ(out(f, 1, 0.03).linear_mps, -0.3);
  f.set_pose(1, SafetyFilter::Pose{1.05, 0.0, 3.1});  // facing in
  f.submit(1, 0.3, 0.0, 0.04);
  EXPECT_EQ(out(f, 1, 0.05).reason, StopReason::kNone);
  f.set_pose(1, SafetyFilter::Pose{0.0, -0.9, -1.5});  // beyond y_min, facing out
  EXPECT_EQ(out(f, 1, 0.06).linear_mps, 0.0);
}

// Tests that a robot without a (fresh) measurement is stopped.
TEST(SafetyFilter, StopsWithoutMeasurement) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  f.submit(1, 0.3, 0.0, 0.0);
  f.set_pose(1, std::nullopt);
  EXPECT_EQ(out(f, 1, 0.01).reason, StopReason::kNoMeasurement);
  EXPECT_EQ(out(f, 1, 0.01).linear_mps, 0.0);
}

// Tests that the e-stop halts every robot at once, latches, and needs fresh commands after
// clearing.
TEST(SafetyFilter, EStopLatchesUntilCleared) {
  SafetyFilter f = make_filter();
  f.update(0.0);
  f.submit(1, 0.3, 0.0, 0.0);
  f.submit(2, 0.1, 0.0, 0.0);
  f.update(0.1);
  f.set_estop(true, 0.1);
  for (const auto& c : f.update(0.1)) {
    EXPECT_EQ(c.linear_mps, 0.0);
    EXPECT_EQ(c.reason, StopReason::kEStop);
  }
  // New commands while engaged do not move anything.
  f.submit(1, 0.3, 0.0, 0.2);
  EXPECT_EQ(out(f, 1, 0.21).reason, StopReason::kEStop);
  f.set_estop(true, 0.25);  // repeated: still one engagement
  EXPECT_EQ(f.counters().estops, 1u);
  // Cleared: still stopped until a command newer than the clear arrives.
  f.set_estop(false, 0.3);
  EXPECT_EQ(out(f, 1, 0.31).reason, StopReason::kNoCommand);
  EXPECT_EQ(out(f, 1, 0.31).linear_mps, 0.0);
  f.submit(1, 0.3, 0.0, 0.32);
  EXPECT_DOUBLE_EQ(out(f, 1, 0.33).linear_mps, 0.3);
  EXPECT_EQ(out(f, 2, 0.33).reason, StopReason::kNoCommand);
}
