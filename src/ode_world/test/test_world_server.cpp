#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_testing/child_process.hpp"

using herding_dds::QosProfile;
using herding_testing::ChildProcess;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::string write_config(const std::string& name, const std::string& body) {
  const std::string path =
      ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << body;
  return path;
}

// An ode_world process and a controller for robot 1 living in this test process.
class WorldServerTest : public ::testing::Test {
 protected:
  void start_world(const std::string& yaml, std::vector<std::string> extra = {}) {
    const char* exe = std::getenv("ODE_WORLD_EXE");
    ASSERT_NE(exe, nullptr) << "ODE_WORLD_EXE unset: run through ctest";
    std::vector<std::string> args{exe, "--config", write_config("server", yaml)};
    args.insert(args.end(), extra.begin(), extra.end());
    world_ = std::make_unique<ChildProcess>(args);
    ASSERT_TRUE(commands_.wait_for_readers(1, 20.0)) << "ode_world never subscribed to commands:\n"
                                                     << world_->output_tail();
  }
  // SIGINT, as the runner stops it.
  void stop_world() {
    if (world_) world_->stop(SIGINT, 5.0);
    world_.reset();
  }
  void TearDown() override { stop_world(); }

  // Waits for a WorldState whose tick passes `accept`; nullopt on timeout.
  std::optional<std::pair<uint64_t, std::vector<herding_msgs::RobotState>>> next_state(
      double timeout_s, uint64_t min_tick) {
    const auto deadline = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
    std::optional<std::pair<uint64_t, std::vector<herding_msgs::RobotState>>> got;
    while (!got && SteadyClock::now() < deadline) {
      waitset_.wait(0.05);
      states_.take_valid([&](const herding_msgs::WorldState& s) {
        if (s.tick < min_tick || got) return;
        got.emplace(s.tick, std::vector<herding_msgs::RobotState>(
                                s.robots._buffer, s.robots._buffer + s.robots._length));
      });
    }
    return got;
  }
  std::vector<herding_msgs::EpisodeEvent> events() {
    std::vector<herding_msgs::EpisodeEvent> out;
    events_.take_valid([&](const herding_msgs::EpisodeEvent& e) {
      auto copy = e;
      copy.detail = nullptr;
      out.push_back(copy);
    });
    return out;
  }
  void command(uint32_t id, uint64_t tick, double linear, double angular) {
    commands_.write(herding_msgs::VelocityCommand{id, tick, linear, angular});
  }

  herding_dds::Participant participant_;
  herding_dds::Reader<herding_msgs::WorldState> states_{
      participant_, herding_msgs::topics::kWorldState, QosProfile::kState};
  herding_dds::Reader<herding_msgs::EpisodeEvent> events_{
      participant_, herding_msgs::topics::kEpisodeEvent, QosProfile::kEvents};
  herding_dds::Writer<herding_msgs::VelocityCommand> commands_{
      participant_, herding_msgs::topics::kVelocityCommand, QosProfile::kCommands, [] {
        herding_dds::QosOptions o;
        o.liveliness_lease_s = 0.5;
        return o;
      }()};
  herding_dds::Writer<herding_msgs::WorldControl> control_{
      participant_, herding_msgs::topics::kWorldControl, QosProfile::kEvents};
  herding_dds::WaitSet waitset_{participant_};
  std::unique_ptr<ChildProcess> world_;

  void SetUp() override { waitset_.attach_reader(states_.handle(), 1); }
};

const char* kOneDogOneSheep =
    "clock: {mode: lockstep, command_deadline_s: 5.0}\n"
    "expected_controllers: [1]\n"
    "robots:\n"
    "  - {id: 1, role: dog, x_m: -0.5, y_m: 0.0, yaw_rad: 0.0}\n"
    "  - {id: 2, role: sheep, x_m: 0.3, y_m: 0.4}\n";

const herding_msgs::RobotState* find(const std::vector<herding_msgs::RobotState>& robots,
                                     uint32_t id) {
  for (const auto& r : robots) {
    if (r.robot_id == id) return &r;
  }
  return nullptr;
}

}  // namespace

