#include "episode_monitor.hpp"

#include "herding_scenario/placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <vector>

namespace er = experiment_runner;

namespace {
er::Scenario scenario() {
  return er::parse_scenario(R"(format_version: 1
name: t
safety_zone: {x_m: 0.5, y_m: 0.0, radius_m: 0.2}
robots:
  - {id: 1, role: dog, name: D1, pose: {x_m: -0.9, y_m: 0.0}}
  - {id: 2, role: dog, name: D2, pose: {x_m: -0.9, y_m: 0.5}}
  - {id: 11, role: sheep, name: S1, pose: {x_m: 0.0, y_m: 0.0}}
  - {id: 12, role: sheep, name: S2, pose: {x_m: 0.0, y_m: 0.5}}
episode: {time_limit_s: 10, hold_time_s: 1.0}
)",
                            "t.yaml");
}
// Seed `seed` of `s` with `strategy`, as `run --seed --strategy` plans it.
er::EpisodePlan plan(const er::Scenario& s, std::uint64_t seed,
                     const std::string& strategy = "immune") {
  er::EpisodeRequest request;
  request.seed = seed;
  request.strategy = strategy;
  return er::plan_episode(s, request);
}
er::WorldObs at(std::uint64_t tick, double s1_x, double s2_x, double d1_y = 0.0) {
  er::WorldObs w;
  w.tick = tick;
  w.time_s = 0.1 * static_cast<double>(tick);
  w.robots = {{1, er::Role::kDog, -0.9, d1_y, 0, true},
              {2, er::Role::kDog, -0.9, 0.5, 0, true},
              {11, er::Role::kSheep, s1_x, 0.0, 0, true},
              {12, er::Role::kSheep, s2_x, 0.0, 0, true}};
  return w;
}
}  // namespace

// Tests that success needs every sheep in the zone for the hold time, that time to herd is
// when the last one entered, and that per-sheep entry times and the T1 -> T2 -> done phases
// (fewer sheep outside than dogs) are reported.
TEST(EpisodeMonitor, SuccessAfterHoldTimeWithEntryTimesAndPhases) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 3), "test");
  std::uint64_t k = 0;
  for (; k < 20; ++k) EXPECT_EQ(m.observe(at(k, 0.0, 0.0)), er::Outcome::kRunning);
  for (; k < 40; ++k) EXPECT_EQ(m.observe(at(k, 0.0, 0.5)), er::Outcome::kRunning);  // S2 in at 2.0
  er::Outcome o = er::Outcome::kRunning;
  for (; k < 60 && o == er::Outcome::kRunning; ++k) o = m.observe(at(k, 0.5, 0.5));  // S1 in at 4.0
  EXPECT_EQ(o, er::Outcome::kSuccess);
  const auto j = m.summary();
  EXPECT_EQ(j["outcome"], "success");
  EXPECT_DOUBLE_EQ(j["time_to_herd_s"].get<double>(), 4.0);
  EXPECT_NEAR(m.time_s(), 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(j["sheep"]["S2"]["first_entry_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["sheep"]["S1"]["first_entry_s"].get<double>(), 4.0);
  ASSERT_EQ(j["phases"].size(), 3u);
  EXPECT_EQ(j["phases"][0]["phase"], "T1");
  EXPECT_EQ(j["phases"][1]["phase"], "T2");
  EXPECT_DOUBLE_EQ(j["phases"][1]["start_s"].get<double>(), 2.0);
  EXPECT_EQ(j["phases"][2]["phase"], "done");
}

// Tests that a sheep leaving the zone resets the hold, and the time limit ends the episode.
TEST(EpisodeMonitor, LeavingResetsHoldAndTimeLimitEnds) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  std::uint64_t k = 0;
  er::Outcome o = er::Outcome::kRunning;
  for (; k <= 100 && o == er::Outcome::kRunning; ++k) {
    // In for 0.5 s, out for 0.1 s: never a full second.
    o = m.observe(at(k, k % 6 == 5 ? 0.0 : 0.5, 0.5));
  }
  EXPECT_EQ(o, er::Outcome::kTimeLimit);
  EXPECT_EQ(m.summary()["time_to_herd_s"], nullptr);
  EXPECT_GT(m.summary()["sheep"]["S1"]["zone_exits"].get<int>(), 5);
}

// Tests path lengths, border contacts (counted on arrival at the wall, not per tick) and
// allocation switches (target changes between two sheep).
TEST(EpisodeMonitor, PathBorderAndAllocationSwitches) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  m.observe(at(0, 0, 0, 0.0));
  m.observe(at(1, 0, 0, 0.3));
  m.observe(at(2, 0, 0, 0.87));  // at the y wall
  m.observe(at(3, 0, 0, 0.87));
  m.note_decision(1, 0.3, 11, false);
  m.note_decision(1, 0.4, 12, false);
  m.note_decision(1, 0.5, 12, true);
  m.note_decision(1, 0.6, 11, false);
  const auto j = m.summary();
  EXPECT_NEAR(j["dogs"]["D1"]["path_length_m"].get<double>(), 0.87, 1e-9);
  EXPECT_EQ(j["dogs"]["D1"]["border_contacts"], 1 + 0);  // D1 arrives at the wall once
  EXPECT_EQ(j["dogs"]["D1"]["allocation_switches"], 2);
  EXPECT_NE(m.events_jsonl().find("\"allocation\""), std::string::npos);
  EXPECT_NE(m.trajectories_csv().find("3,0.3000,1,D1,dog"), std::string::npos);
}

