// Unit behaviour of the immune_plus dog on hand-built observations: group antigens, the
// better-placed-peer suppression, capacity, lateral slices, exhaustion of a stalled antigen.
// Closed-loop success is measured by harness_sweep (docs/results.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "immune_core/immune_plus_dog.hpp"
#include "immune_core/paper_sheep.hpp"
#include "immune_core/registry.hpp"

namespace immune_core {
namespace {

Observation scene(std::uint32_t self, const Eigen::Vector2d& at) {
  Observation o;
  o.tick = 10;
  o.time_s = 0.2;
  o.self_id = self;
  o.position_m = at;
  o.arena.safety_zone.x_m = 0.8;
  o.arena.safety_zone.y_m = 0.5;
  o.arena.safety_zone.radius_m = 0.25;
  return o;
}

// The allocation signal a peer at `peer_m` would send for `o`'s sheep, choosing `chosen`.
PeerSignal peer_signal(const Observation& o, std::uint32_t peer, const Eigen::Vector2d& peer_m,
                       std::int32_t chosen) {
  Observation po = o;
  po.self_id = peer;
  po.position_m = peer_m;
  po.dogs = {{o.self_id, o.position_m}};
  ImmunePlusDog d;
  PeerSignal s = d.decide(po, {}).signals.at(0);
  s.chosen_antibody = chosen;
  s.tick = o.tick - 1;
  return s;
}

// Tests that sheep within group_link_m of each other (transitively) form one antigen whose id
// is its member furthest from the zone, and that sheep in the zone form none.
TEST(ImmunePlusDog, GroupsAreLinkedSheepWithTheirRearMemberAsId) {
  Observation o = scene(1, {-1.0, 0.0});
  o.sheep = {{11, {0.0, 0.0}},
             {12, {-0.15, 0.0}},
             {13, {-0.3, 0.05}},
             {14, {0.0, -0.7}},
             {15, {0.8, 0.5}}};
  const auto groups = group_sheep(o, 0.2);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].rear_id, 13u);
  EXPECT_EQ(groups[0].members.size(), 3u);
  EXPECT_EQ(groups[1].rear_id, 14u);
  EXPECT_EQ(groups[1].members.size(), 1u);
}

// Every pair of outside sheep compared, as group_sheep did before its sweep: the groups as sets
// of member indices, each set in index order, sorted by their first member.
std::vector<std::vector<std::size_t>> groups_by_every_pair(const Observation& o, double link_m) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < o.sheep.size(); ++i) {
    if (!o.arena.safety_zone.contains(o.sheep[i].position_m.x(), o.sheep[i].position_m.y()))
      out.push_back(i);
  }
  std::vector<std::size_t> label(out.size());
  for (std::size_t a = 0; a < out.size(); ++a) label[a] = a;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t a = 0; a < out.size(); ++a) {
      for (std::size_t b = 0; b < out.size(); ++b) {
        const double d = (o.sheep[out[a]].position_m - o.sheep[out[b]].position_m).norm();
        if (d <= link_m && label[b] < label[a]) {
          label[a] = label[b];
          changed = true;
        }
      }
    }
  }
  std::map<std::size_t, std::vector<std::size_t>> by_label;
  for (std::size_t a = 0; a < out.size(); ++a) by_label[label[a]].push_back(out[a]);
  std::vector<std::vector<std::size_t>> groups;
  for (auto& kv : by_label) groups.push_back(kv.second);
  return groups;
}

// A flock of n sheep drawn uniformly in a box, some in the zone, some on one x (the sweep's
// ties), some exactly link_m apart.
Observation random_flock(std::mt19937* rng, int n, double link_m) {
  Observation o = scene(1, {-1.0, 0.0});
  std::uniform_real_distribution<double> x(-1.0, 1.1), y(-0.9, 0.9);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d p(x(*rng), y(*rng));
    if (i % 7 == 3) p.x() = o.sheep.back().position_m.x();
    if (i % 11 == 5) p = o.sheep.back().position_m + Eigen::Vector2d(link_m, 0.0);
    o.sheep.push_back({static_cast<std::uint32_t>(100 + i), p});
  }
  return o;
}

// Tests that the groups found by the sweep along x are those of every pair compared, member
// for member, on random flocks with ties in x and pairs exactly a link apart.
TEST(ImmunePlusDog, GroupsMatchEveryPairCompared) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const double link_m = trial % 3 == 0 ? 0.0 : 0.05 + 0.002 * trial;
    const Observation o = random_flock(&rng, 1 + trial % 60, link_m);
    std::vector<std::vector<std::size_t>> swept;
    for (const SheepGroup& g : group_sheep(o, link_m)) swept.push_back(g.members);
    std::sort(swept.begin(), swept.end());
    EXPECT_EQ(swept, groups_by_every_pair(o, link_m)) << "trial " << trial;
  }
}