// Tests that in lockstep the world does not step tick k before the live controller's command
// of tick k, and steps promptly once it arrives; the commanded robot then drives forward.
TEST_F(WorldServerTest, LockstepWaitsForEveryLiveController) {
  start_world(kOneDogOneSheep);
  auto s0 = next_state(20.0, 0);
  ASSERT_TRUE(s0) << "no WorldState from ode_world";
  ASSERT_EQ(s0->first, 0u);
  EXPECT_FALSE(next_state(0.4, 1)) << "the world stepped without the command of tick 0";
  const double x0 = find(s0->second, 1)->x;
  for (uint64_t k = 0; k < 50; ++k) {
    command(1, k, 0.2, 0.0);
    auto s = next_state(2.0, k + 1);
    ASSERT_TRUE(s) << "the world did not step after the command of tick " << k;
    EXPECT_EQ(s->first, k + 1);
    if (k == 49) {
      const auto* dog = find(s->second, 1);
      ASSERT_NE(dog, nullptr);
      EXPECT_GT(dog->x - x0, 0.05)
          << "50 ticks (1 s) at 0.2 m/s moved the dog only " << dog->x - x0;
      EXPECT_LT(dog->x - x0, 0.21);
      EXPECT_TRUE(dog->alive);
    }
  }
}

// Tests that the same seed and the same commands give bit-identical trajectories.
TEST_F(WorldServerTest, LockstepIsDeterministic) {
  std::vector<std::vector<double>> runs;
  for (int run = 0; run < 2; ++run) {
    start_world(kOneDogOneSheep, {"--seed", "7", "--max-ticks", "60"});
    std::vector<double> trace;
    for (uint64_t k = 0; k < 60; ++k) {
      auto s = next_state(20.0, k);
      ASSERT_TRUE(s) << "run " << run << " stalled at tick " << k;
      for (const auto& r : s->second) trace.insert(trace.end(), {r.x, r.y, r.yaw});
      command(1, k, 0.3, k < 30 ? 1.0 : -0.5);
    }
    runs.push_back(trace);
    stop_world();
    while (states_.take([](const auto&, const auto&) {}) > 0) {
    }
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t i = 0; i < runs[0].size(); ++i) {
    ASSERT_EQ(runs[0][i], runs[1][i]) << "trajectories differ at value " << i;
  }
}

// Tests that a world stopped mid-tick has its final samples acknowledged by a controller
// that answers the open tick at once: the command's listener must not hold up the receive
// thread that takes the acknowledgements (it did, waiting for a lock the flush held, and the
// world then warned after its 50 ms bound). The open tick is not published a second time as
// the final state: a ROS 2 subscriber would see it twice.
TEST_F(WorldServerTest, FinalFlushIsAcknowledgedWhenTheFinalStateIsAnswered) {
  for (int run = 0; run < 3; ++run) {
    // No periodic republish (only a reader matching late would cause one).
    start_world(
        "clock: {mode: lockstep, command_deadline_s: 5.0, republish_s: 30.0}\n"
        "expected_controllers: [1]\n"
        "robots:\n"
        "  - {id: 1, role: dog, x_m: -0.5, y_m: 0.0, yaw_rad: 0.0}\n"
        "  - {id: 2, role: sheep, x_m: 0.3, y_m: 0.4}\n");
    for (uint64_t k = 0; k < 20; ++k) {
      ASSERT_TRUE(next_state(20.0, k)) << "run " << run << " stalled at tick " << k;
      command(1, k, 0.2, 0.0);
    }
    ASSERT_TRUE(next_state(20.0, 20));  // tick 20 published, not answered yet
    world_->signal(SIGINT);
    command(1, 20, 0.2, 0.0);  // answered while the world stops and flushes
    EXPECT_EQ(world_->wait_exit(10.0), 0) << world_->output_tail();
    const std::string text = world_->output(ChildProcess::Stream::kStderr);
    world_.reset();
    int repeats = 0;
    states_.take_valid([&](const herding_msgs::WorldState& ws) { repeats += ws.tick == 20; });
    EXPECT_EQ(repeats, 0) << "run " << run << ": tick 20 published again";
    EXPECT_EQ(text.find("acknowledged"), std::string::npos) << "run " << run << ": " << text;
    while (states_.take([](const auto&, const auto&) {}) > 0) {
    }
  }
}

