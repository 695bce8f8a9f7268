#include <gtest/gtest.h>

#include "immune_core/strombom_sheep.hpp"

namespace immune_core {
namespace {

StrombomSheepParams quiet() {
  StrombomSheepParams p;
  p.e = 0.0;
  p.graze_probability = 0.0;
  return p;
}

// Tests that with a dog within r_s and no other sheep the sheep runs away from the dog.
TEST(StrombomSheep, RunsFromADogWithinRs) {
  StrombomSheep s(quiet());
  SheepObservation o;
  o.dogs = {{1, {-0.2, 0.0}}};
  const Eigen::Vector2d v = s.desired_velocity(o);
  EXPECT_NEAR(v.x(), 0.35, 1e-12);
  EXPECT_NEAR(v.y(), 0.0, 1e-12);
  o.dogs = {{1, {-0.5, 0.0}}};
  StrombomSheep t(quiet());
  EXPECT_EQ(t.desired_velocity(o), Eigen::Vector2d::Zero());
}

// Tests H' = h H + c C + rho_a R_a + rho_s R_s: attraction to the local centre of mass bends
// the flight towards the flock, and a neighbour within r_a repels.
TEST(StrombomSheep, AttractionAndRepulsionWeights) {
  StrombomSheep s(quiet());
  SheepObservation o;
  o.dogs = {{1, {-0.2, 0.0}}};
  o.sheep = {{2, {0.0, 0.3}}};
  Eigen::Vector2d v = s.desired_velocity(o);
  const Eigen::Vector2d expected = (1.0 * Eigen::Vector2d(1, 0) + 1.05 * Eigen::Vector2d(0, 1));
  EXPECT_NEAR((v.normalized() - expected.normalized()).norm(), 0.0, 1e-9);
  StrombomSheep r(quiet());
  o.sheep = {{2, {0.0, 0.05}}};  // within r_a: repulsion 2 beats attraction 1.05
  v = r.desired_velocity(o);
  EXPECT_LT(v.y(), 0.0);
}

// Tests inertia: the previous heading carries weight h into the next step.
TEST(StrombomSheep, Inertia) {
  StrombomSheep s(quiet());
  SheepObservation o;
  o.dogs = {{1, {-0.2, 0.0}}};
  s.desired_velocity(o);  // heading +x
  o.dogs = {{1, {0.0, -0.2}}};
  const Eigen::Vector2d v = s.desired_velocity(o);
  EXPECT_NEAR((v.normalized() - Eigen::Vector2d(0.5, 1.0).normalized()).norm(), 0.0, 1e-9);
}

// Tests that the noise is reproducible from the seed and differs between seeds.
TEST(StrombomSheep, NoiseIsSeeded) {
  StrombomSheepParams p;
  StrombomSheep a(p), b(p);
  p.seed = 2;
  StrombomSheep c(p);
  SheepObservation o;
  o.dogs = {{1, {-0.2, 0.0}}};
  const Eigen::Vector2d va = a.desired_velocity(o);
  EXPECT_EQ(va, b.desired_velocity(o));
  EXPECT_NE(va, c.desired_velocity(o));
}

}  // namespace
}  // namespace immune_core