// Tests that aim_point's memo of the pen changes no answer: one dog asked for the driving
// points of many sheep round many pens (crowded ones, where sheep are wedged) answers exactly
// as a fresh dog does for each.
TEST(ImmunePlusDog, DrivingPointsDoNotDependOnWhatTheDogWasAskedBefore) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  ImmunePlusDog asked_before;
  for (int pen = 0; pen < 40; ++pen) {
    Observation o = scene(1, {-1.0, 0.0});
    const Eigen::Vector2d c(o.arena.safety_zone.x_m, o.arena.safety_zone.y_m);
    const double r = o.arena.safety_zone.radius_m;
    for (int i = 0; i < 5 + pen; ++i) {  // penned, up to a full zone
      o.sheep.push_back({static_cast<std::uint32_t>(100 + i),
                         c + 0.95 * r * Eigen::Vector2d(unit(rng), unit(rng)) / std::sqrt(2.0)});
    }
    for (int ask = 0; ask < 12; ++ask) {
      // Outside sheep, some just outside the zone's edge where the way in is crowded.
      const double a = M_PI * unit(rng);
      const double d = ask % 2 ? r + 0.03 : r + 0.5 * (1.0 + unit(rng));
      const Eigen::Vector2d sheep_m = c + d * Eigen::Vector2d(std::cos(a), std::sin(a));
      const Eigen::Vector2d expected = ImmunePlusDog().driving_point(o, sheep_m);
      EXPECT_EQ(asked_before.driving_point(o, sheep_m), expected) << "pen " << pen;
    }
  }
}

// Tests that a better placed peer on the same one-sheep antigen suppresses it (the dog waits),
// while a worse placed one does not.
TEST(ImmunePlusDog, OnlyABetterPlacedPeerSuppresses) {
  Observation o = scene(2, {-0.9, 0.6});
  o.sheep = {{11, {0.0, 0.0}}};
  const Eigen::Vector2d near(-0.35, -0.2), far(-1.0, -0.8);
  o.dogs = {{1, near}};
  ImmunePlusDog d;
  const Decision yielded = d.decide(o, {peer_signal(o, 1, near, 11)});
  EXPECT_EQ(yielded.target_sheep_id, kNoSheep);
  EXPECT_EQ(yielded.chosen_antibody, -1);
  o.dogs = {{1, far}};
  ImmunePlusDog d2;
  EXPECT_EQ(d2.decide(o, {peer_signal(o, 1, far, 11)}).target_sheep_id, 11u);
}

// Tests that suppression keeps its strength with many sheep: with twenty antigens the dog
// still leaves the sheep a better placed peer drives (eq. 1's N counts coupled peers).
TEST(ImmunePlusDog, SuppressionDoesNotFadeWithTheNumberOfSheep) {
  Observation o = scene(2, {-0.9, 0.0});
  o.sheep.push_back({11, {-0.6, 0.0}});
  for (std::uint32_t k = 0; k < 19; ++k) {
    o.sheep.push_back({20 + k, {-1.0 + 0.1 * k, -0.8 + 0.3 * (k % 2)}});
  }
  const Eigen::Vector2d peer_m(-0.75, -0.05);
  o.dogs = {{1, peer_m}};
  ImmunePlusDog alone;
  ASSERT_EQ(alone.decide(o, {}).target_sheep_id, 11u);
  ImmunePlusDog d;
  const Decision dec = d.decide(o, {peer_signal(o, 1, peer_m, 11)});
  EXPECT_NE(dec.target_sheep_id, 11u);
  EXPECT_NE(dec.target_sheep_id, kNoSheep);
}

// Tests that a group larger than sheep_per_dog admits a second dog, and that the two dogs then
// drive different members (their lateral slices).
TEST(ImmunePlusDog, TwoDogsOnALargeGroupDriveDifferentSlices) {
  Observation o = scene(2, {-1.0, 0.5});
  for (std::uint32_t k = 0; k < 8; ++k) o.sheep.push_back({11 + k, {-0.3, -0.5 + 0.12 * k}});
  const Eigen::Vector2d peer_m(-1.0, -0.6);
  o.dogs = {{1, peer_m}};
  const auto groups = group_sheep(o, ImmunePlusParams{}.group_link_m);
  ASSERT_EQ(groups.size(), 1u);
  const auto id = static_cast<std::int32_t>(groups[0].rear_id);
  ImmunePlusDog d2;
  const Decision mine = d2.decide(o, {peer_signal(o, 1, peer_m, id)});
  ASSERT_NE(mine.target_sheep_id, kNoSheep);
  Observation po = o;
  po.self_id = 1;
  po.position_m = peer_m;
  po.dogs = {{2, o.position_m}};
  ImmunePlusDog d1;
  const Decision theirs = d1.decide(po, {peer_signal(po, 2, o.position_m, id)});
  ASSERT_NE(theirs.target_sheep_id, kNoSheep);
  EXPECT_NE(mine.target_sheep_id, theirs.target_sheep_id);
}

// The dog's target at the first and the last of 100 ticks (2 s) in which nothing moves: it
// stands at (-0.7, 0), sheep 11 nearer at (-0.4, 0), sheep 12 at (-0.4, -0.7).
std::pair<std::uint32_t, std::uint32_t> first_and_last_target_standing(ImmunePlusDog* d) {
  Observation o = scene(1, {-0.7, 0.0});
  o.sheep = {{11, {-0.4, 0.0}}, {12, {-0.4, -0.7}}};
  std::uint32_t first = kNoSheep, last = kNoSheep;
  for (int k = 0; k < 100; ++k) {
    o.tick = static_cast<std::uint64_t>(k);
    o.time_s = 0.02 * k;
    last = d->decide(o, {}).target_sheep_id;
    if (k == 0) first = last;
  }
  return {first, last};
}