// Tests that trajectory rows carry what printf's "%llu,%.4f,%u,%s,%s,%.5f,%.5f,%.4f,%d,%d,%s"
// printed before they were formatted by std::to_chars: rounding, negative zero, large and
// tiny values, and a dog's target name.
TEST(EpisodeMonitor, TrajectoryRowsAreFormattedAsPrintfFormatsThem) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  m.observe(at(0, 0.0, 0.0));
  m.note_decision(1, 0.1, 12, false);
  er::WorldObs w = at(1, 0.0, 0.0);
  const std::vector<std::array<double, 3>> poses = {{-0.000004, 1234.567895, -3.14159265},
                                                    {2.5e-5, -0.999995, 0.00005},
                                                    {0.123455, 1e-300, 6.28318},
                                                    {-1e7, 0.5, -0.00004}};
  for (std::size_t i = 0; i < poses.size(); ++i) {
    w.robots[i].x_m = poses[i][0];
    w.robots[i].y_m = poses[i][1];
    w.robots[i].yaw_rad = poses[i][2];
  }
  m.observe(w);
  std::string expected;
  for (const er::RobotObs& r : w.robots) {
    const bool dog1 = r.id == 1;
    char line[256];
    std::snprintf(line, sizeof line, "%llu,%.4f,%u,%s,%s,%.5f,%.5f,%.4f,%d,%d,%s\n", 1ull, 0.1,
                  r.id,
                  r.id == 1    ? "D1"
                  : r.id == 2  ? "D2"
                  : r.id == 11 ? "S1"
                               : "S2",
                  r.role == er::Role::kDog ? "dog" : "sheep", r.x_m, r.y_m, r.yaw_rad, 1, 0,
                  dog1 ? "S2" : "");
    expected += line;
  }
  const std::string csv = m.trajectories_csv();
  const std::size_t tick1 = csv.find("\n1,");
  ASSERT_NE(tick1, std::string::npos) << csv;
  EXPECT_EQ(csv.substr(tick1 + 1), expected);
}

