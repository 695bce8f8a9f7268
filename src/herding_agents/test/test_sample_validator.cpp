#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "herding_agents/sample_validator.hpp"

using namespace herding_agents;

namespace {
herding_msgs::RobotState robot(std::uint32_t id, double x,
                               std::uint8_t role = herding_msgs::kRoleSheep) {
  herding_msgs::RobotState r{};
  r.robot_id = id;
  r.role = role;
  r.x = x;
  r.alive = true;
  return r;
}
}  // namespace

// Tests that NaN poses, unknown roles and repeated ids are dropped and counted while the rest
// of the WorldState is kept, sorted by id.
TEST(SampleValidator, WorldStateDropsBadRobots) {
  BusDiagnostics d(3600.0, [](const std::string&) {});
  SampleValidator v(&d);
  std::vector<herding_msgs::RobotState> robots = {robot(5, 0.1), robot(2, NAN), robot(3, 0.2, 7),
                                                  robot(1, 0.3, herding_msgs::kRoleDog),
                                                  robot(5, 0.9)};
  robots[1].y = 0;
  herding_msgs::WorldState w{};
  w.tick = 4;
  w.stamp = herding_msgs::to_time(0.08);
  w.session_id = 9;
  w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(robots);
  const auto s = v.world_state(w);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->robots.size(), 2u);
  EXPECT_EQ(s->robots[0].id, 1u);
  EXPECT_EQ(s->robots[0].role, Role::kDog);
  EXPECT_EQ(s->robots[1].id, 5u);
  EXPECT_DOUBLE_EQ(s->robots[1].position_m.x(), 0.1);  // the first of the repeated id
  EXPECT_EQ(s->session_id, 9u);
  EXPECT_NEAR(s->time_s, 0.08, 1e-9);
  EXPECT_EQ(d.count("world_state.nan_pose"), 1u);
  EXPECT_EQ(d.count("world_state.unknown_role"), 1u);
  EXPECT_EQ(d.count("world_state.duplicate_id"), 1u);
  EXPECT_NE(s->find(5), nullptr);
  EXPECT_EQ(s->find(2), nullptr);
}

// Tests that a malformed robots sequence drops the whole sample instead of reading past it.
TEST(SampleValidator, MalformedSequenceDropsSample) {
  BusDiagnostics d(3600.0, [](const std::string&) {});
  SampleValidator v(&d);
  herding_msgs::WorldState w{};
  w.robots._length = 3;
  w.robots._buffer = nullptr;
  EXPECT_FALSE(v.world_state(w));
  EXPECT_EQ(d.count("world_state.malformed"), 1u);
}

// Tests that, given the world's robots, a WorldState of more robots than that is refused before
// any robot of it is read (its robots here are garbage that the per-robot checks would count),
// one naming a robot the world does not have is refused whole, and a state of the world's
// robots passes (issue 28: a rogue's flood of 3000-robot states).
TEST(SampleValidator, WorldStateOfMoreOrOtherRobotsThanTheWorldHasIsRefused) {
  BusDiagnostics d(3600.0, [](const std::string&) {});
  const SampleValidator v(&d, {1, 11, 12});
  std::vector<herding_msgs::RobotState> flood(3000, robot(7, NAN));
  herding_msgs::WorldState w{};
  w.tick = 2;
  w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(flood);
  EXPECT_FALSE(v.world_state(w));
  EXPECT_EQ(d.count("world_state.oversize"), 1u);
  EXPECT_EQ(d.count("world_state.nan_pose"), 0u) << "its robots were read";
  std::vector<herding_msgs::RobotState> stranger = {robot(1, 0.1, herding_msgs::kRoleDog),
                                                    robot(13, 0.2)};
  w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(stranger);
  EXPECT_FALSE(v.world_state(w));
  EXPECT_EQ(d.count("world_state.unknown_robot"), 1u);
  std::vector<herding_msgs::RobotState> ours = {robot(1, 0.1, herding_msgs::kRoleDog),
                                                robot(12, 0.2)};
  w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(ours);
  const auto s = v.world_state(w);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->robots.size(), 2u);
  // Without the world's robots (a fleet of unknown size) any count passes.
  const SampleValidator any(&d);
  w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(stranger);
  EXPECT_TRUE(any.world_state(w));
}

// Tests that ImmuneSignals with unknown levels, differing sequence lengths, NaN affinities or
// bad motion ids are rejected, and a good one converts both ways.
TEST(SampleValidator, ImmuneSignalChecks) {
  BusDiagnostics d(3600.0, [](const std::string&) {});
  SampleValidator v(&d);
  immune_core::PeerSignal s;
  s.sender = 2;
  s.tick = 11;
  s.level = immune_core::SignalLevel::kMotion;
  s.target_sheep_id = 10;
  s.antibody_ids = {0, 4, 8};
  s.affinities = {1.0, 2.0, 3.0};
  s.concentrations = {0.5, 0.6, 0.7};
  s.chosen_antibody = 4;
  herding_msgs::ImmuneSignal m = to_message(s);
  const auto back = v.immune_signal(m);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->antibody_ids, s.antibody_ids);
  EXPECT_EQ(back->affinities, s.affinities);
  EXPECT_EQ(back->chosen_antibody, 4);
  EXPECT_EQ(back->level, immune_core::SignalLevel::kMotion);

  herding_msgs::ImmuneSignal bad = m;
  bad.level = 9;
  EXPECT_FALSE(v.immune_signal(bad));
  bad = m;
  bad.affinities._length = 2;
  EXPECT_FALSE(v.immune_signal(bad));
  s.affinities[1] = NAN;
  bad = to_message(s);
  EXPECT_FALSE(v.immune_signal(bad));
  s.affinities[1] = 2.0;
  s.antibody_ids[0] = 12;
  bad = to_message(s);
  EXPECT_FALSE(v.immune_signal(bad));
  EXPECT_EQ(d.count("immune_signal.unknown_level"), 1u);
  EXPECT_EQ(d.count("immune_signal.malformed"), 1u);
  EXPECT_EQ(d.count("immune_signal.nan"), 1u);
  EXPECT_EQ(d.count("immune_signal.bad_motion_id"), 1u);
}

// Tests that an ArenaInfo with unordered bounds or a non-positive zone radius is rejected and
// counted under its problem.
TEST(SampleValidator, ArenaInfoChecks) {
  BusDiagnostics d(3600.0, [](const std::string&) {});
  SampleValidator v(&d);
  herding_msgs::ArenaInfo a{};
  a.x_min = -1;
  a.x_max = 1;
  a.y_min = -1;
  a.y_max = 1;
  a.safety_zone = {0.5, 0.5, 0.2};
  const auto ok = v.arena_info(a);
  ASSERT_TRUE(ok);
  EXPECT_DOUBLE_EQ(ok->safety_zone.radius_m, 0.2);
  EXPECT_DOUBLE_EQ(ok->bounds.x_max_m, 1.0);
  a.x_max = -2;
  EXPECT_FALSE(v.arena_info(a));
  EXPECT_EQ(d.count("arena_info.bad_bounds"), 1u);
  a.x_max = 1;
  a.safety_zone.radius = 0;
  EXPECT_FALSE(v.arena_info(a));
  EXPECT_EQ(d.count("arena_info.bad_zone"), 1u);
}
