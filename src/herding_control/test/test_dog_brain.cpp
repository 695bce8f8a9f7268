#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "herding_control/dog_brain.hpp"
#include "immune_core/immune_memory.hpp"
#include "immune_core/registry.hpp"

using namespace herding_control;

namespace {
WorldSnapshot two_dogs_two_sheep() {
  WorldSnapshot w;
  w.tick = 10;
  w.time_s = 0.2;
  auto add = [&](std::uint32_t id, Role role, double x, double y) {
    RobotSnapshot r;
    r.id = id;
    r.role = role;
    r.position_m = {x, y};
    w.robots.push_back(r);
  };
  // Dog 1 is nearer sheep 10 than sheep 11, but dog 2 sits right behind sheep 10.
  add(1, Role::kDog, -0.45, -0.1);
  add(2, Role::kDog, -0.25, 0.05);
  add(10, Role::kSheep, -0.1, 0.1);
  add(11, Role::kSheep, -0.2, -0.6);
  return w;
}
ArenaConfig arena() {
  ArenaConfig a;
  a.safety_zone = {0.8, 0.5, 0.25};
  return a;
}
DogBrain brain(std::uint32_t id, const AgentConfig& c) {
  return DogBrain(id, immune_core::make_dog_strategy("immune", c.strategy.params), c);
}
}  // namespace

// Tests that the signal exchange changes decisions as the immune network predicts: alone, dog 1
// chases its nearest sheep; with the broadcast of dog 2, which is better placed for that sheep,
// dog 1 yields it and takes the other one, while dog 2 keeps it.
TEST(DogBrain, YieldsSheepToBetterPlacedPeer) {
  AgentConfig c;
  const WorldSnapshot w = two_dogs_two_sheep();
  DogBrain alone = brain(1, c);
  std::vector<immune_core::PeerSignal> out;
  alone.decide(w, arena(), {}, &out);
  ASSERT_EQ(alone.last_decision().target_sheep_id, 10u) << "setup: dog 1 alone takes sheep 10";

  DogBrain dog2 = brain(2, c);
  std::vector<immune_core::PeerSignal> dog2_signals;
  WorldSnapshot previous = w;
  previous.tick = w.tick - 1;
  dog2.decide(previous, arena(), {}, &dog2_signals);
  ASSERT_FALSE(dog2_signals.empty());
  EXPECT_EQ(dog2_signals.front().sender, 2u);
  EXPECT_EQ(dog2_signals.front().tick, w.tick - 1);
  EXPECT_EQ(dog2.last_decision().target_sheep_id, 10u);

  DogBrain dog1 = brain(1, c);
  out.clear();
  dog1.decide(w, arena(), dog2_signals, &out);
  EXPECT_EQ(dog1.last_decision().target_sheep_id, 11u) << "dog 1 must yield sheep 10 to dog 2";
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().sender, 1u);
  EXPECT_EQ(out.front().tick, w.tick);
}

// Tests that the observation honours the perception range: a sheep out of range is unknown to
// the strategy.
TEST(DogBrain, ObservationHidesOutOfRangeSheep) {
  AgentConfig c;
  c.perception.detection_range_m = 0.5;
  DogBrain dog = brain(1, c);
  const auto obs = dog.observe(two_dogs_two_sheep(), arena());
  ASSERT_EQ(obs.sheep.size(), 1u);
  EXPECT_EQ(obs.sheep[0].id, 10u);
  ASSERT_EQ(obs.dogs.size(), 1u);
  EXPECT_EQ(obs.dogs[0].id, 2u);
}

// Tests that a failed or missing dog stands still and still broadcasts an empty heartbeat,
// and that a failed peer robot becomes an obstacle.
TEST(DogBrain, FailedDogStandsStillWithHeartbeat) {
  AgentConfig c;
  WorldSnapshot w = two_dogs_two_sheep();
  w.robots[0].alive = false;
  DogBrain dog = brain(1, c);
  std::vector<immune_core::PeerSignal> out;
  auto cmd = dog.decide(w, arena(), {}, &out);
  ASSERT_EQ(cmd.size(), 1u);
  EXPECT_EQ(cmd[0].twist.linear_mps, 0.0);
  EXPECT_EQ(cmd[0].twist.angular_radps, 0.0);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].antibody_ids.empty());
  EXPECT_EQ(out[0].chosen_antibody, -1);

  w = two_dogs_two_sheep();
  w.robots[1].alive = false;
  const auto obs = brain(1, c).observe(w, arena());
  EXPECT_TRUE(obs.dogs.empty());
  ASSERT_EQ(obs.failed_robots.size(), 1u);  // the failed dog, in the way
  EXPECT_EQ(obs.failed_robots[0].x_m, w.robots[1].position_m.x());
}

// Tests that a live dog with sheep to chase produces a moving command within the limits.
TEST(DogBrain, CommandsWithinLimits) {
  AgentConfig c;
  c.control.max_linear_mps = 0.3;
  c.control.max_angular_radps = 2.0;
  DogBrain dog = brain(1, c);
  std::vector<immune_core::PeerSignal> out;
  const auto cmd = dog.decide(two_dogs_two_sheep(), arena(), {}, &out);
  ASSERT_EQ(cmd.size(), 1u);
  EXPECT_EQ(cmd[0].robot_id, 1u);
  EXPECT_LE(std::abs(cmd[0].twist.linear_mps), 0.3);
  EXPECT_LE(std::abs(cmd[0].twist.angular_radps), 2.0);
  EXPECT_GT(std::abs(cmd[0].twist.linear_mps) + std::abs(cmd[0].twist.angular_radps), 0.0);
}

// Tests that a dog's memory base outlives its episode: finish() saves it to
// memory.save/dog_<id>.memory, a dog made with memory.load starts from that file, and a
// strategy without a memory base, or a missing file, is an error naming the file.
TEST(DogBrain, MemoryBaseIsLoadedAndSaved) {
  const std::string dir = ::testing::TempDir() + "/dog_brain_memory_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  AgentConfig c;
  c.memory.save_dir = dir;
  auto first = DogBrain::make(1, c);
  std::vector<immune_core::PeerSignal> signals;
  first->decide(two_dogs_two_sheep(), arena(), {}, &signals);
  immune_core::MemoryKey key;
  key.pattern = {1, 2, 3};
  dynamic_cast<immune_core::ImmuneMemory&>(*first->strategy().memory_base()).store(key, 10, 0);
  first->finish();
  ASSERT_TRUE(std::filesystem::exists(DogBrain::memory_file(dir, 1)));

  AgentConfig again;
  again.memory.load_dir = dir;
  const auto second = DogBrain::make(1, again);
  ASSERT_NE(second->memory(), nullptr);
  EXPECT_EQ(second->memory()->size(), first->memory()->size());
  const auto& loaded = dynamic_cast<const immune_core::ImmuneMemory&>(*second->memory());
  ASSERT_NE(loaded.find(key), nullptr);
  EXPECT_EQ(loaded.find(key)->antibody, 10);

  try {
    DogBrain::make(2, again);  // no dog_2.memory
    ADD_FAILURE() << "a missing memory file was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dog_2.memory"), std::string::npos) << e.what();
  }
  AgentConfig greedy = again;
  greedy.strategy.name = "greedy";
  EXPECT_THROW(DogBrain::make(1, greedy), std::invalid_argument);
  std::filesystem::remove_all(dir);
}