// Tests that an antigen on which the dog makes no progress for stall_window_s dies off: the
// dog turns to another antigen although the first is still the nearer.
TEST(ImmunePlusDog, StalledAntigenIsExhausted) {
  ImmunePlusParams p;
  p.stall_window_s = 1.0;
  ImmunePlusDog d(p);
  const auto [first, last] = first_and_last_target_standing(&d);
  EXPECT_EQ(first, 11u);
  EXPECT_EQ(last, 12u);
}

// Tests that a stalled scene is answered through the network (issue 27): a dog at its driving
// point behind a sheep pinned to a wall, which never moves, holds it for standstill_s; then
// its dying antibody releases the antigen (it expresses none) and the peer it suppressed takes
// the sheep. Before, the exhausted antigen, the only one, stayed chosen and both dogs stood.
TEST(ImmunePlusDog, StalledDogReleasesTheAntigenToThePeerItSuppressed) {
  ImmunePlusDog d1, d2;
  Observation o1 = scene(1, {0.0, 0.0});
  o1.sheep = {{11, {0.0, 0.86}}};  // flush with the north wall
  o1.position_m = d1.driving_point(o1, o1.sheep[0].position_m);
  Observation o2 = o1;
  o2.self_id = 2;
  o2.position_m = {-0.5, 0.0};
  o1.dogs = {{2, o2.position_m}};
  o2.dogs = {{1, o1.position_m}};
  std::vector<PeerSignal> to1, to2;
  double released_s = -1.0;
  for (int k = 0; k < 400 && released_s < 0.0; ++k) {
    o1.tick = o2.tick = static_cast<std::uint64_t>(k);
    o1.time_s = o2.time_s = 0.02 * k;
    const Decision a = d1.decide(o1, to1), b = d2.decide(o2, to2);
    if (k == 50) {
      EXPECT_EQ(a.target_sheep_id, 11u);
      EXPECT_EQ(b.target_sheep_id, kNoSheep);  // suppressed by the better placed dog 1
    }
    if (a.target_sheep_id == kNoSheep && b.target_sheep_id == 11u) released_s = o1.time_s;
    to1 = {b.signals.at(0)};
    to2 = {a.signals.at(0)};
  }
  EXPECT_GE(released_s, ImmunePlusParams{}.standstill_s);
  EXPECT_LT(released_s, ImmunePlusParams{}.standstill_s + 0.5);
}

// Tests that a dog alone keeps its exhausted antigen: no peer waits for it, and standing aside
// would only idle (the one-dog cells lost episodes that way).
TEST(ImmunePlusDog, StalledDogAloneKeepsItsSheep) {
  ImmunePlusDog d;
  Observation o = scene(1, {0.0, 0.0});
  o.sheep = {{11, {0.0, 0.86}}};
  o.position_m = d.driving_point(o, o.sheep[0].position_m);
  for (int k = 0; k < 400; ++k) {
    o.tick = static_cast<std::uint64_t>(k);
    o.time_s = 0.02 * k;
    ASSERT_EQ(d.decide(o, {}).target_sheep_id, 11u) << "at " << o.time_s << " s";
  }
}

// The dog's velocity 1.0 s and 2.0 s into a scene in which it stands at its driving point
// behind a sheep 4 cm from the north wall and neither moves (a jammed square sheep).
std::pair<Eigen::Vector2d, Eigen::Vector2d> velocities_at_a_jammed_sheep(ImmunePlusDog* d) {
  Observation o = scene(1, {0.0, 0.0});
  o.sheep = {{11, {0.0, 0.86}}};
  o.position_m = d->driving_point(o, o.sheep[0].position_m);
  Eigen::Vector2d at_1s = Eigen::Vector2d::Zero(), at_2s = at_1s;
  for (int k = 0; k <= 100; ++k) {
    o.tick = static_cast<std::uint64_t>(k);
    o.time_s = 0.02 * k;
    const Eigen::Vector2d v = d->decide(o, {}).velocity_mps;
    if (k == 50) at_1s = v;
    if (k == 100) at_2s = v;
  }
  return {at_1s, at_2s};
}

// Tests that a failed response to a sheep at a wall is answered by a mutated antibody: once
// the antigen is exhausted (standstill_s, 1.5 s) the dog drives from a point turned 90 degrees
// round the sheep, as it keeps the only antigen; without mutation it stood where it failed
// (a square sheep that cannot turn there stayed jammed for the rest of the episode).
TEST(ImmunePlusDog, FailedResponseAtAWallMutatesTheDrivingPoint) {
  ImmunePlusDog d;
  const auto [before, after] = velocities_at_a_jammed_sheep(&d);
  EXPECT_LT(before.norm(), 0.05);
  EXPECT_GT(after.norm(), 0.1);
  ImmunePlusParams p;
  p.mutate_failed_responses = false;
  ImmunePlusDog unmutated(p);
  const auto [still_before, still_after] = velocities_at_a_jammed_sheep(&unmutated);
  EXPECT_LT(still_after.norm(), 0.05);
}

// Tests that a dog standing still while its sheep does not move gives the antigen up after
// standstill_s, well before stall_window_s without progress would: it turns to the other sheep.
TEST(ImmunePlusDog, StandingDogAndSheepExhaustTheAntigenEarly) {
  ImmunePlusDog d;
  // 2 s: past standstill_s (1.5 s), short of stall_window_s.
  const auto [first, last] = first_and_last_target_standing(&d);
  EXPECT_EQ(first, 11u);
  EXPECT_EQ(last, 12u);
  ASSERT_GT(ImmunePlusParams{}.stall_window_s, 2.0);
}

