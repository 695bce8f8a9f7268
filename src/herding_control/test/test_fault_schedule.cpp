#include <gtest/gtest.h>

#include "herding_control/fault_schedule.hpp"

using namespace herding_control;

// Tests that fault windows change perception and drop rate only inside [start_s, end_s), and
// only the fields they set.
TEST(FaultSchedule, WindowsApplyInsideOnly) {
  PerceptionConfig base;
  base.detection_range_m = 2.0;
  FaultWindow w;
  w.start_s = 1.0;
  w.end_s = 2.0;
  w.signal_drop_rate = 0.5;
  w.has_bearing_noise = true;
  w.perception.bearing_noise_std_rad = 0.3;
  w.perception.detection_range_m = 99.0;  // not flagged: ignored
  FaultSchedule f(base, {w}, 1);
  EXPECT_DOUBLE_EQ(f.perception_at(0.99).bearing_noise_std_rad, 0.0);
  EXPECT_DOUBLE_EQ(f.perception_at(1.0).bearing_noise_std_rad, 0.3);
  EXPECT_DOUBLE_EQ(f.perception_at(1.5).detection_range_m, 2.0);
  EXPECT_DOUBLE_EQ(f.perception_at(2.0).bearing_noise_std_rad, 0.0);
  EXPECT_DOUBLE_EQ(f.signal_drop_rate_at(1.5), 0.5);
  EXPECT_DOUBLE_EQ(f.signal_drop_rate_at(2.5), 0.0);
}

// Tests that signal drops follow the rate, are reproducible, and never happen outside windows.
TEST(FaultSchedule, DropsAreDeterministicAtTheRate) {
  FaultWindow w;
  w.start_s = 0.0;
  w.end_s = 10.0;
  w.signal_drop_rate = 0.25;
  FaultSchedule a({}, {w}, 7), b({}, {w}, 7);
  int dropped = 0;
  for (std::uint64_t t = 0; t < 4000; ++t) {
    const bool d = a.drop_signal(2, 0, t, 1.0);
    EXPECT_EQ(d, b.drop_signal(2, 0, t, 1.0));
    dropped += d ? 1 : 0;
    EXPECT_FALSE(a.drop_signal(2, 0, t, 10.0));
  }
  EXPECT_NEAR(dropped / 4000.0, 0.25, 0.03);
  w.signal_drop_rate = 1.0;
  EXPECT_TRUE(FaultSchedule({}, {w}, 1).drop_signal(3, 1, 5, 0.5));
}
