#include <gtest/gtest.h>

#include <cmath>

#include "immune_core/antigen.hpp"

namespace immune_core {
namespace {

Observation scene() {
  Observation o;
  o.position_m = {0.0, 0.0};
  o.dogs = {{7, {0.0, 0.5}}, {3, {-0.3, 0.0}}};
  o.sheep = {{12, {0.4, -0.3}}};
  return o;
}

// Tests that robots are encoded as world-frame azimuth and distance, sorted by id, and that
// the zone and the four border distances are part of the antigen.
TEST(Antigen, EncodesAzimuthDistanceZoneAndBorders) {
  Observation o = scene();
  o.yaw_rad = 1.0;  // the encoding does not depend on the heading
  const Antigen a = Antigen::encode(o);
  ASSERT_EQ(a.dogs.size(), 2u);
  EXPECT_EQ(a.dogs[0].id, 3u);
  EXPECT_NEAR(a.dogs[0].azimuth_rad, M_PI, 1e-12);
  EXPECT_NEAR(a.dogs[0].distance_m, 0.3, 1e-12);
  EXPECT_NEAR(a.dogs[1].azimuth_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(a.sheep[0].distance_m, 0.5, 1e-12);
  EXPECT_NEAR(a.sheep[0].azimuth_rad, std::atan2(-0.3, 0.4), 1e-12);
  EXPECT_NEAR(a.zone.distance_m, std::hypot(0.8, 0.5), 1e-12);
  EXPECT_NEAR(a.border_distance_m[0], 1.1, 1e-12);
  EXPECT_NEAR(a.border_distance_m[3], 0.9, 1e-12);
}

// Tests that quantisation maps nearby scenes to the same pattern and moved robots to another.
TEST(Antigen, QuantisationMatchesNearbyScenesOnly) {
  AntigenQuantisation q;
  Observation o = scene();
  o.position_m = {0.025, 0.025};  // offsets in cell middles
  const auto base = Antigen::encode(o).quantise(q);
  Observation near = o;
  near.sheep[0].position_m += Eigen::Vector2d(0.01, -0.01);
  EXPECT_EQ(Antigen::encode(near).quantise(q), base);
  Observation moved = o;
  moved.sheep[0].position_m += Eigen::Vector2d(0.1, 0.0);
  EXPECT_NE(Antigen::encode(moved).quantise(q), base);
  Observation other_id = o;
  other_id.sheep[0].id = 13;
  EXPECT_NE(Antigen::encode(other_id).quantise(q), base);
  Observation fewer = o;
  fewer.dogs.pop_back();
  EXPECT_NE(Antigen::encode(fewer).quantise(q), base);
}

}  // namespace
}  // namespace immune_core
