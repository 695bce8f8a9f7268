// judge_recording on recordings written here, sample by sample, as a recorder would: no DDS.
#include "recording_judge.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "herding_dds/cdr.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/mcap_writer.hpp"
#include "herding_recording/recorded_topic.hpp"

namespace er = experiment_runner;
namespace hm = herding_msgs;
namespace hr = herding_recording;

namespace {

// The scenario: dogs 1 and 2, sheep 11, zone at the centre (radius 0.25 m), hold 1 s.
er::EpisodePlan physical_plan() {
  return er::plan_episode(
      er::load_scenario(std::string(SCENARIO_DIR) + "/physical_2dogs_1sheep.yaml"), {});
}

// Writes a recording with herding_recording's channels and schemas: ros2msg as BusRecorder
// does, or omgidl as it did before bus.mcap was a ROS 2 bag (or another encoding, refused).
class RecordingWriter {
 public:
  explicit RecordingWriter(const std::string& path, const std::string& encoding = "ros2msg")
      : writer_(path) {
    for (const hr::RecordedTopic& t : hr::herding_topics()) {
      const bool ros2 = encoding == "ros2msg";
      const std::uint16_t schema =
          writer_.add_schema(ros2 ? t.ros2_type : std::string(t.type.name()), encoding,
                             ros2 ? t.schema_msg : t.schema_idl);
      channels_[t.dds_topic] = writer_.add_channel(schema, hr::ros_topic_name(t.dds_topic), "cdr");
    }
  }
  template <typename T>
  void write(const char* dds_topic, const T& sample) {
    const std::vector<std::uint8_t> cdr = herding_dds::encode_cdr(sample);
    log_time_ns_ += 1000;
    writer_.write_message(channels_.at(dds_topic), log_time_ns_, log_time_ns_, cdr.data(),
                          cdr.size());
  }
  void close() { writer_.close(); }

 private:
  hr::McapWriter writer_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint64_t log_time_ns_ = 0;
};

struct Scripted {
  double stamp_offset_s = 0.0;  // a fleet's ROS time: seconds since 1970
  double sheep_enters_s = 1.0;  // the sheep moves into the zone then
  int ticks = 150;              // 50 Hz
  std::uint32_t session = 7;
};

// A 50 Hz run: the dogs stand, the sheep jumps from outside into the zone at sheep_enters_s.
// The first `unseen_ticks` list every robot not alive at the origin, as robot_bridge does
// before its camera saw them.
void write_run(RecordingWriter& rec, const Scripted& s, int unseen_ticks = 0) {
  std::vector<hm::RobotState> robots(3);
  for (int tick = 0; tick < s.ticks; ++tick) {
    const bool seen = tick >= unseen_ticks;
    robots[0] = {1, hm::kRoleDog, seen ? -0.8 : 0.0, 0.0, 0.0, 0.0, 0.0, seen};
    robots[1] = {2, hm::kRoleDog, seen ? 0.8 : 0.0, 0.0, 0.0, 0.0, 0.0, seen};
    robots[2] = {11, hm::kRoleSheep, seen ? 0.5 : 0.0, seen ? 0.5 : 0.0, 0.0, 0.0, 0.0, seen};
    const double t_s = 0.02 * (tick - unseen_ticks);
    if (seen && t_s >= s.sheep_enters_s) robots[2].x = robots[2].y = 0.05;
    hm::WorldState w{};
    w.tick = static_cast<std::uint64_t>(tick);
    w.stamp = hm::to_time(s.stamp_offset_s + t_s);
    w.session_id = s.session;
    w.robots = herding_dds::borrow_sequence<hm::RobotStateSeq>(robots);
    rec.write(hm::topics::kWorldState, w);
    for (std::uint32_t dog : {1u, 2u}) {
      hm::ImmuneSignal sig{};
      sig.sender = dog;
      sig.level = hm::kLevelAllocation;
      sig.tick = static_cast<std::uint64_t>(tick);
      sig.target_sheep_id = 11;
      sig.chosen_antibody = -1;
      rec.write(hm::topics::kImmuneSignal, sig);
    }
  }
}

hm::ArenaInfo arena_info(double zone_radius_m) {
  hm::ArenaInfo a{};
  a.x_min = -1.1;
  a.x_max = 1.1;
  a.y_min = -0.9;
  a.y_max = 0.9;
  a.safety_zone = {0.0, 0.0, zone_radius_m};
  return a;
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + name; }

}  // namespace

// Tests that a simulated world's recording (sim-time stamps) is judged by the scenario's rules:
// success once the sheep has been in the zone for hold_time_s, at the time and tick the
// states say, the dogs' allocation from their signals, and what was judged in "recording".
TEST(RecordingJudge, JudgesASimulatedRunByTheScenarioRules) {
  const std::string path = temp_path("judge_sim.mcap");
  RecordingWriter rec(path);
  rec.write(hm::topics::kArenaInfo, arena_info(0.25));
  write_run(rec, {});
  rec.close();
  const er::JudgedRecording judged = er::judge_recording(path, physical_plan());
  const er::EpisodeMonitor& m = *judged.monitor;
  EXPECT_EQ(m.outcome(), er::Outcome::kSuccess);
  const nlohmann::json summary = m.summary();
  EXPECT_NEAR(summary["time_to_herd_s"].get<double>(), 1.0, 1e-9) << summary.dump(2);
  EXPECT_GE(m.time_s(), 2.0 - 1e-9);  // sheep in at 1 s, held 1 s
  EXPECT_LE(m.time_s(), 2.02 + 1e-9);
  EXPECT_EQ(m.missing_ticks(), 0u);
  EXPECT_EQ(summary["mode"], "recording");
  EXPECT_EQ(judged.recording["time"], "sim time");
  EXPECT_EQ(judged.recording["session_id"], 7);
  EXPECT_NE(m.trajectories_csv().find(",11,"), std::string::npos);
}

