#include <gtest/gtest.h>

#include "herding_control/peer_tracker.hpp"

using herding_control::PeerTracker;
using immune_core::PeerSignal;
using immune_core::SignalLevel;

namespace {
PeerSignal sig(std::uint32_t sender, std::uint64_t tick,
               SignalLevel level = SignalLevel::kAllocation) {
  PeerSignal s;
  s.sender = sender;
  s.tick = tick;
  s.level = level;
  s.chosen_antibody = static_cast<int>(tick);
  return s;
}
}  // namespace

// Tests that peers join with their first signal, own signals are ignored, and the lockstep wait
// reports which live peers have not sent a tick yet.
TEST(PeerTracker, JoinAndMissing) {
  PeerTracker t(1);
  EXPECT_FALSE(t.add(sig(1, 0), true));  // own
  EXPECT_TRUE(t.add(sig(2, 0), true));
  EXPECT_FALSE(t.add(sig(2, 1), true));
  EXPECT_TRUE(t.add(sig(3, 0), true));
  EXPECT_TRUE(t.has_all(0));
  EXPECT_EQ(t.missing(1), (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(t.count_at(1), 1u);
}

// Tests that a peer whose ticks go back (its world restarted and its first signal of the new
// session arrives before this dog has seen the restart) is recorded at the new tick instead of
// being pruned as too old, and that its old session's later ticks are forgotten.
TEST(PeerTracker, TickGoingBackKeepsTheNewSessionSignal) {
  PeerTracker t(1);
  for (std::uint64_t k = 100; k < 200; ++k) t.add(sig(2, k), true);
  EXPECT_FALSE(t.add(sig(2, 0), true));
  EXPECT_TRUE(t.has_all(0));
  EXPECT_FALSE(t.has_all(150));
  const auto s = t.signals_for(1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tick, 0u);
  // Within the history a tick arriving late (levels of one take come in instance order) keeps
  // the newer ticks.
  PeerTracker u(1);
  u.add(sig(2, 10, SignalLevel::kAllocation), true);
  u.add(sig(2, 9, SignalLevel::kMotion), true);
  EXPECT_TRUE(u.has_all(10));
  EXPECT_TRUE(u.has_all(9));
}

// Tests that a peer whose writer is gone is forgotten at once: no wait and no signal depend on it.
TEST(PeerTracker, RemovedPeerIsNeverWaitedFor) {
  PeerTracker t(1);
  t.add(sig(2, 4), true);
  t.add(sig(3, 3), true);
  EXPECT_FALSE(t.has_all(4));
  EXPECT_TRUE(t.remove(3));
  EXPECT_FALSE(t.remove(3));
  EXPECT_TRUE(t.has_all(4));
  EXPECT_EQ(t.signals_for(5).size(), 1u);
  EXPECT_EQ(t.live_peers(), (std::vector<std::uint32_t>{2}));
  EXPECT_TRUE(t.add(sig(3, 5), true));  // it rejoins
}

// Tests that deciding tick k uses each peer's signals of its newest tick before k (both
// levels of that one tick), skipping withheld (comm-loss) signals and ignoring later ticks.
TEST(PeerTracker, SignalsForUsesPreviousTick) {
  PeerTracker t(1);
  t.add(sig(2, 3), true);
  t.add(sig(2, 3, SignalLevel::kMotion), true);
  t.add(sig(2, 4), true);
  t.add(sig(2, 5), true);  // already the next tick: not used for deciding 5
  auto s = t.signals_for(5);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tick, 4u);
  s = t.signals_for(4);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].level, SignalLevel::kMotion);
  t.add(sig(2, 6), false);  // withheld by comm loss: arrived, but not delivered
  EXPECT_TRUE(t.has_all(6));
  EXPECT_EQ(t.signals_for(7)[0].tick, 5u);
}

