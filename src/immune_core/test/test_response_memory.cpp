// The response memory of immune_plus: situations in the wall's and zone's frame, evidence of
// how responses ended, the shift of K_i it gives from the next episode on, and its file.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "immune_core/response_memory.hpp"

namespace immune_core {
namespace {

// The default MiroSot field (2.2 m x 1.8 m) with the zone at `zone`.
Observation field(const Eigen::Vector2d& zone) {
  Observation o;
  o.arena.safety_zone.x_m = zone.x();
  o.arena.safety_zone.y_m = zone.y();
  o.arena.safety_zone.radius_m = 0.25;
  return o;
}

std::string temp_file(const std::string& name) {
  return ::testing::TempDir() + "/response_memory_" + std::to_string(::getpid()) + "_" + name;
}

ResponseSituation key(std::initializer_list<int> bands) {
  ResponseSituation s;
  std::size_t k = 0;
  for (int b : bands) s.bands[k++] = static_cast<std::int8_t>(b);
  return s;
}

// `worked` and `failed` judged responses in `s`, through the response API.
void record(ResponseMemory* m, const ResponseSituation& s, int worked, int failed) {
  Observation o = field({0.8, 0.5});
  for (int k = 0; k < worked; ++k) {
    m->begin(s, 11, 1.0);
    o.sheep = {{11, {0.8, 0.5}}};  // in the zone
    m->observe(o);
  }
  for (int k = 0; k < failed; ++k) {
    m->begin(s, 11, 1.0);
    m->exhausted(11);
  }
}

// Tests that the bands read the scene as documented: a sheep 4 cm off the west wall with the
// zone straight east, the dog behind it and near, is (0, 0, 0, 2, 0, 0, 0); the dog in front
// and far is dog_bearing 3, dog_band 1; a group of five is group_band 2.
TEST(ResponseMemory, SituationBandsReadTheScene) {
  const Observation o = field({0.0, 0.0});
  const Eigen::Vector2d sheep(-1.06, 0.0);
  EXPECT_EQ(ResponseMemory::situation(o, {-1.08, 0.0}, sheep, 1).bands,
            key({0, 0, 0, 2, 0, 0, 0}).bands);
  EXPECT_EQ(ResponseMemory::situation(o, {-0.5, 0.0}, sheep, 5).bands,
            key({0, 0, 0, 2, 2, 3, 1}).bands);
  // Zone along the wall (90 deg from its normal) and a flank on the wall's side is 2, off it 1.
  const Observation along = field({-0.8, 0.6});
  const Eigen::Vector2d at_wall(-1.02, -0.3);
  const ResponseSituation flank_wall = ResponseMemory::situation(along, {-1.07, -0.29}, at_wall, 1);
  EXPECT_EQ(flank_wall.bands[0], 1);  // 8 cm off the wall
  EXPECT_EQ(flank_wall.bands[2], 1);  // the zone 76 deg from the wall's normal
  EXPECT_EQ(flank_wall.bands[5], 2);
  EXPECT_EQ(ResponseMemory::situation(along, {-0.9, -0.33}, at_wall, 1).bands[5], 1);
}

// Tests that the same scene at another wall, turned or mirrored, is one key (so evidence
// carries from one layout of the suite to the next), and that the open field has no wall fields.
TEST(ResponseMemory, SameSceneAtAnotherWallIsOneKey) {
  // West wall, zone to the east-north-east; mirrored at the east wall; turned to the north.
  // The sheep 12 cm off the wall, the zone 0.58 m off it and 0.2 m along, the dog behind.
  const ResponseSituation west =
      ResponseMemory::situation(field({-0.4, 0.2}), {-1.04, -0.05}, {-0.98, 0.0}, 2);
  const ResponseSituation east =
      ResponseMemory::situation(field({0.4, 0.2}), {1.04, -0.05}, {0.98, 0.0}, 2);
  const ResponseSituation north =
      ResponseMemory::situation(field({0.2, 0.2}), {-0.05, 0.84}, {0.0, 0.78}, 2);
  EXPECT_EQ(west.bands, key({2, 0, 0, 1, 1, 0, 0}).bands);
  EXPECT_EQ(west, east);
  EXPECT_EQ(west, north);
  const ResponseSituation open =
      ResponseMemory::situation(field({0.5, 0.3}), {-0.3, 0.0}, {0.0, 0.0}, 1);
  EXPECT_EQ(open.bands[0], 3);
  EXPECT_EQ(open.bands[1], 0);
  EXPECT_EQ(open.bands[2], 0);
  // A corner: the sheep 5 cm from the west wall and 15 cm from the south one.
  EXPECT_EQ(ResponseMemory::situation(field({0.0, 0.0}), {-0.9, -0.6}, {-1.05, -0.75}, 1).bands[1],
            1);
}

// Tests that a response ends as documented: its sheep in the zone worked; exhaustion failed;
// left after progress_m of progress worked; left without, or replaced by another, tells nothing.
TEST(ResponseMemory, ResponsesAreJudgedByHowTheyEnd) {
  ResponseMemory m;
  const ResponseSituation s = key({0, 0, 0, 2, 0, 0, 0});
  Observation o = field({0.8, 0.5});
  m.begin(s, 11, 1.0);
  o.sheep = {{11, {0.8, 0.5}}};
  m.observe(o);
  ASSERT_TRUE(m.find(s));
  EXPECT_EQ(m.find(s)->worked, 1u);

  m.begin(s, 12, 1.0);
  m.exhausted(13);  // another sheep's antigen: not this response
  m.exhausted(12);
  EXPECT_EQ(m.find(s)->failed, 1u);

  m.begin(s, 11, 1.0);
  o.sheep = {{11, {0.8 - 0.93, 0.5}}};  // 7 cm nearer: short of progress_m
  m.observe(o);
  m.begin(key({1, 0, 0, 2, 0, 0, 0}), 12, 1.0);  // replaced: no evidence
  EXPECT_EQ(m.find(s)->worked + m.find(s)->failed, 2u);
  o.sheep = {{12, {0.8 - 0.85, 0.5}}};  // 15 cm nearer
  m.observe(o);
  m.leave();
  EXPECT_EQ(m.find(key({1, 0, 0, 2, 0, 0, 0}))->worked, 1u);
  EXPECT_EQ(m.counters().at("responses_worked"), 2u);
  EXPECT_EQ(m.counters().at("responses_failed"), 1u);
}

// Tests that evidence of the running episode shifts nothing until it is consolidated (at the
// episode's end, or loaded from its file): an empty memory leaves today's decisions alone.
TEST(ResponseMemory, EvidenceCountsFromTheNextEpisode) {
  ResponseMemoryParams p;
  p.lowers = true;
  ResponseMemory m(p);
  // One sheep situation, from in front (failed) and from behind (worked).
  const ResponseSituation bad = key({0, 0, 0, 2, 0, 3, 1}), good = key({0, 0, 0, 2, 0, 0, 0});
  record(&m, bad, 0, 5);
  record(&m, good, 5, 0);
  EXPECT_EQ(m.death_rate_shift(bad), 0.0);
  EXPECT_EQ(m.hits(), 0u);
  m.consolidate();
  EXPECT_GT(m.death_rate_shift(bad), 0.0);
  EXPECT_LT(m.death_rate_shift(good), 0.0);
  EXPECT_EQ(m.lookups(), 3u);
  EXPECT_EQ(m.hits(), 2u);
}

// Tests that with `against` 0 the shift follows the failure share against the dog's own mean:
// a key that failed more than the others raises K_i, one that worked more lowers it, a memory
// where every key ended alike shifts none, and a key with less than min_evidence responses
// shifts nothing.
TEST(ResponseMemory, ShiftIsTheFailureShareAgainstTheMean) {
  ResponseMemoryParams p;
  p.against = 0;
  p.lowers = true;
  p.min_evidence = 3;
  ResponseMemory m(p);
  const ResponseSituation bad = key({0, 0, 0, 2, 0, 0, 0}), good = key({3, 0, 0, 1, 0, 0, 0}),
                          rare = key({1, 1, 1, 1, 1, 1, 1});
  record(&m, bad, 1, 6);
  record(&m, good, 8, 1);
  record(&m, rare, 0, 2);
  m.consolidate();
  const double up = m.death_rate_shift(bad), down = m.death_rate_shift(good);
  EXPECT_GT(up, 0.1);
  EXPECT_LT(down, -0.1);
  EXPECT_LT(up, p.weight);
  EXPECT_EQ(m.death_rate_shift(rare), 0.0);

  ResponseMemory alike(p);
  record(&alike, bad, 3, 3);
  record(&alike, good, 3, 3);
  alike.consolidate();
  EXPECT_NEAR(alike.death_rate_shift(bad), 0.0, 1e-12);
}

// Tests that with `against` 1 (the default) only where the dog stood counts: of one sheep
// situation, the place from which responses failed raises K_i and (with `lowers`) the one from
// which they worked lowers it, while a sheep situation that failed from everywhere alike
// shifts nothing (though it fails more than the dog's mean); by default nothing is lowered.
TEST(ResponseMemory, ShiftIsThePlaceAgainstTheSameSheepSituation) {
  ResponseMemoryParams p;
  p.lowers = true;
  ResponseMemory m(p);
  const ResponseSituation behind = key({0, 0, 0, 2, 0, 0, 0}), front = key({0, 0, 0, 2, 0, 3, 1});
  const ResponseSituation hard_behind = key({0, 1, 3, 0, 1, 0, 0}),
                          hard_front = key({0, 1, 3, 0, 1, 3, 1});
  record(&m, behind, 6, 1);
  record(&m, front, 1, 6);
  record(&m, hard_behind, 1, 6);
  record(&m, hard_front, 1, 6);
  record(&m, key({3, 0, 0, 0, 0, 0, 0}), 20, 0);  // the dog's easy sheep
  m.consolidate();
  EXPECT_GT(m.death_rate_shift(front), 0.3);
  EXPECT_LT(m.death_rate_shift(behind), -0.3);
  EXPECT_NEAR(m.death_rate_shift(hard_front), 0.0, 1e-12);
  EXPECT_NEAR(m.death_rate_shift(hard_behind), 0.0, 1e-12);

  ResponseMemory raises_only;
  record(&raises_only, behind, 6, 1);
  record(&raises_only, front, 1, 6);
  raises_only.consolidate();
  EXPECT_GT(raises_only.death_rate_shift(front), 0.3);
  EXPECT_EQ(raises_only.death_rate_shift(behind), 0.0);
}

// Tests that a memory saved and loaded again holds the same evidence, all of it usable, that
// equal memories give equal files, and that the file is "response_memory 1" then sorted keys.
TEST(ResponseMemory, SaveAndLoadKeepTheEvidence) {
  ResponseMemory m;
  const ResponseSituation a = key({0, 1, 2, 2, 0, 3, 1}), b = key({3, 0, 0, 0, 2, 0, 0});
  record(&m, b, 2, 1);
  record(&m, a, 0, 4);
  const std::string path = temp_file("roundtrip"), again = temp_file("again");
  m.save(path);
  std::ifstream in(path);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "response_memory 1");
  EXPECT_EQ(first, "0 1 2 2 0 3 1 0 4");

