// The neighbour grid against the plain every-robot perception: same detections, same order,
// with and without noise, for reaches tiny and huge against the world, and for points off it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "herding_control/neighbour_grid.hpp"
#include "herding_control/perception_model.hpp"

using namespace herding_control;

namespace {
// n robots (every tenth a dog, every fifteenth failed) in a w x h box, some at exactly the
// same place or on one x, a few further than a reach apart across a cell border.
WorldSnapshot random_world(std::mt19937* rng, int n, double w_m, double h_m) {
  WorldSnapshot world;
  world.tick = 42;
  std::uniform_real_distribution<double> x(-0.5 * w_m, 0.5 * w_m), y(-0.5 * h_m, 0.5 * h_m);
  for (int i = 0; i < n; ++i) {
    RobotSnapshot r;
    r.id = static_cast<std::uint32_t>(1 + 3 * i);
    r.role = i % 10 == 0 ? Role::kDog : Role::kSheep;
    r.alive = i % 15 != 7;
    r.position_m = {x(*rng), y(*rng)};
    if (i % 9 == 4) r.position_m = world.robots.back().position_m;
    if (i % 13 == 6) r.position_m.x() = world.robots.back().position_m.x();
    world.robots.push_back(r);
  }
  return world;
}

bool same(const std::vector<Detection>& a, const std::vector<Detection>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].role != b[i].role || a[i].alive != b[i].alive ||
        a[i].position_m != b[i].position_m)
      return false;
  }
  return true;
}
}  // namespace

// Tests that perceiving through the grid gives every observer exactly the detections (ids,
// order, positions, noise) of perceiving against every robot, over many worlds and ranges.
TEST(NeighbourGrid, PerceptionThroughTheGridIsThePlainPerception) {
  std::mt19937 rng(3);
  const PerceptionModel model(99);
  std::vector<std::size_t> scratch;
  for (int trial = 0; trial < 60; ++trial) {
    const WorldSnapshot world = random_world(&rng, 1 + trial * 7, 0.5 + 0.3 * trial, 3.0);
    PerceptionConfig c;
    const double ranges[] = {1e-7, 0.05, 0.5, 2.0, 100.0};
    c.detection_range_m = ranges[trial % 5];
    if (trial % 2 == 1) {
      c.bearing_noise_std_rad = 0.05;
      c.distance_noise_std_m = 0.01;
      c.dropout_probability = 0.1;
    }
    const NeighbourGrid grid(world, c.detection_range_m);
    for (const RobotSnapshot& r : world.robots) {
      EXPECT_TRUE(same(model.perceive(grid, r.id, c, &scratch), model.perceive(world, r.id, c)))
          << "trial " << trial << " observer " << r.id;
    }
  }
}

// Tests that the candidates round any point, on or off the robots' box, are exactly the robots
// within reach, in ascending order.
TEST(NeighbourGrid, CandidatesHoldEveryRobotInReach) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> anywhere(-6.0, 6.0);
  std::vector<std::size_t> found;
  for (int trial = 0; trial < 40; ++trial) {
    const WorldSnapshot world = random_world(&rng, 200, 4.0, 2.0);
    const double reach_m = 0.02 + 0.05 * trial;
    const NeighbourGrid grid(world, reach_m);
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector2d p(anywhere(rng), anywhere(rng) / 2.0);
      grid.candidates(p, &found);
      EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
      for (std::size_t i = 0; i < world.robots.size(); ++i) {
        const bool in_reach = (world.robots[i].position_m - p).norm() <= reach_m;
        EXPECT_EQ(std::binary_search(found.begin(), found.end(), i), in_reach)
            << "trial " << trial << " robot " << i;
      }
    }
  }
}

// Tests that a grid built for a shorter reach than the observer's range still answers as the
// plain perception does (it falls back), and that an empty world gives nothing.
TEST(NeighbourGrid, ShortGridFallsBackAndEmptyWorldIsEmpty) {
  std::mt19937 rng(8);
  const WorldSnapshot world = random_world(&rng, 100, 3.0, 3.0);
  const PerceptionModel model(1);
  PerceptionConfig c;
  c.detection_range_m = 1.5;
  const NeighbourGrid short_grid(world, 0.1);
  std::vector<std::size_t> scratch;
  EXPECT_TRUE(same(model.perceive(short_grid, world.robots[5].id, c, &scratch),
                   model.perceive(world, world.robots[5].id, c)));
  EXPECT_GT(model.perceive(world, world.robots[5].id, c).size(), 10u);
  const WorldSnapshot empty;
  const NeighbourGrid none(empty, 0.5);
  none.candidates({0.0, 0.0}, &scratch);
  EXPECT_TRUE(scratch.empty());
}

// Tests that a grid of dogs only holds exactly the dogs in reach, in ascending order, and that
// perceiving through it gives the plain perception's dogs (the paper's sheep read no others).
TEST(NeighbourGrid, DogsOnlyGridHoldsTheDogsInReach) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> anywhere(-3.0, 3.0);
  const PerceptionModel model(7);
  std::vector<std::size_t> found;
  for (int trial = 0; trial < 20; ++trial) {
    const WorldSnapshot world = random_world(&rng, 150, 4.0, 3.0);
    const double reach_m = 0.1 + 0.1 * trial;
    const NeighbourGrid grid(world, reach_m, /*dogs_only=*/true);
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d p(anywhere(rng), anywhere(rng));
      grid.candidates(p, &found);
      EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
      for (std::size_t i = 0; i < world.robots.size(); ++i) {
        const bool wanted = world.robots[i].role == Role::kDog &&
                            (world.robots[i].position_m - p).norm() <= reach_m;
        EXPECT_EQ(std::binary_search(found.begin(), found.end(), i), wanted)
            << "trial " << trial << " robot " << i;
      }
    }
    PerceptionConfig c;
    c.detection_range_m = reach_m;
    c.bearing_noise_std_rad = 0.05;
    for (const RobotSnapshot& r : world.robots) {
      std::vector<Detection> dogs;
      for (const Detection& d : model.perceive(world, r.id, c)) {
        if (d.role == Role::kDog) dogs.push_back(d);
      }
      EXPECT_TRUE(same(model.perceive(grid, r.id, c, &found), dogs)) << "observer " << r.id;
    }
  }
  const NeighbourGrid no_dogs(WorldSnapshot{}, 0.5, true);
  no_dogs.candidates({0.0, 0.0}, &found);
  EXPECT_TRUE(found.empty());
}
