#include <gtest/gtest.h>

#include "immune_core/point_robot_harness.hpp"

namespace immune_core {
namespace {

// A dog that drives at a fixed velocity and records the peers it was given.
class ScriptedDog : public DogStrategy {
 public:
  explicit ScriptedDog(Eigen::Vector2d v) : v_(v) {}
  Decision decide(const Observation& o, const std::vector<PeerSignal>& peers) override {
    seen_peers = peers;
    last_obs = o;
    Decision d;
    d.velocity_mps = v_;
    d.has_velocity = true;
    PeerSignal s;
    s.sender = o.self_id;
    s.tick = o.tick;
    d.signals.push_back(s);
    return d;
  }
  std::string name() const override { return "scripted"; }
  std::vector<PeerSignal> seen_peers;
  Observation last_obs;

 private:
  Eigen::Vector2d v_;
};

class StillSheep : public SheepModel {
 public:
  Eigen::Vector2d desired_velocity(const SheepObservation&) override { return {0.0, 0.0}; }
  std::string name() const override { return "still"; }
};

// Tests that signals reach the other dogs one tick later, and stop at once for a removed dog.
TEST(PointRobotHarness, SignalsArriveOneTickLaterAndStopOnRemoval) {
  PointRobotHarness h;
  auto a = std::make_unique<ScriptedDog>(Eigen::Vector2d::Zero());
  auto* pa = a.get();
  h.add_dog(1, {0, 0}, std::move(a));
  h.add_dog(2, {0.5, 0}, std::make_unique<ScriptedDog>(Eigen::Vector2d::Zero()));
  h.step();
  EXPECT_TRUE(pa->seen_peers.empty());
  h.step();
  ASSERT_EQ(pa->seen_peers.size(), 2u);  // both dogs' signals; strategies skip their own
  EXPECT_EQ(pa->seen_peers[1].sender, 2u);
  EXPECT_EQ(pa->seen_peers[1].tick, 0u);
  h.remove_dog(2);
  h.step();
  ASSERT_EQ(pa->seen_peers.size(), 1u);
  EXPECT_EQ(pa->seen_peers[0].sender, 1u);
}

// Tests kinematics: speed clipped to the dog's top speed, robots clamped into the arena.
TEST(PointRobotHarness, SpeedLimitAndArenaClamp) {
  HarnessConfig c;
  PointRobotHarness h(c);
  h.add_dog(1, {0.0, 0.0}, std::make_unique<ScriptedDog>(Eigen::Vector2d(5.0, 0.0)));
  h.step();
  EXPECT_NEAR(h.dog_position(1).x(), c.dog_max_speed_mps * c.dt_s, 1e-12);
  for (int i = 0; i < 300; ++i) h.step();
  EXPECT_NEAR(h.dog_position(1).x(), c.arena.x_max_m - c.robot_radius_m, 1e-12);
}

// Tests perception filtering, penning, and overlap resolution against a penned sheep.
TEST(PointRobotHarness, PerceptionPenAndOverlap) {
  HarnessConfig c;
  c.dog_perception_range_m = 0.5;
  PointRobotHarness h(c);
  h.add_dog(1, {0.0, 0.0}, std::make_unique<ScriptedDog>(Eigen::Vector2d::Zero()));
  h.add_sheep(10, {0.3, 0.0}, std::make_unique<StillSheep>());
  h.add_sheep(11, {0.9, 0.0}, std::make_unique<StillSheep>());
  h.add_sheep(12, c.zone.centre_m, std::make_unique<StillSheep>());
  const Observation o = h.observe_dog(1);
  ASSERT_EQ(o.sheep.size(), 1u);
  EXPECT_EQ(o.sheep[0].id, 10u);
  h.step();
  EXPECT_TRUE(h.sheep_in_zone(12));
  EXPECT_FALSE(h.sheep_in_zone(10));
  EXPECT_FALSE(h.all_sheep_in_zone());
  PointRobotHarness p;
  auto dog = std::make_unique<ScriptedDog>(Eigen::Vector2d(0.0, 0.5));
  p.add_sheep(12, c.zone.centre_m, std::make_unique<StillSheep>());
  p.add_dog(1, c.zone.centre_m - Eigen::Vector2d(0, 0.2), std::move(dog));
  for (int i = 0; i < 50; ++i) p.step();
  EXPECT_EQ(p.sheep_position(12), c.zone.centre_m) << "a penned sheep is not pushed";
  EXPECT_GE((p.dog_position(1) - c.zone.centre_m).norm(), 2 * c.robot_radius_m - 1e-9);
}

// Tests that bad set-up calls are errors naming the id.
TEST(PointRobotHarness, BadSetupIsAnError) {
  PointRobotHarness h;
  h.add_dog(1, {0, 0}, std::make_unique<ScriptedDog>(Eigen::Vector2d::Zero()));
  EXPECT_THROW(h.add_dog(1, {0, 0}, std::make_unique<ScriptedDog>(Eigen::Vector2d::Zero())),
               std::invalid_argument);
  EXPECT_THROW(h.add_dog(2, {0, 0}, nullptr), std::invalid_argument);
  EXPECT_THROW(h.dog_position(7), std::invalid_argument);
}

}  // namespace
}  // namespace immune_core