// The dog's targets over 5 s in which it walks towards sheep 11 (from 1.0 m to 0.5 m away,
// never within engage_radius_m) and no sheep moves; sheep 12 is farther.
// The dog's target each tick of `ticks` (50 Hz) in the scene `o`, standing where dog_at(t_s)
// says; no sheep moves.
template <typename Path>
std::vector<std::uint32_t> targets_along(ImmunePlusDog* d, Observation o, int ticks, Path dog_at) {
  std::vector<std::uint32_t> targets;
  for (int k = 0; k < ticks; ++k) {
    o.tick = static_cast<std::uint64_t>(k);
    o.time_s = 0.02 * k;
    o.position_m = dog_at(o.time_s);
    targets.push_back(d->decide(o, {}).target_sheep_id);
  }
  return targets;
}

std::vector<std::uint32_t> targets_walking_to_a_far_sheep(ImmunePlusDog* d) {
  Observation o = scene(1, {1.0, -0.5});
  o.sheep = {{11, {0.0, -0.5}}, {12, {-0.6, 0.6}}};
  return targets_along(d, o, 250,
                       [](double t_s) { return Eigen::Vector2d(1.0 - 0.1 * t_s, -0.5); });
}

// Tests that the no-progress window counts only once the dog is within engage_radius_m of its
// sheep: on its way to a far sheep it keeps it past stall_window_s; counted from the start
// (engage_radius_m large) the antigen died off on the way and the dog turned to the other
// sheep, and a lone dog ran between two sheep for the rest of the episode (issue 27).
TEST(ImmunePlusDog, NoProgressCountsOnlyOnceTheDogIsNearItsSheep) {
  ImmunePlusDog d;
  const auto near_rule = targets_walking_to_a_far_sheep(&d);
  ASSERT_EQ(near_rule.front(), 11u);
  for (std::size_t k = 0; k < near_rule.size(); ++k) ASSERT_EQ(near_rule[k], 11u) << "tick " << k;
  ImmunePlusParams p;
  p.engage_radius_m = 100.0;
  ImmunePlusDog counted_from_start(p);
  const auto from_start = targets_walking_to_a_far_sheep(&counted_from_start);
  EXPECT_EQ(from_start.front(), 11u);
  EXPECT_EQ(from_start.back(), 12u);
}

// The dog's targets over 10 s in which it swings to and fro on an arc 0.6 m from sheep 11
// (outside engage_radius_m, never nearer: held on its way there), no sheep moving.
std::vector<std::uint32_t> targets_held_off_a_sheep(ImmunePlusDog* d) {
  Observation o = scene(1, {0.6, -0.3});
  o.sheep = {{11, {0.0, -0.3}}, {12, {-0.9, 0.7}}};
  const Eigen::Vector2d sheep_m = o.sheep[0].position_m;
  return targets_along(d, o, 500, [sheep_m](double t_s) {
    const double a_rad = 0.5 * std::sin(M_PI * t_s);  // 2 s to and fro, 0.3 m/s at most
    return Eigen::Vector2d(sheep_m + 0.6 * Eigen::Vector2d(std::cos(a_rad), std::sin(a_rad)));
  });
}

// Tests that a dog that comes no nearer its sheep for reach_window_s on its way there has
// failed on that way: its antigen dies off and it turns to the other sheep. Off, it kept the
// first for good (gen 3/5 seed 213: a dog circled 0.47 m off its sheep for 110 s, its way
// round the sheep and its way round the zone undoing each other, while two peers waited).
TEST(ImmunePlusDog, DogHeldOnItsWayGivesTheAntigenUp) {
  ImmunePlusDog d;
  const auto held = targets_held_off_a_sheep(&d);
  ASSERT_EQ(held.front(), 11u);
  const double window_s = ImmunePlusParams{}.reach_window_s;
  const std::size_t last_kept = static_cast<std::size_t>(window_s / 0.02) - 1;
  for (std::size_t k = 0; k <= last_kept; ++k) ASSERT_EQ(held[k], 11u) << "tick " << k;
  EXPECT_EQ(held.back(), 12u);
  ImmunePlusParams p;
  p.reach_window_s = 0.0;
  ImmunePlusDog off(p);
  const auto kept = targets_held_off_a_sheep(&off);
  for (std::size_t k = 0; k < kept.size(); ++k) ASSERT_EQ(kept[k], 11u) << "tick " << k;
}

