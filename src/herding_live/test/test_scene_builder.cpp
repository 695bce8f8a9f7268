#include "herding_live/scene_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace herding_live {
namespace {

namespace hm = herding_msgs;
using nlohmann::json;

struct Bus {
  hm::RobotState robots[2]{};
  hm::WorldState world{};
  hm::Wall walls[4]{};
  hm::ArenaInfo arena{};
  std::int32_t ids[3] = {4, 5, 6};
  double concentrations[3] = {0.2, 0.7, 0.1};
  hm::ImmuneSignal signal{};

  Bus() {
    robots[0] = {1, hm::kRoleDog, 0.5, -0.25, 1.0, 0.3, 0.0, true};
    robots[1] = {2, hm::kRoleSheep, 0.1, 0.1, -2.0, 0.0, 0.0, true};
    world.tick = 42;
    world.stamp.sec = 1;
    world.stamp.nanosec = 680'000'000;
    world.robots._length = 2;
    world.robots._buffer = robots;
    const double c[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    for (int i = 0; i < 4; ++i) walls[i] = {c[i][0], c[i][1], c[i + 1][0], c[i + 1][1], 0.02, 0.1};
    arena.x_min = arena.y_min = -1;
    arena.x_max = arena.y_max = 1;
    arena.walls._length = 4;
    arena.walls._buffer = walls;
    arena.safety_zone = {0.0, 0.0, 0.2};
    signal.sender = 1;
    signal.level = hm::kLevelAllocation;
    signal.tick = 41;
    signal.target_sheep_id = 2;
    signal.antibody_ids._length = signal.concentrations._length = 3;
    signal.antibody_ids._buffer = ids;
    signal.concentrations._buffer = concentrations;
    signal.chosen_antibody = 5;
  }
};

const json* entity(const json& update, const std::string& id) {
  for (const json& e : update["entities"])
    if (e["id"] == id) return &e;
  return nullptr;
}

// Tests that each robot is an entity at its pose, stamped with the state's sim time, with its
// role and the tick in its metadata, and that every update first deletes the previous one.
TEST(SceneBuilder, RobotsAtTheirPosesInSimTime) {
  Bus bus;
  SceneBuilder b;
  const json scene = b.scene(bus.world);
  ASSERT_EQ(scene["deletions"].size(), 1u);
  EXPECT_EQ(scene["deletions"][0]["type"], 1);
  const json* dog = entity(scene, "robot/1");
  const json* sheep = entity(scene, "robot/2");
  ASSERT_TRUE(dog && sheep) << scene.dump(1);
  EXPECT_EQ((*dog)["timestamp"], (json{{"sec", 1}, {"nsec", 680'000'000}}));
  EXPECT_EQ((*dog)["frame_id"], "world");
  EXPECT_DOUBLE_EQ((*dog)["cubes"][0]["pose"]["position"]["x"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ((*sheep)["spheres"][0]["pose"]["position"]["y"].get<double>(), 0.1);
  const json& q = (*dog)["arrows"][0]["pose"]["orientation"];
  EXPECT_NEAR(2 * std::atan2(q["z"].get<double>(), q["w"].get<double>()), 1.0, 1e-12);
  EXPECT_EQ((*dog)["metadata"][1]["value"], "dog");
  EXPECT_EQ((*sheep)["metadata"][1]["value"], "sheep");
  EXPECT_EQ((*sheep)["metadata"][2]["value"], "42");
  // The dog moves: a second (motion) arrow; no signal yet: no target line.
  EXPECT_EQ((*dog)["arrows"].size(), 2u);
  EXPECT_TRUE((*dog)["lines"].empty());
}

// Tests that the arena's walls and zone are drawn once ArenaInfo came, and that a dog's
// allocation signal gives its target line, label with concentrations, and status numbers.
TEST(SceneBuilder, ArenaTargetLabelAndStatus) {
  Bus bus;
  SceneBuilder b;
  b.set_arena(bus.arena);
  b.note_signal(bus.signal);
  const json scene = b.scene(bus.world);
  const json* arena = entity(scene, "arena");
  ASSERT_NE(arena, nullptr);
  EXPECT_EQ((*arena)["lines"][0]["points"].size(), 8u);  // 4 walls, 2 points each
  EXPECT_EQ((*arena)["lines"][1]["type"], 1);            // the zone, a loop
  const json* dog = entity(scene, "robot/1");
  ASSERT_EQ((*dog)["lines"].size(), 1u);
  EXPECT_DOUBLE_EQ((*dog)["lines"][0]["points"][1]["x"].get<double>(), 0.1);
  const std::string label = (*dog)["texts"][0]["text"];
  EXPECT_NE(label.find("dog 1 -> sheep 2"), std::string::npos) << label;
  EXPECT_NE(label.find("5:0.70 4:0.20 6:0.10"), std::string::npos) << label;
  const json status = b.status(bus.world);
  EXPECT_EQ(status["sheep_in_zone"], 1);  // (0.1, 0.1) is within 0.2 of the centre
  EXPECT_EQ(status["sheep_total"], 1);
  EXPECT_EQ(status["dogs"][0]["target_sheep_id"], 2);
  EXPECT_EQ(status["dogs"][0]["chosen_motion"], -1);
  EXPECT_EQ(json::parse(SceneBuilder::scene_schema())["title"], "foxglove.SceneUpdate");
}

}  // namespace
}  // namespace herding_live
