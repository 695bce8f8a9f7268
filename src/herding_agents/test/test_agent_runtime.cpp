// AgentRuntime in-process over real DDS: the test plays the world and a peer dog.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <thread>

#include "herding_agents/agent_runtime.hpp"
#include "herding_agents/sample_validator.hpp"
#include "herding_control/dog_brain.hpp"
#include "herding_testing/poll_until.hpp"
#include "immune_core/registry.hpp"

using namespace herding_agents;
using herding_control::DogBrain;

namespace {
struct Bus {
  herding_dds::Participant p;
  herding_dds::Writer<herding_msgs::WorldState> world{p, herding_msgs::topics::kWorldState,
                                                      herding_dds::QosProfile::kState};
  herding_dds::Writer<herding_msgs::ArenaInfo> arena{p, herding_msgs::topics::kArenaInfo,
                                                     herding_dds::QosProfile::kLatched};
  herding_dds::Reader<herding_msgs::VelocityCommand> commands{
      p, herding_msgs::topics::kVelocityCommand, herding_dds::QosProfile::kCommands,
      herding_dds::QosOptions{-1.0, -1.0, 64}};
  std::vector<herding_msgs::RobotState> robots;
  explicit Bus(bool with_arena = true) {
    if (with_arena) write_arena();
    herding_msgs::RobotState dog{};
    dog.robot_id = 1;
    dog.role = herding_msgs::kRoleDog;
    dog.x = -0.5;
    dog.alive = true;
    herding_msgs::RobotState sheep{};
    sheep.robot_id = 10;
    sheep.role = herding_msgs::kRoleSheep;
    sheep.alive = true;
    robots = {dog, sheep};
  }
  void write_arena() {
    herding_msgs::ArenaInfo a{};
    a.x_min = -1.1;
    a.x_max = 1.1;
    a.y_min = -0.9;
    a.y_max = 0.9;
    a.safety_zone = {0.8, 0.5, 0.25};
    arena.write(a);
  }
  void publish(std::uint64_t tick, std::uint32_t session = 1) {
    herding_msgs::WorldState w{};
    w.tick = tick;
    w.stamp = herding_msgs::to_time(0.02 * static_cast<double>(tick));
    w.session_id = session;
    w.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(robots);
    world.write(w);
  }
  std::vector<std::uint64_t> command_ticks() {
    std::vector<std::uint64_t> ticks;
    commands.take_valid([&](const herding_msgs::VelocityCommand& c) {
      EXPECT_TRUE(std::isfinite(c.linear));
      ticks.push_back(c.tick);
    });
    return ticks;
  }
};

struct Fixture {
  Bus bus;
  herding_dds::Participant agent_participant;  // its own, as the agent process would have
  BusDiagnostics diag{3600.0, [](const std::string&) {}};
  AgentConfig config;
  std::unique_ptr<AgentRuntime> runtime;
  explicit Fixture(bool with_arena = true, std::uint32_t session = 0,
                   std::vector<std::uint32_t> world_robots = {})
      : bus(with_arena) {
    config.comm.peer_wait_timeout_s = 0.05;
    config.comm.session_id = session;
    config.comm.world_robots = std::move(world_robots);
    runtime = std::make_unique<AgentRuntime>(
        agent_participant, config,
        std::make_unique<DogBrain>(1, immune_core::make_dog_strategy("immune"), config), &diag);
    EXPECT_TRUE(bus.world.wait_for_readers(1, 10.0));
    EXPECT_TRUE(bus.commands.wait_for_writers(1, 10.0));
  }
  void spin(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) runtime->spin_once(0.01);
  }
};
}  // namespace

// Tests that every tick is answered exactly once with its tick stamp, a republished tick is
// re-sent from cache (not re-decided), an older tick is dropped as out of order, and the time
// spent deciding is accounted (the lockstep benchmark subtracts it).
TEST(AgentRuntime, AnswersEachTickOnceAndDropsOutOfOrder) {
  Fixture f;
  f.spin(0.3);  // ArenaInfo (latched) arrives
  f.bus.publish(0);
  f.spin(0.1);
  f.bus.publish(1);
  f.spin(0.1);
  f.bus.publish(1);  // republished: re-sent
  f.spin(0.1);
  f.bus.publish(0);  // older than answered: dropped
  f.spin(0.1);
  const auto ticks = f.bus.command_ticks();
  EXPECT_EQ(f.runtime->stats().ticks_answered, 2u);
  EXPECT_EQ(f.runtime->stats().resends, 1u);
  EXPECT_GT(f.runtime->stats().decide_s, 0.0);
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{0, 1, 1}));
  EXPECT_EQ(f.diag.count("world_state.out_of_order"), 1u);
}