// Tests that a SIGKILLed controller process is reported lost within its lease plus a margin,
// and that the world then stops waiting for it.
TEST_F(WorldServerTest, KilledControllerIsDroppedFromLockstep) {
  start_world(
      "clock: {mode: lockstep, command_deadline_s: 10.0}\n"
      "expected_controllers: [3]\n"
      "robots:\n"
      "  - {id: 3, role: dog, x_m: 0.0, y_m: 0.0}\n");
  const std::string controller = std::string(std::getenv("ODE_WORLD_EXE"));
  const std::string helper =
      controller.substr(0, controller.rfind('/')) + "/world_server_test_controller";
  ChildProcess ctl({helper, "3"});
  auto s = next_state(20.0, 20);
  ASSERT_TRUE(s) << "the world did not run with the controller process";
  events();
  const auto killed_at = SteadyClock::now();
  ctl.signal(SIGKILL);
  ctl.wait_exit(5.0);
  bool lost = false;
  double lost_after_s = 0;
  while (!lost && SteadyClock::now() < killed_at + std::chrono::seconds(5)) {
    waitset_.wait(0.01);
    for (const auto& e : events()) {
      if (e.kind == herding_msgs::event::kControllerLost && e.robot_id == 3) {
        lost = true;
        lost_after_s = std::chrono::duration<double>(SteadyClock::now() - killed_at).count();
      }
    }
  }
  ASSERT_TRUE(lost) << "controller loss never reported";
  EXPECT_LT(lost_after_s, 0.5 + 0.7);
  // With nobody left to wait for, ticks run on without the 10 s deadline.
  auto later = next_state(3.0, s->first + 100);
  EXPECT_TRUE(later) << "the world kept waiting for a dead controller";
}

// Tests that WorldControl spawns, fails and despawns robots while the world runs.
TEST_F(WorldServerTest, WorldControlChangesThePopulation) {
  start_world(kOneDogOneSheep);
  ASSERT_TRUE(next_state(20.0, 0));
  // Controls are volatile: write them only once the world's reader has matched.
  ASSERT_TRUE(control_.wait_for_readers(1, 20.0)) << "ode_world never subscribed to world_control";
  control_.write(herding_msgs::WorldControl{2, herding_msgs::control::kSpawn, 9,
                                            herding_msgs::kRoleSheep, 0.5, -0.5, 0});
  control_.write(herding_msgs::WorldControl{2, herding_msgs::control::kFail, 2, 0, 0, 0, 0});
  control_.write(herding_msgs::WorldControl{6, herding_msgs::control::kDespawn, 9, 0, 0, 0, 0});
  // Acknowledged means in the world's reader: it drains them before it steps tick 0.
  ASSERT_TRUE(control_.wait_for_acks(10.0)) << "ode_world never acknowledged the controls";
  std::map<uint64_t, std::vector<herding_msgs::RobotState>> seen;
  for (uint64_t k = 0; k < 10; ++k) {
    command(1, k, 0.0, 0.0);
    command(9, k, 0.0, 0.0);  // sheep 9's controller (dropped while it is not in the world)
    auto s = next_state(2.0, k + 1);
    ASSERT_TRUE(s);
    seen[s->first] = s->second;
  }
  EXPECT_EQ(find(seen[2], 9), nullptr) << "spawned before its tick";
  ASSERT_NE(find(seen[3], 9), nullptr) << "sheep 9 never spawned";
  EXPECT_FALSE(find(seen[3], 2)->alive) << "robot 2 not marked failed";
  EXPECT_TRUE(find(seen[3], 1)->alive);
  EXPECT_EQ(find(seen[8], 9), nullptr) << "sheep 9 never despawned";
}

// Tests that a controller that stays alive but stops answering costs one deadline per tick,
// each reported as an event, and the world still advances.
TEST_F(WorldServerTest, MissedDeadlinesAreReported) {
  start_world(
      "clock: {mode: lockstep, command_deadline_s: 0.1}\n"
      "expected_controllers: [1]\n"
      "robots:\n"
      "  - {id: 1, role: dog, x_m: 0.0, y_m: 0.0}\n");
  ASSERT_TRUE(next_state(20.0, 0));
  command(1, 0, 0.0, 0.0);
  ASSERT_TRUE(next_state(2.0, 1));
  events();
  const auto start = SteadyClock::now();
  auto s = next_state(3.0, 6);  // five ticks with no answer
  ASSERT_TRUE(s) << "the world stopped at a missed deadline";
  EXPECT_GE(SteadyClock::now() - start, std::chrono::milliseconds(400));
  int misses = 0;
  for (const auto& e : events()) misses += e.kind == herding_msgs::event::kCommandDeadlineMissed;
  EXPECT_GE(misses, 4);
}