// Tests that a recording from before bus.mcap was a ROS 2 bag (omgidl schemas) is judged the
// same as a ros2msg one, and that a schema encoding the judge cannot read is refused naming
// the topic and the encodings it reads.
TEST(RecordingJudge, JudgesOldOmgidlRecordingsAndRefusesOtherEncodings) {
  std::map<std::string, double> time_to_herd_s;
  for (const char* encoding : {"ros2msg", "omgidl"}) {
    const std::string path = temp_path(std::string("judge_") + encoding + ".mcap");
    RecordingWriter rec(path, encoding);
    rec.write(hm::topics::kArenaInfo, arena_info(0.25));
    write_run(rec, {});
    rec.close();
    const er::JudgedRecording judged = er::judge_recording(path, physical_plan());
    EXPECT_EQ(judged.monitor->outcome(), er::Outcome::kSuccess) << encoding;
    time_to_herd_s[encoding] = judged.monitor->summary()["time_to_herd_s"].get<double>();
  }
  EXPECT_EQ(time_to_herd_s["ros2msg"], time_to_herd_s["omgidl"]);
  const std::string path = temp_path("judge_jsonschema.mcap");
  RecordingWriter rec(path, "jsonschema");
  write_run(rec, {});
  rec.close();
  try {
    er::judge_recording(path, physical_plan());
    FAIL() << "a jsonschema recording was judged";
  } catch (const er::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "/herding/world_state: needs a ros2msg or omgidl schema and cdr messages"),
              std::string::npos)
        << e.what();
  }
}

// Tests that a real fleet's recording (robot_bridge: ROS time stamps, robots listed not alive
// at the origin until the camera saw them) is judged the same way from the first state with
// every robot seen: the same outcome and time, no sheep "in" the zone at the origin before.
TEST(RecordingJudge, CountsAFleetsRosTimeFromEveryRobotSeen) {
  const std::string path = temp_path("judge_fleet.mcap");
  RecordingWriter rec(path);
  Scripted fleet;
  fleet.stamp_offset_s = 1.798e9;  // December 2026
  fleet.ticks = 155;
  write_run(rec, fleet, 5);
  rec.close();
  const er::JudgedRecording judged = er::judge_recording(path, physical_plan());
  const nlohmann::json summary = judged.monitor->summary();
  EXPECT_EQ(judged.monitor->outcome(), er::Outcome::kSuccess);
  EXPECT_NEAR(summary["time_to_herd_s"].get<double>(), 1.0, 1e-6) << summary.dump(2);
  EXPECT_EQ(judged.monitor->missing_ticks(), 0u);
  EXPECT_EQ(judged.recording["states_before_every_robot_seen"], 5);
  EXPECT_EQ(judged.recording["time"], "ros time from the first WorldState with every robot seen");
}

// Tests that a recording ending before an outcome ends the episode as interrupted, saying
// when, and that a second world session and states after the world's ENDED are not judged.
TEST(RecordingJudge, EndsEarlyRecordingsAsInterruptedAndJudgesOneSession) {
  const std::string path = temp_path("judge_short.mcap");
  RecordingWriter rec(path);
  Scripted never;
  never.sheep_enters_s = 1e9;
  never.ticks = 100;
  write_run(rec, never);
  hm::EpisodeEvent ended{};
  ended.kind = hm::event::kEnded;
  char detail[] = "world stopped";
  ended.detail = detail;
  rec.write(hm::topics::kEpisodeEvent, ended);
  Scripted after = never;
  write_run(rec, after);  // same session, after ENDED
  after.session = 8;
  write_run(rec, after);  // another session
  rec.close();
  const er::JudgedRecording judged = er::judge_recording(path, physical_plan());
  const er::EpisodeMonitor& m = *judged.monitor;
  EXPECT_EQ(m.outcome(), er::Outcome::kInterrupted);
  EXPECT_NEAR(m.time_s(), 1.98, 1e-9);
  EXPECT_NE(m.summary().dump().find("before an outcome"), std::string::npos);
  EXPECT_EQ(judged.recording["world_states"], 100);
  EXPECT_EQ(judged.recording["states_after_world_ended"], 100);
  EXPECT_EQ(judged.recording["other_session_states"], 100);
}

// Tests that a recording whose arena is not the scenario's is refused, naming the field, and
// that a file that is not MCAP or has no WorldState is refused naming the file.
TEST(RecordingJudge, RefusesAnotherArenaAndFilesWithoutStates) {
  const std::string other_zone = temp_path("judge_zone.mcap");
  {
    RecordingWriter rec(other_zone);
    rec.write(hm::topics::kArenaInfo, arena_info(0.3));
    write_run(rec, {});
    rec.close();
  }
  try {
    er::judge_recording(other_zone, physical_plan());
    ADD_FAILURE() << "judged against another zone";
  } catch (const er::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("safety_zone.radius is 0.3 m"), std::string::npos)
        << e.what();
  }
  const std::string text = temp_path("judge_text.mcap");
  std::ofstream(text) << "not a recording\n";
  try {
    er::judge_recording(text, physical_plan());
    ADD_FAILURE() << "judged a text file";
  } catch (const er::RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
  const std::string empty = temp_path("judge_empty.mcap");
  {
    RecordingWriter rec(empty);
    rec.close();
  }
  EXPECT_THROW(er::judge_recording(empty, physical_plan()), er::RecordingError);
}