// Tests that the end-of-episode screen stays one screen for a large flock: with 50 sheep and
// 10 dogs it gives counts and ranges (and the first names of the sheep never in) instead of
// a line per robot, while a small scene still lists each one.
TEST(EpisodeMonitor, TextSummaryStaysOneScreenForALargeFlock) {
  std::string yaml =
      "format_version: 1\nname: big\nsafety_zone: {x_m: 0.5, y_m: 0.0, radius_m: 0.2}\n"
      "robots:\n  - {count: 10, first_id: 1, role: dog, region: {x_min_m: -1.0, x_max_m: -0.5, "
      "y_min_m: -0.8, y_max_m: 0.8}}\n  - {count: 50, first_id: 101, role: sheep, region: "
      "{x_min_m: -0.4, x_max_m: 0.2, y_min_m: -0.8, y_max_m: 0.8}}\nepisode: {time_limit_s: 1}\n";
  const auto s = er::parse_scenario(yaml, "big.yaml");
  er::EpisodeMonitor m(plan(s, 1), "test");
  er::WorldObs w;
  for (const auto& p : er::place_robots(s, 1)) {
    const bool penned = p.id >= 101 && p.id < 131;  // 30 of the 50 sheep in the zone
    w.robots.push_back(
        {p.id, p.role, penned ? 0.5 : p.pose.x_m, penned ? 0.0 : p.pose.y_m, 0, true});
  }
  for (std::uint64_t k = 0; k < 12; ++k) {
    w.tick = k;
    w.time_s = 0.1 * static_cast<double>(k);
    m.observe(w);
  }
  const std::string text = m.text_summary();
  EXPECT_LE(std::count(text.begin(), text.end(), '\n'), 10) << text;
  EXPECT_NE(text.find("50 sheep, 30 in"), std::string::npos) << text;
  EXPECT_NE(text.find("20 never in: S31"), std::string::npos) << text;
  EXPECT_NE(text.find("10 dogs, paths"), std::string::npos) << text;
  for (const std::string line : {"sheep:", "dogs:"}) {
    const auto at = text.find(line);
    ASSERT_NE(at, std::string::npos);
    EXPECT_LT(text.find('\n', at) - at, 160u) << text;
  }
  // Small scenes keep the per-robot lines.
  er::EpisodeMonitor small(plan(scenario(), 1, "immune"), "test");
  small.observe(at(0, 0.0, 0.0));
  EXPECT_NE(small.text_summary().find("S1 never in"), std::string::npos);
}

// Tests that a dog's signal counts from the next observed tick whether it arrives before or
// after the world state of its own tick, so both engines write the same rows and switches.
TEST(EpisodeMonitor, SignalsApplyInTickOrderWhateverTheirArrival) {
  const auto s = scenario();
  er::EpisodeMonitor early(plan(s, 1, "greedy"), "test"), late(plan(s, 1, "greedy"), "test");
  // early: each tick's signal arrives before the state of that tick; late: after it.
  for (std::uint64_t k = 0; k < 4; ++k) {
    const std::uint32_t target = k < 2 ? 11 : 12;
    early.note_signal(1, k, false, target, -1);
    early.observe(at(k, 0.0, 0.0));
    late.observe(at(k, 0.0, 0.0));
    late.note_signal(1, k, false, target, -1);
  }
  early.observe(at(4, 0.0, 0.0));
  late.observe(at(4, 0.0, 0.0));
  EXPECT_EQ(early.trajectories_csv(), late.trajectories_csv());
  EXPECT_EQ(early.summary()["dogs"]["D1"]["allocation_switches"], 1);
  EXPECT_EQ(late.summary()["dogs"]["D1"]["allocation_switches"], 1);
}

// Tests that with a signal lag a dog signal arriving several ticks behind the states still
// counts for the tick after its own, exactly as one that came at once.
TEST(EpisodeMonitor, LateSignalsCountWithinTheSignalLag) {
  const auto s = scenario();
  er::EpisodeMonitor prompt(plan(s, 1, "greedy"), "test", 5), late(plan(s, 1, "greedy"), "test", 5);
  for (std::uint64_t k = 0; k < 12; ++k) {
    const std::uint32_t target = k < 6 ? 11 : 12;
    prompt.note_signal(1, k, false, target, -1);
    prompt.observe(at(k, 0.0, 0.0));
    late.observe(at(k, 0.0, 0.0));
    if (k >= 3) late.note_signal(1, k - 3, false, k - 3 < 6 ? 11 : 12, -1);  // 3 ticks behind
  }
  for (std::uint64_t k = 9; k < 12; ++k) late.note_signal(1, k, false, 12, -1);
  prompt.abort(er::Outcome::kInterrupted, "end");
  late.abort(er::Outcome::kInterrupted, "end");
  EXPECT_EQ(prompt.trajectories_csv(), late.trajectories_csv());
  EXPECT_EQ(prompt.ticks(), 12u) << "states held for the lag are judged at the end";
  EXPECT_EQ(late.summary()["dogs"]["D1"]["allocation_switches"], 1);
}

