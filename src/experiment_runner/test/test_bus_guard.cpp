#include "bus_guard.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace er = experiment_runner;
namespace hm = herding_msgs;

namespace {
constexpr std::uint32_t kSession = 4242;
// A WorldState of `session` whose robots borrow `robots`.
hm::WorldState state(std::uint32_t session, std::vector<hm::RobotState>& robots) {
  hm::WorldState w{};
  w.tick = 3;
  w.session_id = session;
  w.robots = herding_dds::borrow_sequence<hm::RobotStateSeq>(robots);
  return w;
}
er::BusGuard guard_with(std::map<dds_instance_handle_t, std::string> participants = {}) {
  return er::BusGuard(
      kSession, {1, 2}, {1, 2, 11}, [participants](const std::string&, dds_instance_handle_t w) {
        const auto it = participants.find(w);
        return it == participants.end() ? std::nullopt : std::optional<std::string>(it->second);
      });
}
}  // namespace

// Tests that only the episode's session is accepted, and in it only the first writer: a
// rogue that copies the session id from the bus is still refused.
TEST(BusGuard, AcceptsWorldStateOnlyFromTheSessionsFirstWriter) {
  auto g = guard_with();
  std::vector<hm::RobotState> robots = {{1, hm::kRoleDog, 0.1, 0.2, 0.0, 0.0, 0.0, true}};
  EXPECT_FALSE(g.accept_world_state(state(kSession + 1, robots), 10));
  EXPECT_TRUE(g.accept_world_state(state(kSession, robots), 11));
  EXPECT_FALSE(g.accept_world_state(state(kSession, robots), 12));
  EXPECT_TRUE(g.accept_world_state(state(kSession, robots), 11));
  EXPECT_EQ(g.rejected().at("world_state.foreign_session"), 1u);
  EXPECT_EQ(g.rejected().at("world_state.foreign_writer"), 1u);
}

// Tests that a world state with any non-finite pose or velocity is refused whole.
TEST(BusGuard, RefusesNonFiniteWorldStates) {
  auto g = guard_with();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<hm::RobotState> robots = {{1, hm::kRoleDog, 0.1, 0.2, 0.0, 0.0, 0.0, true},
                                        {11, hm::kRoleSheep, nan, 0.2, 0.0, 0.0, 0.0, true}};
  EXPECT_FALSE(g.accept_world_state(state(kSession, robots), 11));
  robots[1].x = 0.0;
  robots[1].angular_velocity = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(g.accept_world_state(state(kSession, robots), 11));
  EXPECT_EQ(g.rejected().at("world_state.non_finite"), 2u);
}

// Tests that signals count only from the scenario's dogs, each from the first writer heard.
TEST(BusGuard, AcceptsSignalsOnlyFromKnownDogsFirstWriters) {
  auto g = guard_with();
  hm::ImmuneSignal s{};
  s.sender = 99;
  EXPECT_FALSE(g.accept_signal(s, 20));
  s.sender = 2;
  EXPECT_TRUE(g.accept_signal(s, 21));
  EXPECT_FALSE(g.accept_signal(s, 22));  // "dog 2" from another writer
  s.sender = 1;
  EXPECT_TRUE(g.accept_signal(s, 23));
  EXPECT_EQ(g.rejected().at("immune_signal.unknown_sender"), 1u);
  EXPECT_EQ(g.rejected().at("immune_signal.foreign_writer"), 1u);
}

// Tests that episode events count only from the participant of the world's state writer.
TEST(BusGuard, AcceptsEventsOnlyFromTheWorldsParticipant) {
  auto g = guard_with({{11, "world"}, {30, "world"}, {31, "rogue"}});
  hm::EpisodeEvent e{};
  e.kind = hm::event::kControllerLost;
  EXPECT_FALSE(g.accept_event(e, 30));  // no world known yet
  std::vector<hm::RobotState> robots;
  ASSERT_TRUE(g.accept_world_state(state(kSession, robots), 11));
  EXPECT_TRUE(g.accept_event(e, 30));
  EXPECT_FALSE(g.accept_event(e, 31));
  EXPECT_EQ(g.rejected().at("episode_event.foreign_writer"), 2u);
}

// Tests that a state of the world's own writer with more robots than the scenario has, or with
// a robot it does not have, is refused and counted, before any of its robots is judged (a
// flood of 3000-robot states, issue 28).
TEST(BusGuard, RefusesStatesOfMoreOrOtherRobotsThanTheScenarioHas) {
  auto g = guard_with();
  std::vector<hm::RobotState> ok = {{1, hm::kRoleDog, 0.1, 0.2, 0.0, 0.0, 0.0, true}};
  ASSERT_TRUE(g.accept_world_state(state(kSession, ok), 11));
  std::vector<hm::RobotState> flood(3000, {11, hm::kRoleSheep, 0.0, 0.0, 0.0, 0.0, 0.0, true});
  EXPECT_FALSE(g.accept_world_state(state(kSession, flood), 11));
  std::vector<hm::RobotState> stranger = {{77, hm::kRoleSheep, 0.0, 0.0, 0.0, 0.0, 0.0, true}};
  EXPECT_FALSE(g.accept_world_state(state(kSession, stranger), 11));
  EXPECT_EQ(g.rejected().at("world_state.oversize"), 1u);
  EXPECT_EQ(g.rejected().at("world_state.unknown_robot"), 1u);
}