// Tests that a sheep at the wall beside the zone, where the zone's edge is 5 cm from the wall
// and no dog fits between them, is driven along the wall to the gap's nearer end (the dog
// stands on the other side of it along the wall), and that one beyond the gap's end is
// driven as before (gap_open_m 0). Before, dogs pushed such sheep to and fro along the wall
// (docs/immune_model.md 11.14).
TEST(ImmunePlusDog, SheepInTheGapBesideTheZoneIsDrivenOutAlongTheWall) {
  Observation o = scene(1, {0.0, 0.0});
  o.arena.bounds = {-1.1, 1.1, -0.9, 0.9};
  o.arena.safety_zone.x_m = 0.8;  // the east edge at 1.05 m, the wall at 1.1 m
  o.arena.safety_zone.y_m = 0.0;
  ImmunePlusParams off_params;
  off_params.gap_open_m = 0.0;
  const ImmunePlusDog dog, off(off_params);
  for (const double y : {0.05, -0.05}) {
    const Eigen::Vector2d sheep(1.06, y);
    o.sheep = {{11, sheep}};
    const Eigen::Vector2d p = dog.driving_point(o, sheep);
    // Behind the sheep along the wall, so its flight (into the wall, then along it) runs away
    // from the zone's nearest point to the wall, at y = 0.
    EXPECT_LT((p.y() - y) * y, 0.0) << "sheep at y " << y << ", dog at " << p.transpose()
                                    << ", before " << off.driving_point(o, sheep).transpose();
  }
  const Eigen::Vector2d beyond(1.06, 0.35);  // past the gap's end (0.23 m from the centre)
  o.sheep = {{11, beyond}};
  EXPECT_EQ(dog.driving_point(o, beyond), off.driving_point(o, beyond));
}

// Tests that an obstacle (a failed dog among them, issue 27 item 6) repels the driving dog as
// the paper's field has it: beside one, the dog's velocity turns away from it; before, the dog
// ignored a failed peer, drove into its body and stood there.
TEST(ImmunePlusDog, FailedDogRepelsTheDrivingDog) {
  Observation o = scene(1, {-0.6, -0.3});
  o.sheep = {{11, {0.0, 0.0}}};
  ImmunePlusDog free_dog, blocked_dog;
  const Eigen::Vector2d free_v = free_dog.decide(o, {}).velocity_mps;
  const Eigen::Vector2d wreck_m = o.position_m + 0.09 * free_v.normalized();
  o.failed_robots = {{wreck_m.x(), wreck_m.y(), 0.0375}};
  const Eigen::Vector2d v = blocked_dog.decide(o, {}).velocity_mps;
  EXPECT_GT((v - free_v).dot(o.position_m - wreck_m), 0.05);
}

// Tests that a dog whose straight way to its driving point passes a failed robot heads round
// it by the tangent (issue 27 item 6): it turns well off the straight line, where before it
// drove at the goal beyond the robot and stood where the robot's repulsion balanced it.
TEST(ImmunePlusDog, DogGoesRoundAFailedRobotOnItsWay) {
  Observation o = scene(1, {-0.4, 0.0});
  o.sheep = {{11, {0.2, 0.0}}};
  ImmunePlusDog free_dog, blocked_dog;
  const Eigen::Vector2d free_v = free_dog.decide(o, {}).velocity_mps;
  ASSERT_GT(free_v.x(), 0.0);
  ASSERT_GT(free_v.y() / free_v.norm(), -0.2);  // nearly straight along +x
  o.failed_robots = {{-0.2, 0.0, 0.0375}};
  const Eigen::Vector2d v = blocked_dog.decide(o, {}).velocity_mps;
  EXPECT_GT(v.x(), 0.0);
  EXPECT_LT(v.y() / v.norm(), -0.4);  // round it, on the side of the goal (below the line)
}

// Tests that a dog going round a failed robot keeps the side it took while its goal stays
// nearly straight behind the robot: chosen afresh each tick, a goal crossing the line flipped
// the side and the dog stood turning beside the wreck (dog_failure: 18 of 100 episodes stalled
// over 5 s); a goal clearly to the other side still changes it.
TEST(ImmunePlusDog, DogGoingRoundAFailedRobotKeepsItsSide) {
  const auto heading_y = [](ImmunePlusDog& dog, double sheep_y, std::uint64_t tick) {
    Observation o = scene(1, {-0.4, 0.0});
    o.arena.safety_zone.y_m = 0.0;  // straight ahead: the goal lies on the line when y is 0
    o.tick = tick;
    o.time_s = 0.02 * static_cast<double>(tick);
    o.sheep = {{11, {0.2, sheep_y}}};
    o.failed_robots = {{-0.2, 0.0, 0.0375}};
    const Eigen::Vector2d v = dog.decide(o, {}).velocity_mps;
    return v.y() / v.norm();
  };
  ImmunePlusDog kept;
  const double first = heading_y(kept, -0.01, 10);
  ASSERT_GT(std::abs(first), 0.4);
  EXPECT_GT(heading_y(kept, 0.01, 11) * first, 0.0);  // the goal crossed the line: same side
  EXPECT_LT(heading_y(kept, 0.3, 12) * first, 0.0);   // clearly the other side: it changes
  ImmunePlusParams afresh;
  afresh.detour_hysteresis_rad = 0.0;
  ImmunePlusDog flipping(afresh);
  const double before = heading_y(flipping, -0.01, 10);
  EXPECT_LT(heading_y(flipping, 0.01, 11) * before, 0.0);
}

// Tests that a sheep whose way to the zone centre is blocked by a penned sheep is aimed past
// it: the dog's drive leaves the straight sheep-to-centre line.
TEST(ImmunePlusDog, PennedSheepOnTheWayMoveTheAim) {
  Observation o = scene(1, {0.8, -0.2});
  o.sheep = {{11, {0.8, 0.15}}};
  ImmunePlusDog free_way;
  const Decision straight = free_way.decide(o, {});
  ASSERT_EQ(straight.target_sheep_id, 11u);
  EXPECT_NEAR(straight.velocity_mps.x(), 0.0, 1e-9);
  o.sheep.push_back({12, {0.8, 0.3}});  // in the zone, on the line
  ImmunePlusDog blocked;
  const Decision round = blocked.decide(o, {});
  ASSERT_EQ(round.target_sheep_id, 11u);
  EXPECT_GT(std::abs(round.velocity_mps.x()), 0.02);
}

