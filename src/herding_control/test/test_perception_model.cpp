#include <gtest/gtest.h>

#include "herding_control/perception_model.hpp"

using namespace herding_control;

namespace {
WorldSnapshot scene() {
  WorldSnapshot w;
  w.tick = 7;
  auto add = [&](std::uint32_t id, Role role, double x, double y, bool alive = true) {
    RobotSnapshot r;
    r.id = id;
    r.role = role;
    r.position_m = {x, y};
    r.alive = alive;
    w.robots.push_back(r);
  };
  add(1, Role::kDog, 0.0, 0.0);
  add(2, Role::kDog, 0.2, 0.0);
  add(10, Role::kSheep, 0.3, 0.4);   // 0.5 m away
  add(11, Role::kSheep, 1.2, 0.0);   // 1.2 m away
  add(12, Role::kSheep, 0.0, -0.9);  // 0.9 m away
  return w;
}
std::vector<std::uint32_t> ids(const std::vector<Detection>& d) {
  std::vector<std::uint32_t> out;
  for (const auto& x : d) out.push_back(x.id);
  return out;
}
}  // namespace

// Tests that the perception model hides sheep beyond the detection range and never returns
// the observer itself.
TEST(PerceptionModel, HidesOutOfRangeSheep) {
  PerceptionModel model(1);
  PerceptionConfig c;
  c.detection_range_m = 1.0;
  EXPECT_EQ(ids(model.perceive(scene(), 1, c)), (std::vector<std::uint32_t>{2, 10, 12}));
  c.detection_range_m = 0.6;
  EXPECT_EQ(ids(model.perceive(scene(), 1, c)), (std::vector<std::uint32_t>{2, 10}));
  c.detection_range_m = 10.0;
  EXPECT_EQ(ids(model.perceive(scene(), 1, c)), (std::vector<std::uint32_t>{2, 10, 11, 12}));
  EXPECT_TRUE(model.perceive(scene(), 99, c).empty());  // observer not in the world
}

// Tests that without noise positions are exact and with noise they move by about the
// configured spread, reproducibly for one seed and tick and differently for another seed.
TEST(PerceptionModel, NoiseIsSeededAndSized) {
  PerceptionConfig c;
  EXPECT_EQ(PerceptionModel(1).perceive(scene(), 1, c)[1].position_m, Eigen::Vector2d(0.3, 0.4));
  c.distance_noise_std_m = 0.05;
  c.bearing_noise_std_rad = 0.05;
  const auto a = PerceptionModel(5).perceive(scene(), 1, c);
  const auto b = PerceptionModel(5).perceive(scene(), 1, c);
  const auto other = PerceptionModel(6).perceive(scene(), 1, c);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[1].position_m, b[1].position_m);
  EXPECT_NE(a[1].position_m, other[1].position_m);
  // Spread over many ticks: the distance error's standard deviation is near 0.05 m.
  double sum = 0, sum2 = 0;
  const int n = 2000;
  WorldSnapshot w = scene();
  for (int t = 0; t < n; ++t) {
    w.tick = t;
    const double d = PerceptionModel(5).perceive(w, 1, c)[1].position_m.norm() - 0.5;
    sum += d;
    sum2 += d * d;
  }
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(std, 0.05, 0.01);
}

// Tests that dropout misses about the configured share of detections.
TEST(PerceptionModel, DropoutMissesDetections) {
  PerceptionConfig c;
  c.dropout_probability = 0.3;
  WorldSnapshot w = scene();
  int seen = 0;
  const int n = 1000;
  for (int t = 0; t < n; ++t) {
    w.tick = t;
    seen += static_cast<int>(PerceptionModel(3).perceive(w, 1, c).size());
  }
  EXPECT_NEAR(seen / (4.0 * n), 0.7, 0.05);
  c.dropout_probability = 1.0;
  EXPECT_TRUE(PerceptionModel(3).perceive(w, 1, c).empty());
}
