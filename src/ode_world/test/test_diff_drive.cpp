#include "ode_world/diff_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ode_world {
namespace {

// MiroSot model figures: r = 22.5 mm, separation 65 mm, 40 rad/s wheel limit.
DiffDrive mirosot() { return DiffDrive(0.0225, 0.065, 40.0, 1.5); }

// Tests that a straight command gives equal wheel rates of v / r.
TEST(DiffDrive, StraightGivesEqualWheelRates) {
  WheelRates w;
  EXPECT_EQ(mirosot().compute(0.45, 0.0, &w), CommandStatus::kAccepted);
  EXPECT_DOUBLE_EQ(w.left_radps, 0.45 / 0.0225);
  EXPECT_DOUBLE_EQ(w.right_radps, 0.45 / 0.0225);
}

// Tests that a pure turn gives opposite wheel rates of w * b / (2 r), right wheel forward for CCW.
TEST(DiffDrive, TurnInPlaceGivesOppositeRates) {
  WheelRates w;
  EXPECT_EQ(mirosot().compute(0.0, 2.0, &w), CommandStatus::kAccepted);
  EXPECT_NEAR(w.right_radps, 2.0 * 0.0325 / 0.0225, 1e-12);
  EXPECT_NEAR(w.left_radps, -2.0 * 0.0325 / 0.0225, 1e-12);
}

// Tests that a command beyond the wheel limit is scaled down keeping the turn radius.
TEST(DiffDrive, ClampsToWheelLimitKeepingCurvature) {
  const DiffDrive d = mirosot();
  WheelRates w;
  EXPECT_EQ(d.compute(d.max_linear_mps(), 10.0, &w), CommandStatus::kClamped);
  EXPECT_NEAR(std::max(std::abs(w.left_radps), std::abs(w.right_radps)), 40.0, 1e-9);
  const double v = 0.5 * (w.left_radps + w.right_radps) * 0.0225;
  const double omega = (w.right_radps - w.left_radps) * 0.0225 / 0.065;
  EXPECT_NEAR(v / omega, d.max_linear_mps() / 10.0, 1e-9);
}

// Tests that NaN, infinite and far out-of-range commands are rejected without output.
TEST(DiffDrive, RejectsNonFiniteAndOutOfRange) {
  const DiffDrive d = mirosot();
  WheelRates w{1.0, 2.0};
  EXPECT_EQ(d.compute(std::nan(""), 0.0, &w), CommandStatus::kNotFinite);
  EXPECT_EQ(d.compute(0.0, std::numeric_limits<double>::infinity(), &w), CommandStatus::kNotFinite);
  EXPECT_EQ(d.compute(1.6 * d.max_linear_mps(), 0.0, &w), CommandStatus::kOutOfRange);
  EXPECT_EQ(d.compute(0.0, -1.6 * d.max_angular_radps(), &w), CommandStatus::kOutOfRange);
  EXPECT_EQ(w.left_radps, 1.0);
  EXPECT_EQ(w.right_radps, 2.0);
}

// Tests that impossible geometry is refused at construction.
TEST(DiffDrive, RejectsBadGeometry) {
  EXPECT_THROW(DiffDrive(0.0, 0.065, 40.0, 1.5), std::invalid_argument);
  EXPECT_THROW(DiffDrive(0.02, std::nan(""), 40.0, 1.5), std::invalid_argument);
  EXPECT_THROW(DiffDrive(0.02, 0.065, 40.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace ode_world