// Tests that an agent told its world's robots (comm.world_robots) does not answer a WorldState
// of more robots (a flood of 3000) or of a robot that world does not have, counting each, and
// answers the world's own state of the same tick.
TEST(AgentRuntime, RefusesStatesOfMoreOrOtherRobotsThanItsWorldHas) {
  Fixture f(true, 0, {1, 10});
  f.spin(0.3);  // ArenaInfo (latched) arrives
  const auto ours = f.bus.robots;
  f.bus.robots.assign(3000, ours[1]);
  f.bus.publish(0);
  f.bus.robots = ours;
  f.bus.robots[1].robot_id = 11;
  f.bus.publish(0);
  ASSERT_TRUE(herding_testing::poll_until(
      [&] {
        f.spin(0.01);
        return f.diag.count("world_state.unknown_robot") > 0;
      },
      10.0));
  EXPECT_EQ(f.diag.count("world_state.oversize"), 1u);
  EXPECT_TRUE(f.bus.command_ticks().empty());
  f.bus.robots = ours;
  f.bus.publish(0);
  ASSERT_TRUE(herding_testing::poll_until(
      [&] {
        f.spin(0.01);
        return f.runtime->stats().ticks_answered == 1;
      },
      10.0));
  EXPECT_EQ(f.bus.command_ticks(), (std::vector<std::uint64_t>{0}));
}

// Tests that a WorldState seen before any ArenaInfo is not answered at all (no placeholder
// command stamped with its tick, which a lockstep world would step on), and that the waiting
// tick is decided and answered as soon as the arena arrives, without a republish.
TEST(AgentRuntime, NoAnswerBeforeArenaInfo) {
  Fixture f(false);
  f.bus.publish(0);
  f.spin(0.2);
  f.bus.publish(0);  // the world republishes while it waits
  f.spin(0.2);
  EXPECT_TRUE(f.bus.command_ticks().empty());
  EXPECT_EQ(f.runtime->stats().ticks_answered, 0u);
  // The start-up wait for the latched ArenaInfo is normal: nothing is warned or counted.
  EXPECT_EQ(f.diag.count("arena_info.missing"), 0u);
  f.bus.write_arena();
  f.spin(0.3);
  EXPECT_EQ(f.bus.command_ticks(), (std::vector<std::uint64_t>{0}));
  EXPECT_EQ(f.runtime->stats().ticks_answered, 1u);
  EXPECT_EQ(f.diag.count("arena_info.missing"), 0u);
}

// Tests that a tick still waiting for an ArenaInfo 1 s after it arrived is warned about and
// counted as arena_info.missing once (not per republish), where a shorter wait is not.
TEST(AgentRuntime, WarnsOnlyWhenTheArenaInfoIsLate) {
  Fixture f(false);
  f.bus.publish(0);
  f.spin(0.5);
  EXPECT_EQ(f.diag.count("arena_info.missing"), 0u);
  f.bus.publish(0);  // the world republishes while it waits
  f.spin(0.8);
  f.bus.publish(0);
  f.spin(0.2);
  EXPECT_EQ(f.diag.count("arena_info.missing"), 1u);
  EXPECT_TRUE(f.bus.command_ticks().empty());
}

