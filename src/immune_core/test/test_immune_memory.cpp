#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "immune_core/immune_memory.hpp"

namespace immune_core {
namespace {

MemoryKey key(int a) {
  MemoryKey k;
  k.level = 0;
  k.pattern = {a, a + 1};
  return k;
}

// Tests store and recall: a hit returns the stored antibody, a miss returns nothing.
TEST(ImmuneMemory, StoreAndRecall) {
  ImmuneMemory m;
  m.store(key(1), 7, 10);
  ASSERT_TRUE(m.recall(key(1), 11).has_value());
  EXPECT_EQ(*m.recall(key(1), 11), 7);
  EXPECT_EQ(m.find(key(1))->last_used_tick, 11u);
  EXPECT_FALSE(m.recall(key(2), 11).has_value());
  MemoryKey motion = key(1);
  motion.level = 1;
  EXPECT_FALSE(m.recall(motion, 11).has_value());
}

// Tests reinforcement up to max_strength, weakening, and eviction at strength 0; only the
// entry's own antibody is reinforced or weakened.
TEST(ImmuneMemory, ReinforceWeakenEvict) {
  MemoryParams p;
  p.initial_strength = 1.0;
  p.max_strength = 2.0;
  ImmuneMemory m(p);
  m.store(key(1), 7, 0);
  EXPECT_FALSE(m.reinforce(key(1), 8));
  EXPECT_TRUE(m.reinforce(key(1), 7));
  EXPECT_TRUE(m.reinforce(key(1), 7));
  EXPECT_EQ(m.find(key(1))->strength, 2.0);
  EXPECT_TRUE(m.weaken(key(1), 7));
  EXPECT_EQ(m.size(), 1u);
  EXPECT_TRUE(m.weaken(key(1), 7));
  EXPECT_EQ(m.size(), 0u);
}

// Tests the eviction policy when full: lowest strength first, then least recently used.
TEST(ImmuneMemory, EvictionPolicy) {
  MemoryParams p;
  p.capacity = 3;
  ImmuneMemory m(p);
  m.store(key(1), 1, 0);
  m.store(key(2), 2, 1);
  m.store(key(3), 3, 2);
  m.reinforce(key(1), 1);  // key 1 is strongest
  m.recall(key(2), 50);    // key 2 used recently; key 3 is the least recently used weak one
  m.store(key(4), 4, 60);
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m.find(key(3)), nullptr);
  EXPECT_NE(m.find(key(1)), nullptr);
  EXPECT_NE(m.find(key(2)), nullptr);
  m.store(key(5), 5, 61);  // now 2 (tick 50) and 4 (tick 60) are weak; 2 is older
  EXPECT_EQ(m.find(key(2)), nullptr);
  EXPECT_NE(m.find(key(1)), nullptr);
}

// Tests that save then load reproduces the memory exactly.
TEST(ImmuneMemory, SaveLoadRoundTrip) {
  ImmuneMemory m;
  m.store(key(1), 7, 3);
  MemoryKey k2 = key(-5);
  k2.level = 1;
  k2.target = 12;
  m.store(k2, 8, 4);
  m.reinforce(k2, 8);
  const std::string path = ::testing::TempDir() + "/immune_memory_roundtrip.txt";
  m.save(path);
  ImmuneMemory n;
  n.load(path);
  ASSERT_EQ(n.size(), 2u);
  EXPECT_EQ(n.find(k2)->antibody, 8);
  EXPECT_EQ(n.find(k2)->strength, m.find(k2)->strength);
  EXPECT_EQ(n.find(key(1))->last_used_tick, 3u);
  std::remove(path.c_str());
}

// Tests that a bad file is an error naming the file and line, and leaves the memory as it was.
TEST(ImmuneMemory, LoadErrorsNameFileAndLine) {
  const std::string path = ::testing::TempDir() + "/immune_memory_bad.txt";
  {
    std::ofstream f(path);
    f << "immune_memory 1\n0 0 7 1 3 2 1 2\n0 0 7 1 3 5 1 2\n";
  }
  ImmuneMemory m;
  m.store(key(9), 9, 0);
  try {
    m.load(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
  }
  EXPECT_NE(m.find(key(9)), nullptr);
  {
    std::ofstream f(path);
    f << "something else\n";
  }
  EXPECT_THROW(m.load(path), std::runtime_error);
  EXPECT_THROW(m.load(path + ".missing"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace immune_core
