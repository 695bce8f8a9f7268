#include "herding_geometry/angle.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace herding_geometry {
namespace {

// Tests that angles wrap into (-pi, pi]: pi stays pi, -pi becomes pi, multiples of 2 pi go.
TEST(Angle, WrapsIntoHalfOpenRange) {
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 - 4 * M_PI), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(-0.5), -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
}

}  // namespace
}  // namespace herding_geometry
