// ZoneEntries: where a sheep is sent into the zone, and that remembering the blocked ways
// changes no answer.
#include <gtest/gtest.h>

#include <random>

#include "immune_core/zone_entries.hpp"

namespace immune_core {
namespace {

Observation field_with_zone(double radius_m) {
  Observation o;
  o.arena.bounds = {-1.5, 1.5, -1.5, 1.5};
  o.arena.safety_zone.x_m = 0.2;
  o.arena.safety_zone.y_m = -0.1;
  o.arena.safety_zone.radius_m = radius_m;
  return o;
}

void add_sheep(Observation* o, double x, double y) {
  SeenAgent s;
  s.id = static_cast<std::uint32_t>(101 + o->sheep.size());
  s.position_m = Eigen::Vector2d(x, y);
  o->sheep.push_back(s);
}

// Tests that a sheep with a free way is sent to the centre, one behind a penned sheep to a
// free point of the ring, and one among penned sheep on every side to a staging point.
TEST(ZoneEntries, CentreThenRingThenStage) {
  Observation o = field_with_zone(0.3);
  const Eigen::Vector2d centre(0.2, -0.1);
  add_sheep(&o, 0.9, -0.1);  // outside, east of the zone
  ZoneEntries entries(0.08);
  entries.observe(o);
  EXPECT_TRUE(entries.penned().empty());
  EXPECT_EQ(entries.aim_point(o, o.sheep[0].position_m), centre);

  add_sheep(&o, 0.4, -0.1);  // penned, on the way to the centre
  entries.observe(o);
  ASSERT_EQ(entries.penned().size(), 1u);
  const Eigen::Vector2d ring = entries.aim_point(o, o.sheep[0].position_m);
  EXPECT_NE(ring, centre);
  EXPECT_NEAR((ring - centre).norm(), 0.6 * 0.3, 1e-12);
  EXPECT_GT(segment_distance(o.sheep[0].position_m, ring, o.sheep[1].position_m), 0.08);

  // A wall of penned sheep round the whole inner ring: no entry is free from outside, and
  // none from any staging point either.
  for (int k = 0; k < 36; ++k) {
    const double a = 2.0 * M_PI * k / 36;
    add_sheep(&o, 0.2 + 0.26 * std::cos(a), -0.1 + 0.26 * std::sin(a));
  }
  entries.observe(o);
  EXPECT_EQ(entries.aim_point(o, o.sheep[0].position_m), centre);  // nothing free: the centre
}

// Tests that a dog remembering blocked ways tick after tick answers as one that measures
// every way afresh, bit for bit, while some sheep stand, some move and some leave the zone.
TEST(ZoneEntries, RememberedWaysAnswerAsFreshOnes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> field(-1.4, 1.4), step(-0.01, 0.01), unit(0.0, 1.0);
  Observation o = field_with_zone(0.6);
  for (int i = 0; i < 14; ++i) {  // penned, round the zone's edge where they block most
    const double a = 2.0 * M_PI * unit(rng), r = 0.6 * std::sqrt(unit(rng));
    add_sheep(&o, 0.2 + r * std::cos(a), -0.1 + r * std::sin(a));
  }
  for (int i = 0; i < 30; ++i) add_sheep(&o, field(rng), field(rng));
  ZoneEntries warm(0.08);
  int asked = 0, not_centre = 0, staged = 0;
  for (int tick = 0; tick < 400; ++tick) {
    for (auto& s : o.sheep) {
      if (unit(rng) < 0.2) s.position_m += Eigen::Vector2d(step(rng), step(rng));
    }
    if (tick == 200) o.arena.safety_zone.radius_m = 0.5;  // the zone changes: all forgotten
    if (tick % 50 == 7) std::shuffle(o.sheep.begin(), o.sheep.end(), rng);  // other order
    warm.observe(o);
    ZoneEntries fresh(0.08);
    fresh.observe(o);
    ASSERT_EQ(warm.penned(), fresh.penned());
    for (const auto& s : o.sheep) {
      const Eigen::Vector2d a = warm.aim_point(o, s.position_m);
      const Eigen::Vector2d b = fresh.aim_point(o, s.position_m);
      ASSERT_EQ(a.x(), b.x()) << "tick " << tick << " sheep " << s.id;
      ASSERT_EQ(a.y(), b.y()) << "tick " << tick << " sheep " << s.id;
      ++asked;
      const Eigen::Vector2d c(o.arena.safety_zone.x_m, o.arena.safety_zone.y_m);
      not_centre += a != c;
      staged += (a - c).norm() > o.arena.safety_zone.radius_m;
    }
  }
  // Positions not asked for lately are forgotten: 44 sheep, a fifth moving each tick, need a
  // few ticks' worth of positions, not 400.
  EXPECT_LT(warm.remembered(), 44u * 8u);
  // The three kinds of answer were all given often.
  EXPECT_GT(not_centre, asked / 10);
  EXPECT_GT(staged, asked / 50);
  EXPECT_GT(asked - not_centre, asked / 10);
}

}  // namespace
}  // namespace immune_core