// Tests that lockstep waits for the first command of a robot spawned by WorldControl, as it
// waits for the expected controllers at tick 0, so a controller that comes up slowly still
// starts on the tick after the spawn.
TEST_F(WorldServerTest, LockstepWaitsForASpawnedRobotsFirstCommand) {
  start_world(kOneDogOneSheep);
  ASSERT_TRUE(next_state(20.0, 0));
  ASSERT_TRUE(control_.wait_for_readers(1, 20.0)) << "ode_world never subscribed to world_control";
  control_.write(herding_msgs::WorldControl{1, herding_msgs::control::kSpawn, 9,
                                            herding_msgs::kRoleSheep, 0.5, -0.5, 0});
  // Topics are not ordered among themselves: the control must be in the world's reader before
  // the commands that complete tick 0 are, or the world may step past tick 1 without it.
  ASSERT_TRUE(control_.wait_for_acks(10.0)) << "ode_world never acknowledged the control";
  command(1, 0, 0.0, 0.0);
  command(2, 0, 0.0, 0.0);
  ASSERT_TRUE(next_state(2.0, 1));
  command(1, 1, 0.0, 0.0);
  command(2, 1, 0.0, 0.0);
  auto s = next_state(2.0, 2);
  ASSERT_TRUE(s);
  ASSERT_NE(find(s->second, 9), nullptr) << "sheep 9 not spawned at tick 1";
  command(1, 2, 0.0, 0.0);
  command(2, 2, 0.0, 0.0);
  // Sheep 9 has not answered tick 2: the world holds it (the deadline here is 5 s).
  EXPECT_FALSE(next_state(0.3, 3)) << "stepped past a spawned robot's first tick without it";
  command(9, 2, 0.0, 0.0);
  EXPECT_TRUE(next_state(2.0, 3)) << "its first command did not complete the tick";
}

// Tests that a world told to wait for START publishes tick 0 only once its own state and
// event writers have matched the controlling participant's readers, whichever clock it runs:
// the recorder had matched the world's writer, the world's writer not yet the recorder's
// reader, and tick 0 was missing from the record (issue 28). Both clocks, one case each.
TEST_F(WorldServerTest, TickZeroWaitsUntilTheRunnersReadersAreMatched) {
  for (const char* mode : {"lockstep", "realtime"}) {
    SCOPED_TRACE(mode);
    // The runner: it controls the world, and has no WorldState or EpisodeEvent reader yet.
    herding_dds::Participant runner;
    herding_dds::Writer<herding_msgs::WorldControl> start_writer{
        runner, herding_msgs::topics::kWorldControl, QosProfile::kEvents};
    start_world(std::string("clock: {mode: ") + mode +
                    ", command_deadline_s: 5.0, wait_for_start: true}\n"
                    "expected_controllers: [1]\n"
                    "robots:\n"
                    "  - {id: 1, role: dog, x_m: -0.5, y_m: 0.0, yaw_rad: 0.0}\n",
                {"--control-from", herding_dds::participant_guid(runner)});
    ASSERT_TRUE(start_writer.wait_for_readers(1, 20.0)) << world_->output_tail();
    start_writer.write(herding_msgs::WorldControl{0, herding_msgs::control::kStart, 0, 0, 0, 0, 0});
    ASSERT_TRUE(start_writer.wait_for_acks(10.0)) << "ode_world never acknowledged START";
    EXPECT_FALSE(next_state(0.5, 0)) << "tick 0 published before the runner could read it";
    herding_dds::Reader<herding_msgs::WorldState> runner_states{
        runner, herding_msgs::topics::kWorldState, QosProfile::kState};
    herding_dds::Reader<herding_msgs::EpisodeEvent> runner_events{
        runner, herding_msgs::topics::kEpisodeEvent, QosProfile::kEvents};
    const auto first = next_state(20.0, 0);
    ASSERT_TRUE(first) << "no tick 0 once the runner's readers were there:\n"
                       << world_->output_tail();
    EXPECT_EQ(first->first, 0u);
    stop_world();
  }
}