  ResponseMemoryParams against_mean;
  against_mean.against = 0;  // `a` is alone in its sheep situation
  ResponseMemory loaded(against_mean);
  loaded.load(path);
  EXPECT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded.find(b)->worked, 2u);
  EXPECT_EQ(loaded.find(b)->failed, 1u);
  EXPECT_GT(loaded.death_rate_shift(a), 0.0);  // usable at once
  loaded.save(again);
  std::ifstream x(path), y(again);
  const std::string sx((std::istreambuf_iterator<char>(x)), {}),
      sy((std::istreambuf_iterator<char>(y)), {});
  EXPECT_EQ(sx, sy);
  std::filesystem::remove(path);
  std::filesystem::remove(again);
}

// Tests that a bad file is an error naming the file and line and leaves the memory unchanged:
// a wrong header (an `immune` memory file among them), a band out of range, missing counts,
// trailing text, a key twice.
TEST(ResponseMemory, BadFileNamesFileAndLine) {
  const std::string path = temp_file("bad");
  const auto fails_with = [&](const std::string& text, const std::string& where,
                              const std::string& what) {
    {
      std::ofstream out(path);
      out << text;
    }
    ResponseMemory m;
    record(&m, key({0, 0, 0, 0, 0, 0, 0}), 1, 0);
    try {
      m.load(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path + ":" + where), std::string::npos) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
    EXPECT_EQ(m.size(), 1u) << text;
  };
  fails_with("immune_memory 1\n0 0 0 1 0 1 2\n", "1", "header");
  fails_with("response_memory 1\n0 0 0 0 0 0 0 1 1\n0 0 4 0 0 0 0 1 1\n", "3", "zone_bearing");
  fails_with("response_memory 1\n0 0 0 0 0 0 0 1\n", "2", "counts");
  fails_with("response_memory 1\n0 0 0 0 0 0 0 1 1 x\n", "2", "unexpected text 'x'");
  fails_with("response_memory 1\n0 0 0 0 0 0 0 1 1\n\n0 0 0 0 0 0 0 2 1\n", "4", "twice");
  fails_with("response_memory 1\n0 0 0 0 0 0\n", "2", "dog_band");
  EXPECT_THROW(ResponseMemory().load(temp_file("missing")), std::runtime_error);
  std::filesystem::remove(path);
}

// Tests that a full memory drops the key with the least evidence first.
TEST(ResponseMemory, FullMemoryDropsTheLeastEvidence) {
  ResponseMemoryParams p;
  p.capacity = 2;
  ResponseMemory m(p);
  const ResponseSituation a = key({0, 0, 0, 0, 0, 0, 0}), b = key({1, 0, 0, 0, 0, 0, 0}),
                          c = key({2, 0, 0, 0, 0, 0, 0});
  record(&m, a, 3, 0);
  record(&m, b, 1, 0);
  record(&m, c, 0, 2);
  EXPECT_EQ(m.size(), 2u);
  EXPECT_TRUE(m.find(a));
  EXPECT_FALSE(m.find(b));
  EXPECT_TRUE(m.find(c));
}

}  // namespace
}  // namespace immune_core
