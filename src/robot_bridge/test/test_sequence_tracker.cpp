#include "robot_bridge/sequence_tracker.hpp"

#include <gtest/gtest.h>

using robot_bridge::SequenceTracker;
using V = SequenceTracker::Verdict;

// Tests that forward numbers pass, repeats are replays and smaller numbers are old.
TEST(SequenceTracker, RefusesReplayedAndOld) {
  SequenceTracker t;
  EXPECT_EQ(t.check(10), V::kFresh);
  EXPECT_EQ(t.check(11), V::kFresh);
  EXPECT_EQ(t.check(11), V::kReplayed);
  EXPECT_EQ(t.check(5), V::kOld);
  EXPECT_EQ(t.check(14), V::kFresh);
  EXPECT_EQ(t.lost(), 2u);
}

// Tests that the 32-bit counter may wrap around.
TEST(SequenceTracker, AcceptsWrapAround) {
  SequenceTracker t;
  EXPECT_EQ(t.check(0xfffffffeu), V::kFresh);
  EXPECT_EQ(t.check(0xffffffffu), V::kFresh);
  EXPECT_EQ(t.check(0u), V::kFresh);
  EXPECT_EQ(t.check(0xffffffffu), V::kOld);
}

// Tests that a restarted sender is followed again after the configured run of refusals.
TEST(SequenceTracker, ResyncsAfterSenderRestart) {
  SequenceTracker t(3);
  EXPECT_EQ(t.check(1000), V::kFresh);
  EXPECT_EQ(t.check(1), V::kOld);
  EXPECT_EQ(t.check(2), V::kOld);
  EXPECT_EQ(t.check(3), V::kFresh);
  EXPECT_EQ(t.resyncs(), 1u);
  EXPECT_EQ(t.check(4), V::kFresh);
}