// Tests that a world restart forgets the old session's later ticks and history stays bounded.
TEST(PeerTracker, ForgetAfterAndBoundedHistory) {
  PeerTracker t(1, 8);
  for (std::uint64_t k = 0; k < 100; ++k) t.add(sig(2, k), true);
  EXPECT_TRUE(t.has_all(99));
  EXPECT_TRUE(t.signals_for(81).empty());  // long forgotten
  t.forget_after(0);
  EXPECT_TRUE(t.signals_for(50).empty());
  EXPECT_TRUE(t.is_live(2));
}

// Tests that a peer that skipped a tick (a real-time world moved on before it answered) is not
// waited for at that tick once a later signal of it arrived: it never sends the skipped one.
TEST(PeerTracker, PeerPastATickIsNotMissingIt) {
  PeerTracker t(1);
  t.add(sig(2, 3), true);
  t.add(sig(3, 3), true);
  t.add(sig(2, 5), true);  // peer 2 skipped tick 4
  EXPECT_EQ(t.missing(4), (std::vector<std::uint32_t>{3}));
  EXPECT_EQ(t.count_at(4), 1u);
  t.add(sig(3, 4), true);
  EXPECT_TRUE(t.has_all(4));
  EXPECT_EQ(t.signals_for(5).size(), 2u);  // peer 2's tick 3, peer 3's tick 4
}

// Tests that signals arriving out of (tick, level) order, as one take() may return them, are
// used in key order, and that a second copy of a (tick, level) replaces the first.
TEST(PeerTracker, OutOfOrderAndRepeatedSignalsKeepKeyOrder) {
  PeerTracker t(1);
  t.add(sig(2, 4, SignalLevel::kMotion), true);
  t.add(sig(2, 5), true);
  t.add(sig(2, 4), true);  // older than the newest: inserted before it
  auto s = t.signals_for(5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].level, SignalLevel::kAllocation);
  EXPECT_EQ(s[1].level, SignalLevel::kMotion);
  PeerSignal again = sig(2, 4);
  again.chosen_antibody = 77;
  t.add(again, true);
  s = t.signals_for(5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].chosen_antibody, 77);
  EXPECT_EQ(t.heard_range(2), "4-5");
}

// Tests that the signals kept, once the oldest entries lend their storage to new ones, are the
// newest ones whole (their sequences of every length, never an older signal's leftovers), and
// that the buffer form of signals_for answers as the returning one.
TEST(PeerTracker, ReusedEntriesHoldTheNewSignalsWhole) {
  PeerTracker t(1, 4);
  std::vector<PeerSignal> buffer;
  for (std::uint64_t tick = 0; tick < 40; ++tick) {
    for (std::uint32_t sender : {2u, 3u}) {
      PeerSignal s = sig(sender, tick);
      const std::size_t n = (tick * 7 + sender) % 5;  // 0-4 antibodies, shrinking and growing
      for (std::size_t i = 0; i < n; ++i) {
        s.antibody_ids.push_back(static_cast<std::int32_t>(100 * tick + i));
        s.affinities.push_back(static_cast<double>(tick) + 0.1 * static_cast<double>(i));
        s.concentrations.push_back(-static_cast<double>(tick));
      }
      t.add(s, tick % 3 != 1);  // every third signal lost
    }
    t.signals_for(tick + 1, &buffer);
    const std::vector<PeerSignal> fresh = t.signals_for(tick + 1);
    ASSERT_EQ(buffer.size(), fresh.size());
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      const PeerSignal& s = buffer[k];
      EXPECT_EQ(s.sender, fresh[k].sender);
      EXPECT_EQ(s.tick, fresh[k].tick);
      EXPECT_EQ(s.antibody_ids, fresh[k].antibody_ids);
      EXPECT_EQ(s.affinities, fresh[k].affinities);
      EXPECT_EQ(s.concentrations, fresh[k].concentrations);
      // The newest delivered tick of that peer, with exactly its own antibodies.
      const std::uint64_t expected_tick = tick % 3 != 1 ? tick : tick - 1;
      EXPECT_EQ(s.tick, expected_tick);
      EXPECT_EQ(s.antibody_ids.size(), (s.tick * 7 + s.sender) % 5);
      for (std::int32_t id : s.antibody_ids) EXPECT_EQ(id / 100, static_cast<std::int32_t>(s.tick));
    }
  }
}