// Tests that with comm.exit_with_world run() returns once the world's WorldState writer has
// left the bus (a hand-started agent exits when the world ends), and without it keeps running.
TEST(AgentRuntime, ExitsWithTheWorldOnlyWhenAsked) {
  for (const bool exit_with_world : {true, false}) {
    herding_dds::Participant world_participant;
    auto world = std::make_unique<herding_dds::Writer<herding_msgs::WorldState>>(
        world_participant, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState);
    herding_dds::Participant agent_participant;
    BusDiagnostics diag{3600.0, [](const std::string&) {}};
    AgentConfig config;
    config.comm.exit_with_world = exit_with_world;
    AgentRuntime runtime(
        agent_participant, config,
        std::make_unique<DogBrain>(1, immune_core::make_dog_strategy("immune"), config), &diag);
    ASSERT_TRUE(world->wait_for_readers(1, 10.0));
    std::promise<void> returned;
    std::thread runner([&] {
      runtime.run();
      returned.set_value();
    });
    std::future<void> done = returned.get_future();
    // Not while the world is there.
    EXPECT_EQ(done.wait_for(std::chrono::milliseconds(300)), std::future_status::timeout);
    world.reset();  // the world ends: its writer leaves the bus
    if (exit_with_world) {
      EXPECT_EQ(done.wait_for(std::chrono::seconds(10)), std::future_status::ready);
    } else {
      EXPECT_EQ(done.wait_for(std::chrono::milliseconds(500)), std::future_status::timeout);
      runtime.stop();
    }
    runner.join();
  }
}

// Tests that NaN poses, malformed and nonsense ImmuneSignals from the bus are dropped and
// counted and the agent keeps answering.
TEST(AgentRuntime, SurvivesBadBusInput) {
  Fixture f;
  herding_dds::Writer<herding_msgs::ImmuneSignal> peer(f.bus.p, herding_msgs::topics::kImmuneSignal,
                                                       herding_dds::QosProfile::kSignals,
                                                       herding_dds::QosOptions{0.5, -1.0, 16});
  ASSERT_TRUE(peer.wait_for_readers(1, 10.0));
  f.spin(0.3);
  f.bus.robots[1].x = NAN;  // the sheep's pose
  f.bus.publish(0);
  f.spin(0.1);
  std::vector<std::int32_t> ids = {10, 11};
  std::vector<double> g = {1.0};
  herding_msgs::ImmuneSignal bad{};
  bad.sender = 2;
  bad.level = 0;
  bad.antibody_ids = herding_dds::borrow_sequence<herding_msgs::Int32Seq>(ids);
  bad.affinities = herding_dds::borrow_sequence<herding_msgs::DoubleSeq>(g);
  peer.write(bad);
  bad.level = 42;
  peer.write(bad);
  f.spin(0.1);
  f.bus.robots[1].x = 0.0;
  f.bus.publish(1);
  f.spin(0.2);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 2u);
  EXPECT_EQ(f.diag.count("world_state.nan_pose"), 1u);
  EXPECT_EQ(f.diag.count("immune_signal.malformed"), 1u);
  EXPECT_EQ(f.diag.count("immune_signal.unknown_level"), 1u);
  EXPECT_FALSE(f.runtime->peers().is_live(2));  // never a valid signal: never a peer
}

// Tests the lockstep peer wait: with a live peer, tick k waits for its tick k-1 signal (and is
// answered as soon as it arrives); a peer whose writer is deleted is dropped at once and never
// waited for again; a new session id resets and is answered at once.
TEST(AgentRuntime, WaitsForLivePeerAndDropsGonePeer) {
  Fixture f;
  f.config.comm.peer_wait_timeout_s = 0.05;
  // The peer is a dog of the world: a sender that is none is no peer to wait for.
  herding_msgs::RobotState peer_dog = f.bus.robots.front();
  peer_dog.robot_id = 2;
  f.bus.robots.push_back(peer_dog);
  auto peer = std::make_unique<herding_dds::Writer<herding_msgs::ImmuneSignal>>(
      f.bus.p, herding_msgs::topics::kImmuneSignal, herding_dds::QosProfile::kSignals,
      herding_dds::QosOptions{0.5, -1.0, 16});
  ASSERT_TRUE(peer->wait_for_readers(1, 10.0));
  auto send = [&](std::uint64_t tick) {
    immune_core::PeerSignal s;
    s.sender = 2;
    s.tick = tick;
    herding_msgs::ImmuneSignal m = to_message(s);
    peer->write(m);
  };
  f.spin(0.3);
  f.bus.publish(0);
  send(0);
  f.spin(0.1);
  EXPECT_TRUE(f.runtime->peers().is_live(2));
  f.bus.publish(1);
  f.spin(0.1);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 2u);
  EXPECT_EQ(f.runtime->stats().peer_wait_timeouts, 0u);  // tick 0 signal was there
  f.bus.publish(2);  // peer never sends tick 1: decided after the timeout
  f.spin(0.2);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 3u);
  EXPECT_EQ(f.runtime->stats().peer_wait_timeouts, 1u);
  peer.reset();  // writer deleted: instance not alive
  f.spin(0.2);
  EXPECT_FALSE(f.runtime->peers().is_live(2));
  EXPECT_EQ(f.runtime->stats().peers_left, 1u);
  f.bus.publish(3);
  f.spin(0.02);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 4u);  // no wait on a gone peer
  EXPECT_EQ(f.runtime->stats().peer_wait_timeouts, 1u);
  f.bus.publish(0, 2);  // world restart
  f.spin(0.1);
  EXPECT_EQ(f.runtime->stats().sessions, 2u);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 5u);
}

