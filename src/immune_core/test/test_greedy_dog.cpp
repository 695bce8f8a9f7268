#include <gtest/gtest.h>

#include "immune_core/greedy_dog.hpp"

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

}  // namespace
}  // namespace immune_core