// Tests that a state is judged as soon as every dog has signalled its tick, and not before:
// a signal 40 ticks behind the states (a lost packet repaired on a loaded machine) still
// counts for the tick after its own, as one that came at once.
TEST(EpisodeMonitor, StatesWaitForEveryDogsSignalsNotAFixedLag) {
  const auto s = scenario();
  const std::uint64_t lag = er::EpisodeMonitor::kSignalLagTicks;
  er::EpisodeMonitor prompt(plan(s, 1, "greedy"), "test", lag),
      late(plan(s, 1, "greedy"), "test", lag);
  const auto signal_both = [](er::EpisodeMonitor& m, std::uint64_t k, std::uint32_t d2_target) {
    m.note_signal(1, k, false, 11, -1);
    m.note_signal(2, k, false, d2_target, -1);
  };
  for (std::uint64_t k = 0; k < 60; ++k) {
    prompt.observe(at(k, 0.0, 0.0));
    signal_both(prompt, k, 12);
    late.observe(at(k, 0.0, 0.0));
    late.note_signal(1, k, false, 11, -1);
    if (k >= 40) late.note_signal(2, k - 40, false, 12, -1);  // D2 40 ticks behind
  }
  // Judged up to the newest tick whose signals are all in (59 waits for tick 59's).
  EXPECT_EQ(prompt.ticks(), 59u);
  EXPECT_EQ(late.ticks(), 19u) << "0-18: D2 had signalled up to 18 when state 59 came";
  for (std::uint64_t k = 20; k < 60; ++k) late.note_signal(2, k, false, 12, -1);
  prompt.abort(er::Outcome::kInterrupted, "end");
  late.abort(er::Outcome::kInterrupted, "end");
  EXPECT_EQ(prompt.trajectories_csv(), late.trajectories_csv());
  EXPECT_EQ(late.ticks(), 60u);
}

// Tests that partial success is reported when the flock is not all in: the fraction in the
// zone at the end, when 50/90/100% were first in (null: never), and the count every 0.5 s.
TEST(EpisodeMonitor, PartialSuccessFractionReachTimesAndSeries) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 3), "test");
  er::Outcome o = er::Outcome::kRunning;
  for (std::uint64_t k = 0; o == er::Outcome::kRunning; ++k) {
    o = m.observe(at(k, 0.0, k >= 23 ? 0.5 : 0.0));  // S2 in from 2.3 s, S1 never
  }
  EXPECT_EQ(o, er::Outcome::kTimeLimit);
  const auto j = m.summary();
  EXPECT_EQ(j["sheep_in_zone_at_end"], 1);
  EXPECT_EQ(j["sheep_total_at_end"], 2);
  EXPECT_DOUBLE_EQ(j["fraction_in_zone_at_end"].get<double>(), 0.5);
  EXPECT_NEAR(j["time_to_fraction_s"]["50"].get<double>(), 2.3, 1e-9);
  EXPECT_TRUE(j["time_to_fraction_s"]["90"].is_null());
  EXPECT_TRUE(j["time_to_fraction_s"]["100"].is_null());
  const auto& series = j["in_zone_over_time"];
  EXPECT_DOUBLE_EQ(series["period_s"].get<double>(), 0.5);
  ASSERT_EQ(series["time_s"].size(), 21u);  // 0, 0.5, ..., 10 s
  EXPECT_NEAR(series["time_s"][5].get<double>(), 2.5, 1e-9);
  EXPECT_EQ(series["in_zone"][4], 0);  // 2.0 s
  EXPECT_EQ(series["in_zone"][5], 1);  // 2.5 s
  EXPECT_EQ(series["sheep"][20], 2);
}

