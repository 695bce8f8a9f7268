#include <gtest/gtest.h>

#include "immune_core/greedy_dog.hpp"
#include "immune_core/paper_sheep.hpp"
#include "immune_core/point_robot_harness.hpp"

namespace immune_core {
namespace {

// Tests that the greedy dog chases its nearest sheep outside the zone, ignores peers and
// broadcasts nothing.
TEST(GreedyDog, ChasesNearestSheepOutsideTheZone) {
  Observation o;
  o.position_m = {0.7, 0.1};
  o.sheep = {{1, {0.75, 0.45}} /* in the zone */, {2, {0.2, 0.0}}, {3, {-0.6, 0.0}}};
  GreedyDog dog;
  PeerSignal loud;
  loud.sender = 9;
  loud.antibody_ids = {2};
  loud.affinities = {100.0};
  loud.chosen_antibody = 2;
  const Decision d = dog.decide(o, {loud});
  EXPECT_EQ(d.target_sheep_id, 2u);
  EXPECT_TRUE(d.signals.empty());
  EXPECT_GT(d.velocity_mps.norm(), 0.0);
  EXPECT_LE(d.velocity_mps.norm(), 0.5 + 1e-12);
}

// Tests that one greedy dog pens one sheep (it shares the immune dog's driving).
TEST(GreedyDog, PensOneSheep) {
  PointRobotHarness h;
  h.add_dog(1, {-0.8, -0.6}, std::make_unique<GreedyDog>());
  h.add_sheep(10, {-0.2, 0.1}, std::make_unique<PaperSheep>());
  EXPECT_TRUE(h.run_until_all_in_zone(60.0));
}

}  // namespace
}  // namespace immune_core