// Tests that ids the world does not know are reported: a signal from a sender that is no dog
// of the WorldState is kept from the strategy and counted, and a WorldState without the
// agent's own robot is counted (the robot is told to stop) while the agent keeps answering.
TEST(AgentRuntime, CountsUnknownSendersAndAbsentOwnRobot) {
  Fixture f;
  herding_dds::Writer<herding_msgs::ImmuneSignal> stray(
      f.bus.p, herding_msgs::topics::kImmuneSignal, herding_dds::QosProfile::kSignals,
      herding_dds::QosOptions{0.5, -1.0, 16});
  ASSERT_TRUE(stray.wait_for_readers(1, 10.0));
  auto send = [&](std::uint64_t tick) {
    immune_core::PeerSignal s;
    s.sender = 7;  // no robot 7 in the world
    s.tick = tick;
    herding_msgs::ImmuneSignal m = to_message(s);
    stray.write(m);
  };
  f.spin(0.3);
  f.bus.publish(0);
  send(0);
  f.spin(0.1);
  f.bus.publish(1);
  f.spin(0.1);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 2u);
  EXPECT_GE(f.diag.count("immune_signal.unknown_sender"), 1u);
  EXPECT_EQ(f.diag.count("world_state.own_robot_absent"), 0u);
  f.bus.robots.erase(f.bus.robots.begin());  // dog 1, this agent's robot
  send(1);
  f.spin(0.05);
  f.bus.publish(2);
  f.spin(0.1);
  EXPECT_EQ(f.runtime->stats().ticks_answered, 3u);
  EXPECT_EQ(f.diag.count("world_state.own_robot_absent"), 1u);
  EXPECT_EQ(f.bus.command_ticks(), (std::vector<std::uint64_t>{0, 1, 2}));
}

// Tests that an agent given a session (--session, handed out by experiment_runner) answers
// only WorldStates of that session, and of it only the first writer's: another episode's
// world on the domain, or a rogue copying the session id from the bus, is dropped and counted.
TEST(AgentRuntime, FollowsOnlyTheFirstWriterOfItsSession) {
  Fixture f(true, 77);
  f.spin(0.3);
  f.bus.publish(0, 5);  // another session
  f.spin(0.1);
  EXPECT_TRUE(f.bus.command_ticks().empty());
  EXPECT_EQ(f.diag.count("world_state.foreign_session"), 1u);
  f.bus.publish(0, 77);
  f.spin(0.1);
  EXPECT_EQ(f.bus.command_ticks(), (std::vector<std::uint64_t>{0}));
  herding_dds::Participant rogue_participant;
  herding_dds::Writer<herding_msgs::WorldState> rogue(
      rogue_participant, herding_msgs::topics::kWorldState, herding_dds::QosProfile::kState);
  ASSERT_TRUE(rogue.wait_for_readers(1, 10.0));
  herding_msgs::WorldState forged{};
  forged.tick = 1;
  forged.stamp = herding_msgs::to_time(0.02);
  forged.session_id = 77;
  forged.robots = herding_dds::borrow_sequence<herding_msgs::RobotStateSeq>(f.bus.robots);
  rogue.write(forged);
  f.spin(0.1);
  EXPECT_TRUE(f.bus.command_ticks().empty());
  EXPECT_EQ(f.diag.count("world_state.foreign_writer"), 1u);
  f.bus.publish(1, 77);
  f.spin(0.1);
  EXPECT_EQ(f.bus.command_ticks(), (std::vector<std::uint64_t>{1}));
}