// Tests that world states that never arrived (before the first one seen and between two) are
// counted, listed as tick ranges in summary.json and events, and warned about in the text
// summary, instead of the record passing for complete; and that they make the episode
// degraded (issue 28), a complete one not.
TEST(EpisodeMonitor, MissingTicksMarkTheEpisode) {
  const auto s = scenario();
  er::EpisodeMonitor complete(plan(s, 1, "immune"), "test");
  for (std::uint64_t k = 0; k < 30; ++k) complete.observe(at(k, 0.0, 0.0));
  EXPECT_EQ(complete.summary()["missing_ticks"], 0);
  EXPECT_EQ(complete.summary()["degraded"], false);
  EXPECT_EQ(complete.text_summary().find("WARNING"), std::string::npos);
  EXPECT_EQ(complete.text_summary().find("DEGRADED"), std::string::npos);

  er::EpisodeMonitor m(plan(s, 1), "test");
  for (std::uint64_t k = 2; k < 30; ++k) {
    if (k < 10 || k > 14) m.observe(at(k, 0.0, 0.0));  // ticks 0-1 and 10-14 lost
  }
  const auto j = m.summary();
  EXPECT_EQ(m.missing_ticks(), 7u);
  EXPECT_EQ(j["missing_ticks"], 7);
  EXPECT_EQ(j["degraded"], true);
  EXPECT_EQ(j["degraded_by"], nlohmann::json::array({"missing_ticks"}));
  EXPECT_NE(m.text_summary().find("DEGRADED (not a plain result): missing_ticks"),
            std::string::npos)
      << m.text_summary();
  ASSERT_EQ(j["missing_tick_ranges"].size(), 2u);
  EXPECT_EQ(j["missing_tick_ranges"][0], nlohmann::json::array({0, 1}));
  EXPECT_EQ(j["missing_tick_ranges"][1], nlohmann::json::array({10, 14}));
  EXPECT_NE(m.events_jsonl().find("ticks_missing"), std::string::npos);
  EXPECT_NE(m.text_summary().find("WARNING: 7 world state(s) never reached the runner (ticks 0-1, "
                                  "10-14)"),
            std::string::npos)
      << m.text_summary();
}

// Tests that in lockstep a dog signal lost on the way (a tick skipped between two of one dog's
// signals) is counted in missing_signals, marks the episode degraded and is warned about, and
// that real time, where a dog may skip ticks, counts none (issue 28).
TEST(EpisodeMonitor, LostDogSignalsAreCountedInLockstepOnly) {
  const auto s = scenario();
  for (const bool lockstep : {true, false}) {
    SCOPED_TRACE(lockstep ? "lockstep" : "real time");
    er::EpisodeMonitor m(plan(s, 1), "test");
    m.expect_signal_every_tick(lockstep);
    for (std::uint64_t k = 0; k < 10; ++k) {
      m.observe(at(k, 0.0, 0.0));
      if (k != 4 && k != 5) m.note_signal(1, k, false, 11, -1);  // ticks 4-5 lost
    }
    const auto j = m.summary();
    EXPECT_EQ(j["missing_signals"], lockstep ? 2 : 0);
    EXPECT_EQ(j["degraded"], lockstep);
    EXPECT_EQ(m.text_summary().find("dog signal(s) never reached") != std::string::npos, lockstep)
        << m.text_summary();
  }
}

