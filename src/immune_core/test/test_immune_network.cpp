#include <gtest/gtest.h>

#include "immune_core/immune_network.hpp"

namespace immune_core {
namespace {

// Tests eq. 1 with eq. 2's S_i given: A_i = alpha g_i + beta/N S_i - K_i.
TEST(ImmuneNetwork, StaticConcentrationIsEquationOne) {
  ImmuneNetworkParams p;
  p.alpha = 2.0;
  p.beta = 3.0;
  p.natural_death_rate = 0.5;
  ImmuneNetwork n(p);
  EXPECT_NEAR(n.static_concentration(1.5, -2.0, 4.0, 0.5), 2.0 * 1.5 + 3.0 / 4.0 * -2.0 - 0.5,
              1e-12);
  std::vector<double> A;
  n.concentrations({5, 6}, {1.0, 2.0}, {4.0, -4.0}, 0.0, &A);
  ASSERT_EQ(A.size(), 2u);
  EXPECT_NEAR(A[0], 2.0 * 1.0 + 1.5 * 4.0 - 0.5, 1e-12);
  EXPECT_NEAR(A[1], 2.0 * 2.0 - 1.5 * 4.0 - 0.5, 1e-12);
  EXPECT_EQ(ImmuneNetwork::select(A), 0);  // suppression beat the higher affinity
}

// Tests that select picks the highest concentration, the first among equals, -1 when empty.
TEST(ImmuneNetwork, SelectHighest) {
  EXPECT_EQ(ImmuneNetwork::select({1.0, 3.0, 2.0}), 1);
  EXPECT_EQ(ImmuneNetwork::select({2.0, 2.0}), 0);
  EXPECT_EQ(ImmuneNetwork::select({}), -1);
}

// Tests that in a constant scene the dynamic concentrations settle and rank the antibodies
// as eq. 1 does.
TEST(ImmuneNetwork, DynamicSettlesToTheStaticRanking) {
  ImmuneNetworkParams p;
  p.dynamic = true;
  ImmuneNetwork n(p);
  std::vector<double> A;
  for (int i = 0; i < 500; ++i)
    n.concentrations({1, 2, 3}, {1.0, 3.0, 2.0}, {0, 0, 0}, i * 0.02, &A);
  EXPECT_EQ(ImmuneNetwork::select(A), 1);
  std::vector<double> A2;
  n.concentrations({1, 2, 3}, {1.0, 3.0, 2.0}, {0, 0, 0}, 500 * 0.02, &A2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(A2[i], A[i], 1e-3) << "settled";
  EXPECT_GT(A[1], A[2]);
  EXPECT_GT(A[2], A[0]);
}

// Tests that the dynamic variant holds its choice when the affinities flicker tick to tick
// around a small lead of one antibody, where eq. 1 switches every tick; it settles on the
// antibody that is better on average.
TEST(ImmuneNetwork, DynamicDoesNotDither) {
  ImmuneNetworkParams ps;
  ImmuneNetworkParams pd;
  pd.dynamic = true;
  ImmuneNetwork s(ps), d(pd);
  int switches_static = 0, switches_dynamic = 0, last_s = -1, last_d = -1;
  std::vector<double> A;
  for (int i = 0; i < 200; ++i) {
    const double e = (i % 2 == 0) ? 0.05 : -0.05;
    const std::vector<double> g = {2.0 + e, 2.0 - e + 0.02};
    s.concentrations({0, 1}, g, {0, 0}, i * 0.02, &A);
    const int cs = ImmuneNetwork::select(A);
    d.concentrations({0, 1}, g, {0, 0}, i * 0.02, &A);
    const int cd = ImmuneNetwork::select(A);
    // Counted after a 0.5 s start-up (both start from equal concentrations).
    if (i > 25 && cs != last_s) ++switches_static;
    if (i > 25 && cd != last_d) ++switches_dynamic;
    last_s = cs;
    last_d = cd;
  }
  EXPECT_GT(switches_static, 150);
  EXPECT_LT(switches_dynamic, 3);
  EXPECT_EQ(last_d, 1);
}

// Tests that antibodies leaving the repertoire are forgotten and reset() clears the state.
TEST(ImmuneNetwork, DynamicStateFollowsTheRepertoire) {
  ImmuneNetworkParams p;
  p.dynamic = true;
  ImmuneNetwork n(p);
  std::vector<double> A;
  n.concentrations({1, 2}, {1.0, 1.0}, {0, 0}, 0.0, &A);
  n.concentrations({2}, {1.0}, {0}, 0.02, &A);
  EXPECT_EQ(n.dynamic_state().count(1), 0u);
  EXPECT_EQ(n.dynamic_state().count(2), 1u);
  n.reset();
  EXPECT_TRUE(n.dynamic_state().empty());
}

}  // namespace
}  // namespace immune_core
