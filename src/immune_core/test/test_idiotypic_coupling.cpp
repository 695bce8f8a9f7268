#include <gtest/gtest.h>

#include "immune_core/idiotypic_coupling.hpp"

namespace immune_core {
namespace {

// Tests m_ij at the allocation level: suppression for the same sheep, stimulation otherwise,
// and S_i = sum_j m_ij g_j over every peer's allocation antibodies (motion signals ignored).
TEST(IdiotypicCoupling, AllocationStimulation) {
  CouplingParams p;
  p.m_same_target = -1.0;
  p.m_other_target = 0.5;
  IdiotypicCoupling c(p);
  EXPECT_EQ(c.allocation_m(3, 3), -1.0);
  EXPECT_EQ(c.allocation_m(3, 4), 0.5);
  PeerSignal a;
  a.antibody_ids = {3, 4};
  a.affinities = {2.0, 1.0};
  PeerSignal b = a;
  b.affinities = {1.0, 1.0};
  PeerSignal m = a;
  m.level = SignalLevel::kMotion;
  std::vector<double> S(2, 0.0);
  c.allocation_stimulation({3, 4}, {&a, &b, &m}, &S);
  EXPECT_NEAR(S[0], (-2.0 + 0.5) + (-1.0 + 0.5), 1e-12);
  EXPECT_NEAR(S[1], (1.0 - 1.0) + (0.5 - 1.0), 1e-12);
}

// Tests the flank of a point: left (+1) or right (-1) of the sheep-to-zone line.
TEST(IdiotypicCoupling, FlankSide) {
  const Eigen::Vector2d sheep(0, 0), zone(1, 0);
  EXPECT_EQ(IdiotypicCoupling::flank_side({-0.2, 0.1}, sheep, zone), 1);
  EXPECT_EQ(IdiotypicCoupling::flank_side({-0.2, -0.1}, sheep, zone), -1);
  EXPECT_EQ(IdiotypicCoupling::flank_side({-0.2, 0.1}, sheep, {-1, 0}), -1);
}

// Tests the motion level: a peer's motions are sorted by the flank they reach, the same
// flank suppresses and the opposite flank stimulates.
TEST(IdiotypicCoupling, MotionStimulationByFlank) {
  IdiotypicCoupling c;
  PeerSignal peer;
  peer.level = SignalLevel::kMotion;
  peer.antibody_ids = {2, 6, 8};  // north, south, standstill
  peer.affinities = {1.0, 2.0, 4.0};
  // Peer on the line's left at y = 0.01: north and standstill stay left, south goes right.
  std::vector<double> S(2, 0.0);
  c.motion_stimulation({1, -1}, peer, {-0.3, 0.01}, 0.05, {0, 0}, {1, 0}, &S);
  const double left = 1.0 + 4.0, right = 2.0;
  EXPECT_NEAR(S[0], -left + right, 1e-12);
  EXPECT_NEAR(S[1], left - right, 1e-12);
  PeerSignal alloc = peer;
  alloc.level = SignalLevel::kAllocation;
  std::vector<double> S0(2, 0.0);
  c.motion_stimulation({1, -1}, alloc, {-0.3, 0.01}, 0.05, {0, 0}, {1, 0}, &S0);
  EXPECT_EQ(S0, std::vector<double>(2, 0.0));
}

}  // namespace
}  // namespace immune_core