// Tests that in lockstep the signals a dog present at start lost before its first one (ticks
// 0-1 here) are counted in missing_signals and make the episode degraded (issue 28).
TEST(EpisodeMonitor, SignalsLostBeforeADogsFirstAreCountedInLockstep) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  m.expect_signal_every_tick(true);
  for (std::uint64_t k = 0; k < 6; ++k) {
    m.observe(at(k, 0.0, 0.0));
    if (k >= 2) m.note_signal(1, k, false, 11, -1);
  }
  const auto j = m.summary();
  EXPECT_EQ(j["missing_signals"], 2);
  EXPECT_EQ(j["degraded"], true);
}

// Tests that a success reached after a controller was lost is flagged degraded, and that
// every fault is counted in summary.json and listed (bounded) in events.jsonl and the text.
TEST(EpisodeMonitor, LostControllerMakesASuccessDegradedAndFaultsAreListed) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  m.note_fault("rejected.world_state.foreign_writer", 7, 0.0);
  EXPECT_FALSE(m.degraded());  // a refused forgery changed nothing
  m.note_fault("controller_lost", 1, 0.5, {{"robot_id", 2}});
  for (int i = 0; i < 150; ++i) m.note_fault("deadline_missed", 1, 0.6);
  er::Outcome o = er::Outcome::kRunning;
  for (std::uint64_t k = 0; k < 40 && o == er::Outcome::kRunning; ++k)
    o = m.observe(at(k, 0.5, 0.5));
  EXPECT_EQ(o, er::Outcome::kSuccess);
  const auto j = m.summary();
  EXPECT_EQ(j["outcome"], "success");
  EXPECT_EQ(j["degraded"], true);
  EXPECT_EQ(j["faults"]["controller_lost"], 1);
  EXPECT_EQ(j["faults"]["deadline_missed"], 150);
  EXPECT_EQ(j["faults"]["rejected.world_state.foreign_writer"], 7);
  const std::string events = m.events_jsonl();
  std::size_t listed = 0;
  for (std::size_t at = events.find("\"deadline_missed\""); at != std::string::npos;
       at = events.find("\"deadline_missed\"", at + 1))
    ++listed;
  EXPECT_EQ(listed, er::EpisodeMonitor::kFaultEventsListed);
  EXPECT_NE(events.find("\"controller_lost\""), std::string::npos);
  EXPECT_NE(m.text_summary().find("DEGRADED"), std::string::npos) << m.text_summary();
}

// Tests that stalled_s counts the time every dog stood still (under 2 cm/s over the last
// second) while a sheep was out, from the state whose window first held no motion, and stops
// counting once the flock is in; a stall is listed in events.jsonl with the dogs' targets.
TEST(EpisodeMonitor, StalledTimeCountsStillDogsWhileSheepAreOut) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  er::Outcome o = er::Outcome::kRunning;
  for (std::uint64_t k = 0; o == er::Outcome::kRunning; ++k) {
    // D1 runs at 0.4 m/s until 1.9 s, then every dog stands; the flock is penned at 6.0 s.
    const double d1_y = 0.04 * static_cast<double>(std::min<std::uint64_t>(k, 19));
    const double sheep_x = k >= 60 ? 0.5 : 0.0;
    o = m.observe(at(k, sheep_x, sheep_x, d1_y));
  }
  EXPECT_EQ(o, er::Outcome::kSuccess);
  const auto j = m.summary();
  // Ticks 29 (D1's window from tick 19 on holds no motion) to 59: 31 steps of 0.1 s.
  EXPECT_NEAR(j["stalled_s"].get<double>(), 3.1, 1e-9);
  EXPECT_NEAR(j["stalled_longest_s"].get<double>(), 3.1, 1e-9);
  const std::string events = m.events_jsonl();
  EXPECT_NE(events.find("\"stall_started\""), std::string::npos) << events;
  EXPECT_NE(events.find("\"stall_ended\""), std::string::npos) << events;
  EXPECT_NE(m.text_summary().find("stalled: 3.10 s"), std::string::npos) << m.text_summary();
}