// Tests that a dog in front of its sheep (between it and the zone) goes round it outside its
// flight range, on the shorter side, instead of heading through it for the driving point.
TEST(ImmunePlusDog, DogInFrontGoesRoundTheSheep) {
  // Zone at (0.8, 0.5); sheep at (0, 0); the driving point is behind it, towards (-0.08, -0.05).
  Observation o = scene(1, {0.3, 0.25});  // in front, a little to the zone line's left
  o.sheep = {{11, {0.0, 0.0}}};
  ImmunePlusDog dog;
  const Decision d = dog.decide(o, {});
  ASSERT_EQ(d.target_sheep_id, 11u);
  // Straight for the driving point would go down-left through the sheep; round it goes away
  // across its front, at its flight range.
  const Eigen::Vector2d to_sheep = (o.sheep[0].position_m - o.position_m).normalized();
  EXPECT_LT(d.velocity_mps.normalized().dot(to_sheep), 0.75);  // > 40 deg off the sheep
  ImmunePlusParams straight_in;
  straight_in.approach_radius_m = 0.0;
  ImmunePlusDog old(straight_in);
  EXPECT_GT(old.decide(o, {}).velocity_mps.normalized().dot(to_sheep), 0.9);
  // A dog already behind the sheep comes straight in.
  Observation behind = scene(1, {-0.3, -0.2});
  behind.sheep = o.sheep;
  ImmunePlusDog dog2;
  const Eigen::Vector2d v = dog2.decide(behind, {}).velocity_mps;
  EXPECT_GT(v.normalized().dot((o.sheep[0].position_m - behind.position_m).normalized()), 0.9);
}

// Tests that near walls the driving point is where the sheep's flight, sliding along a wall
// or bolting out of a corner as PaperSheep's does, points best at the zone: for a sheep in the
// south-west corner with the zone to the north-east, a point the dog fits in, clear of the
// sheep, from which the sheep goes east; the ideal point clamped to the walls lay inside it.
TEST(ImmunePlusDog, SheepInACornerIsDrivenOutAlongAWall) {
  Observation o = scene(1, {0.0, 0.0});
  o.arena.safety_zone.x_m = 0.0;
  o.arena.safety_zone.y_m = 0.0;
  const Eigen::Vector2d sheep(-1.01, -0.85);  // 9 cm from the west wall, 5 from the south
  o.sheep = {{11, sheep}};
  ImmunePlusDog dog;
  const Eigen::Vector2d p = dog.driving_point(o, sheep);
  const double m = dog.params().wall_clearance_m;
  EXPECT_GT(m, 0.053);  // a 7.5 cm square robot turns freely this far from a wall
  EXPECT_GE(p.x(), o.arena.bounds.x_min_m + m - 1e-9);
  EXPECT_GE(p.y(), o.arena.bounds.y_min_m + m - 1e-9);
  EXPECT_GT((p - sheep).norm(), 0.09);
  Eigen::Vector2d flight, bolt = Eigen::Vector2d::Zero();
  if (!slide_along_walls((sheep - p).normalized(), sheep, p, o.arena.bounds, 0.1, &flight, &bolt)) {
    flight = bolt;
  }
  EXPECT_GT(flight.x(), 0.2) << "driving point " << p.transpose() << " flight "
                             << flight.transpose();
  EXPECT_GE(flight.y(), 0.0);
}

// Tests that a dog nearer a wall than wall_escape_m gets off it first (a square robot there
// cannot turn on the spot): facing it, it backs away; beside it, it arcs off along it; facing
// away, it goes on where it was going.
TEST(ImmunePlusDog, DogFacingAWallAtContactBacksAway) {
  Observation o = scene(1, {1.064, -0.45});  // 3.6 cm from the east wall at 1.1: in contact
  o.sheep = {{11, {1.05, -0.07}}};
  o.yaw_rad = 0.4;  // facing the wall
  ImmunePlusDog dog;
  const Decision d = dog.decide(o, {});
  EXPECT_LT(d.velocity_mps.x(), 0.0);
  EXPECT_NEAR(d.velocity_mps.y(), 0.0, 1e-9);
  o.yaw_rad = M_PI;  // facing away: it drives on
  ImmunePlusDog dog2;
  EXPECT_GT(std::abs(dog2.decide(o, {}).velocity_mps.y()), 0.05);
  o.yaw_rad = M_PI_2;  // flush beside it: it drives on along the wall, arcing off it
  ImmunePlusDog dog3;
  const Eigen::Vector2d v = dog3.decide(o, {}).velocity_mps;
  EXPECT_GT(v.y(), 0.1);
  EXPECT_LT(v.x(), -0.05);
}

// Distance from `p` to the ray from `from` along `v` (the way the dog heads).
double ray_distance(const Eigen::Vector2d& from, const Eigen::Vector2d& v,
                    const Eigen::Vector2d& p) {
  const Eigen::Vector2d u = v.normalized();
  const double t = std::max(0.0, (p - from).dot(u));
  return (from + t * u - p).norm();
}