// Tests that a moving dog is no stall while a failed one counts as still whatever its
// recorded position does (a wreck being pushed is not herding).
TEST(EpisodeMonitor, FailedDogCountsAsStillAndAMovingDogIsNoStall) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  for (std::uint64_t k = 0; k < 40; ++k) {
    // D1 moves 0.4 m/s to 1.9 s, fails at 2.0 s and drifts back; D2 stands all along.
    const double d1_y =
        k < 20 ? 0.04 * static_cast<double>(k) : 0.76 - 0.02 * (static_cast<double>(k) - 20.0);
    er::WorldObs w = at(k, 0.0, 0.0, d1_y);
    w.robots[0].alive = k < 20;
    m.observe(w);
  }
  EXPECT_NEAR(m.summary()["stalled_s"].get<double>(), 2.0, 1e-9);  // ticks 20-39
  er::EpisodeMonitor moving(plan(s, 1), "test");
  for (std::uint64_t k = 0; k < 40; ++k) {
    moving.observe(at(k, 0.0, 0.0, 0.02 * static_cast<double>(k % 20)));  // 0.2 m/s, and back
  }
  EXPECT_DOUBLE_EQ(moving.summary()["stalled_s"].get<double>(), 0.0);
  EXPECT_EQ(moving.text_summary().find("stalled"), std::string::npos);
}

// Tests that a dog failure is reported with the time until another dog first took a sheep
// (issue 27 item 6), and that the failed dog's own allocations do not count.
TEST(EpisodeMonitor, FailureReportsTheFirstReallocationByAnotherDog) {
  const auto s = scenario();
  er::EpisodeMonitor m(plan(s, 1), "test");
  for (std::uint64_t k = 0; k < 40; ++k) {
    er::WorldObs w = at(k, 0.0, 0.0);
    w.robots[1].alive = k < 10;                       // D2 fails at 1.0 s
    if (k == 12) m.note_decision(2, 1.2, 12, false);  // the failed dog itself: not counted
    if (k == 25) m.note_decision(1, 2.5, 12, false);  // D1 takes D2's sheep
    m.observe(w);
  }
  const auto j = m.summary();
  ASSERT_EQ(j["reallocations_after_failure"].size(), 1u);
  const auto& f = j["reallocations_after_failure"][0];
  EXPECT_EQ(f["dog"], "D2");
  EXPECT_NEAR(f["failed_s"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(f["first_reallocation_after_s"].get<double>(), 1.5, 1e-9);
  EXPECT_NE(m.text_summary().find("D2 failed at 1.00 s: first reallocation by another dog 1.50 s"),
            std::string::npos)
      << m.text_summary();
}

// Tests that a monitor keeping no trajectory rows reports everything else exactly as one that
// keeps them (summary, events), and that its trajectories are the header alone; the rows of the
// one that keeps them name every robot and each dog's target by the scenario's names.
TEST(EpisodeMonitor, NoTrajectoryRowsChangeNothingElse) {
  const auto s = scenario();
  er::EpisodeMonitor kept(plan(s, 2), "test"), dropped(plan(s, 2), "test");
  dropped.set_keep_trajectories(false);
  for (er::EpisodeMonitor* m : {&kept, &dropped}) {
    std::uint64_t k = 0;
    for (; k < 15; ++k) m->observe(at(k, 0.0, 0.0));
    m->note_signal(1, 14, false, 12, -1);
    for (; k < 60 && !m->finished(); ++k) m->observe(at(k, 0.5, k < 30 ? 0.0 : 0.5));
  }
  EXPECT_EQ(kept.summary(), dropped.summary());
  EXPECT_EQ(kept.events_jsonl(), dropped.events_jsonl());
  EXPECT_EQ(dropped.trajectories_csv(),
            "tick,time_s,id,name,role,x_m,y_m,yaw_rad,alive,in_zone,target\n");
  const std::string rows = kept.trajectories_csv();
  EXPECT_NE(rows.find(",1,D1,dog,"), std::string::npos);
  EXPECT_NE(rows.find(",12,S2,sheep,"), std::string::npos);
  EXPECT_NE(rows.find(",1,0,S2\n"), std::string::npos) << "D1's target, by name";
}