// Tests that a dog whose way to its sheep crosses the zone while sheep are penned there goes
// round the zone, outside the penned sheep's flight range (0.35 m), where the dog without the
// detour would run through it and scare them out again.
TEST(ImmunePlusDog, PassingDogGoesRoundThePen) {
  Observation o = scene(1, {-0.7, 0.0});
  o.arena.safety_zone.x_m = 0.0;
  o.arena.safety_zone.y_m = 0.0;
  o.sheep = {{11, {0.75, 0.05}}, {12, {0.05, 0.0}}};  // 12 is penned
  ImmunePlusDog dog;
  const Decision d = dog.decide(o, {});
  ASSERT_EQ(d.target_sheep_id, 11u);
  EXPECT_GT(ray_distance(o.position_m, d.velocity_mps, o.sheep[1].position_m), 0.35);
  ImmunePlusParams through;
  through.pen_clearance_m = 0.0;
  ImmunePlusDog old(through);
  EXPECT_LT(ray_distance(o.position_m, old.decide(o, {}).velocity_mps, o.sheep[1].position_m),
            0.35);
  // With nothing penned there is nothing to scare: the dog takes the straight way.
  o.sheep.pop_back();
  ImmunePlusDog dog2;
  const Eigen::Vector2d v = dog2.decide(o, {}).velocity_mps;
  ImmunePlusDog old2(through);
  EXPECT_GT(v.normalized().dot(old2.decide(o, {}).velocity_mps.normalized()), 0.999);
}

// Tests that a dog whose way to a sheep on the zone's far edge crosses the zone goes round it
// (the wider pen detour leaves that way alone: the sheep's driving point lies inside the pen),
// and that a dog inside the zone heads out of it before going on; without pen_keep_out_m both
// run through the penned sheep. A dog crossing the zone so scared a penned flock of 50 out in
// scaled 6/50 seed 71 (46 sheep in at 356 s, 16 at 366 s).
TEST(ImmunePlusDog, DogGoesRoundTheZoneToASheepOnItsFarEdge) {
  // A scaled cell's zone (0.6 m), wider than the way round a sheep (approach_radius_m 0.35 m).
  Observation o = scene(1, {-1.2, 0.0});
  o.arena.bounds = {-3.0, 3.0, -2.0, 2.0};
  o.arena.safety_zone = {0.0, 0.0, 0.6};
  o.sheep = {{11, {0.65, 0.02}}, {12, {0.05, 0.0}}};  // 12 is penned, 11 5 cm outside
  ImmunePlusParams keep_out;
  keep_out.pen_keep_out_m = 0.05;
  ImmunePlusParams through = keep_out;
  through.pen_keep_out_m = 0.0;
  const Eigen::Vector2d centre(0.0, 0.0);
  ImmunePlusDog dog(keep_out), old(through);
  const Decision d = dog.decide(o, {});
  ASSERT_EQ(d.target_sheep_id, 11u);
  EXPECT_GT(ray_distance(o.position_m, d.velocity_mps, centre), 0.6);
  EXPECT_LT(ray_distance(o.position_m, old.decide(o, {}).velocity_mps, centre), 0.4);

  o.position_m = {0.0, -0.3};  // inside the zone, the sheep due north beyond it
  o.sheep = {{11, {0.0, 0.65}}, {12, {-0.1, 0.1}}};
  ImmunePlusDog inside(keep_out), inside_old(through);
  const Decision out = inside.decide(o, {});
  ASSERT_EQ(out.target_sheep_id, 11u);
  EXPECT_GT(out.velocity_mps.dot(o.position_m - centre), 0.0);  // outwards first
  EXPECT_LT(inside_old.decide(o, {}).velocity_mps.dot(o.position_m - centre), 0.0);
}

// Tests that a dog standing at the zone's edge, inside the keep-out circle, whose way leads out
// to its sheep takes it, tick after tick: detoured, it turned from one side to the other each
// tick and stood (scaled 6/50 seed 15, 27 s).
TEST(ImmunePlusDog, DogAtTheZonesEdgeLeavesItForASheepOutside) {
  Observation o = scene(1, {0.6, 0.0});
  o.arena.bounds = {-3.0, 3.0, -2.0, 2.0};
  o.arena.safety_zone = {0.0, 0.0, 0.6};
  o.sheep = {{11, {0.7, 0.4}}, {12, {0.0, 0.05}}};  // 12 is penned
  ImmunePlusDog dog;
  ASSERT_GT(dog.params().pen_keep_out_m, 0.0);
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  for (int tick = 0; tick < 5; ++tick) {
    o.tick = 10 + tick;
    const Decision d = dog.decide(o, {});
    ASSERT_EQ(d.target_sheep_id, 11u);
    ASSERT_GT(d.velocity_mps.norm(), 0.05) << "tick " << tick;
    EXPECT_GT(d.velocity_mps.dot(o.position_m), 0.0) << "tick " << tick;  // not into the zone
    if (tick > 0) {
      EXPECT_GT(d.velocity_mps.normalized().dot(previous.normalized()), 0.8) << "tick " << tick;
    }
    previous = d.velocity_mps;
    o.position_m += 0.02 * d.velocity_mps;  // one 20 ms control step
  }
}

// Tests that a dog no antigen admits moves out of the flight range of penned sheep too (one
// waiting beside the zone scared them out), and stands where none is near.
TEST(ImmunePlusDog, WaitingDogKeepsOutOfThePensRange) {
  Observation o = scene(2, {0.8, 0.22});  // 3 cm outside the zone, 0.28 m from a penned sheep
  o.sheep = {{11, {0.0, 0.0}}, {12, {0.8, 0.5}}};
  const Eigen::Vector2d near(-0.15, -0.1);  // a better placed peer right behind sheep 11
  o.dogs = {{1, near}};
  ImmunePlusDog dog;
  const Decision d = dog.decide(o, {peer_signal(o, 1, near, 11)});
  ASSERT_EQ(d.target_sheep_id, kNoSheep);
  EXPECT_LT(d.velocity_mps.y(), -0.1);  // away from the penned sheep
  ImmunePlusParams old_params;
  old_params.wait_clear_of_pen = false;
  ImmunePlusDog old(old_params);
  EXPECT_LT(old.decide(o, {peer_signal(o, 1, near, 11)}).velocity_mps.norm(), 1e-9);
  o.position_m = {0.8, -0.3};  // 0.8 m from the penned sheep: it stands
  ImmunePlusDog dog2;
  EXPECT_LT(dog2.decide(o, {peer_signal(o, 1, near, 11)}).velocity_mps.norm(), 1e-9);
}

// Tests that with the response memory on but empty (a fresh memory) the dog decides exactly as
// without it, tick by tick, while it records how its first response ended (exhausted: failed).
TEST(ImmunePlusDog, FreshResponseMemoryChangesNothingAndRecords) {
  ImmunePlusParams on;
  on.response_memory.enabled = true;
  ImmunePlusDog plain, remembering(on);
  EXPECT_EQ(plain.memory_base(), nullptr);
  ASSERT_EQ(remembering.memory_base(), &remembering.response_memory());
  Observation o = scene(1, {-0.7, 0.0});
  o.sheep = {{11, {-0.4, 0.0}}, {12, {-0.4, -0.7}}};
  const ResponseSituation first =
      ResponseMemory::situation(o, o.position_m, o.sheep[0].position_m, 1);
  for (int k = 0; k < 100; ++k) {
    o.tick = static_cast<std::uint64_t>(k);
    o.time_s = 0.02 * k;
    const Decision a = plain.decide(o, {}), b = remembering.decide(o, {});
    ASSERT_EQ(a.target_sheep_id, b.target_sheep_id) << k;
    ASSERT_EQ(a.velocity_mps, b.velocity_mps) << k;
    ASSERT_EQ(a.signals.at(0).concentrations, b.signals.at(0).concentrations) << k;
  }
  ASSERT_TRUE(remembering.response_memory().find(first));
  EXPECT_EQ(remembering.response_memory().find(first)->failed, 1u);
  EXPECT_EQ(remembering.response_memory().hits(), 0u);
}

// Tests that a carried memory changes a decision: the dog that, fresh, takes up the nearer
// sheep 11 first, takes up sheep 12 once it has loaded a file in which responses begun in 11's
// situation failed and those in 12's worked (the secondary response), and counts the change.
TEST(ImmunePlusDog, CarriedResponseMemoryChangesTheChoice) {
  ImmunePlusParams on;
  on.response_memory.enabled = true;
  Observation o = scene(1, {-0.7, 0.0});
  o.sheep = {{11, {-0.4, 0.0}}, {12, {-0.4, -0.7}}};
  ImmunePlusDog fresh(on);
  EXPECT_EQ(fresh.decide(o, {}).target_sheep_id, 11u);

  ResponseMemory earlier;
  Observation penned = o;
  penned.sheep = {{12, centre_of(o.arena.safety_zone)}};
  for (int k = 0; k < 10; ++k) {
    earlier.begin(ResponseMemory::situation(o, o.position_m, o.sheep[0].position_m, 1), 11, 1.0);
    earlier.exhausted(11);
    earlier.begin(ResponseMemory::situation(o, o.position_m, o.sheep[1].position_m, 1), 12, 1.0);
    earlier.observe(penned);
  }
  const std::string path = ::testing::TempDir() + "/immune_plus_carried_" +
                           std::to_string(reinterpret_cast<std::uintptr_t>(&o)) + ".memory";
  earlier.save(path);
  ImmunePlusDog carried(on);
  carried.memory_base()->load(path);
  std::remove(path.c_str());
  EXPECT_EQ(carried.decide(o, {}).target_sheep_id, 12u);
  EXPECT_EQ(carried.response_memory().hits(), 1u);  // 11's situation; 12's is not lowered
  EXPECT_EQ(carried.response_memory().counters().at("decisions_changed"), 1u);
}

// Tests that the registry builds immune_plus and rejects an unknown parameter by name.
TEST(ImmunePlusDog, RegisteredWithCheckedParameters) {
  EXPECT_EQ(make_dog_strategy("immune_plus")->name(), "immune_plus");
  EXPECT_THROW(make_dog_strategy("immune_plus", {{"no_such_key", 1.0}}), ParameterError);
  EXPECT_THROW(make_dog_strategy("immune_plus", {{"sheep_per_dog", 0.0}}), ParameterError);
}

}  // namespace
}  // namespace immune_core
