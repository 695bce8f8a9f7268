#include "herding_recording/bus_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <thread>

#include "herding_dds/writer.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_recording/cdr_decoder.hpp"
#include "herding_recording/mcap_reader.hpp"
#include "herding_testing/poll_until.hpp"

#include <yaml-cpp/yaml.h>

namespace hr = herding_recording;
namespace hm = herding_msgs;
using herding_dds::QosProfile;

namespace {
std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
}
}  // namespace

// Tests that the recorder writes a ROS 2 bag: profile ros2, every herding topic as a channel
// with its ROS name, its ros2msg schema named by the ROS 2 type, cdr encoding and the offered
// QoS, the rosbag2 metadata with each topic's count; and that every recorded message - the wire
// bytes with their encapsulation header - decodes with nothing but its channel's schema to the
// values that were published.
TEST(BusRecorder, RecordsEveryTopicDecodableWithItsSchema) {
  const auto path = temp_path("bus.mcap");
  // The recorder's readers keep deeper histories than the application's topics: Cyclone
  // refuses one topic with two QoS in one participant, so the recorder has its own.
  herding_dds::Participant recorder_participant;
  herding_dds::Participant p;
  {
    hr::BusRecorder rec(recorder_participant, path, hr::herding_topics());
    herding_dds::Writer<hm::WorldState> ws(p, hm::topics::kWorldState, QosProfile::kState);
    herding_dds::Writer<hm::VelocityCommand> cmd(p, hm::topics::kVelocityCommand,
                                                 QosProfile::kCommands);
    herding_dds::Writer<hm::ImmuneSignal> sig(p, hm::topics::kImmuneSignal, QosProfile::kSignals);
    herding_dds::Writer<hm::EpisodeEvent> ev(p, hm::topics::kEpisodeEvent, QosProfile::kEvents);
    herding_dds::Writer<hm::ArenaInfo> arena(p, hm::topics::kArenaInfo, QosProfile::kLatched);
    ASSERT_TRUE(ws.wait_for_readers(1, 5.0));
    ASSERT_TRUE(cmd.wait_for_readers(1, 5.0));
    ASSERT_TRUE(sig.wait_for_readers(1, 5.0));
    ASSERT_TRUE(ev.wait_for_readers(1, 5.0));
    ASSERT_TRUE(arena.wait_for_readers(1, 5.0));

    std::vector<hm::RobotState> robots(3);
    for (std::uint32_t i = 0; i < 3; ++i) {
      robots[i] = {};
      robots[i].robot_id = i + 1;
      robots[i].role = i == 0 ? hm::kRoleDog : hm::kRoleSheep;
      robots[i].x = 0.1 * (i + 1);
      robots[i].y = -0.2;
      robots[i].alive = true;
    }
    for (std::uint64_t k = 0; k < 50; ++k) {
      hm::WorldState s{};
      s.tick = k;
      s.stamp = hm::to_time(0.02 * static_cast<double>(k));
      s.session_id = 99;
      s.robots = herding_dds::borrow_sequence<hm::RobotStateSeq>(robots);
      ws.write(s);
      hm::VelocityCommand c{};
      c.robot_id = 1;
      c.tick = k;
      c.linear = 0.25;
      c.angular = -1.5;
      cmd.write(c);
      // Paces the fake world's ticks (keeps the reader's queue short), not a wait.
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    std::vector<std::int32_t> ids = {2, 3};
    std::vector<double> g = {0.5, 0.25}, a = {1.0, 2.0};
    hm::ImmuneSignal is{};
    is.sender = 1;
    is.level = hm::kLevelAllocation;
    is.tick = 49;
    is.target_sheep_id = 3;
    is.antibody_ids = herding_dds::borrow_sequence<hm::Int32Seq>(ids);
    is.affinities = herding_dds::borrow_sequence<hm::DoubleSeq>(g);
    is.concentrations = herding_dds::borrow_sequence<hm::DoubleSeq>(a);
    is.chosen_antibody = 3;
    sig.write(is);
    hm::EpisodeEvent e{};
    e.tick = 49;
    e.kind = hm::event::kEnded;
    char detail[] = "success";
    e.detail = detail;
    ev.write(e);
    hm::ArenaInfo ai{};
    ai.x_min = -1.1;
    ai.x_max = 1.1;
    ai.y_min = -0.9;
    ai.y_max = 0.9;
    ai.safety_zone.x = 0.8;
    ai.safety_zone.radius = 0.25;
    arena.write(ai);
    ASSERT_TRUE(herding_testing::poll_until([&] { return rec.stats().messages >= 103; }, 10.0))
        << rec.stats().messages;
    rec.stop();
  }
  const auto f = hr::McapReader::read(path);
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.profile, "ros2");
  ASSERT_EQ(f.channels.size(), 7u);
  for (const auto& [id, ch] : f.channels) {
    const YAML::Node qos = YAML::Load(ch.metadata.at("offered_qos_profiles"));
    ASSERT_TRUE(qos.IsSequence()) << ch.topic;
    EXPECT_EQ(qos[0]["reliability"].as<std::string>(), "reliable") << ch.topic;
    if (ch.topic == "/herding/arena_info") {
      EXPECT_EQ(qos[0]["durability"].as<std::string>(), "transient_local");
      EXPECT_EQ(qos[0]["depth"].as<int>(), 1);
    }
    if (ch.topic == "/herding/world_state") {
      EXPECT_EQ(qos[0]["durability"].as<std::string>(), "volatile");
      EXPECT_EQ(qos[0]["history"].as<std::string>(), "keep_last");
      EXPECT_EQ(qos[0]["depth"].as<int>(), 4);
      EXPECT_EQ(f.schemas.at(ch.schema_id).name, "herding_msgs/msg/WorldState");
    }
  }
  ASSERT_EQ(f.metadata.size(), 1u);
  EXPECT_EQ(f.metadata[0].name, "rosbag2");
  const YAML::Node bag = YAML::Load(f.metadata[0].metadata.at("serialized_metadata"));
  EXPECT_EQ(bag["version"].as<int>(), 9);
  EXPECT_EQ(bag["storage_identifier"].as<std::string>(), "mcap");
  EXPECT_EQ(bag["message_count"].as<std::size_t>(), f.messages.size());
  EXPECT_EQ(bag["relative_file_paths"][0].as<std::string>(),
            std::to_string(::getpid()) + "_bus.mcap");
  std::map<std::string, std::size_t> bag_counts;
  for (const auto& t : bag["topics_with_message_count"]) {
    EXPECT_EQ(t["topic_metadata"]["serialization_format"].as<std::string>(), "cdr");
    EXPECT_TRUE(t["topic_metadata"]["offered_qos_profiles"].IsSequence());
    bag_counts[t["topic_metadata"]["name"].as<std::string>()] =
        t["message_count"].as<std::size_t>();
  }
  EXPECT_EQ(bag_counts.size(), 7u);
  EXPECT_EQ(bag_counts["/herding/world_state"], 50u);
  EXPECT_EQ(bag_counts["/clock"], 0u);
  std::map<std::string, int> per_topic;
  for (const auto& m : f.messages) {
    const auto& ch = f.channels.at(m.channel_id);
    const auto& schema = f.schemas.at(ch.schema_id);
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(schema.encoding, "ros2msg");
    ASSERT_GE(m.data.size(), 4u);
    EXPECT_EQ(m.data[0], 0x00);  // CDR_LE encapsulation header as on the wire
    EXPECT_EQ(m.data[1], 0x01);
    const auto d = hr::CdrDecoder::of_schema(schema.encoding, schema.name, schema.data);
    nlohmann::json j;
    ASSERT_NO_THROW(j = d.decode(schema.name, m.data)) << ch.topic;
    ++per_topic[ch.topic];
    if (ch.topic == "/herding/world_state") {
      EXPECT_EQ(j["session_id"], 99);
      ASSERT_EQ(j["robots"].size(), 3u);
      EXPECT_DOUBLE_EQ(j["robots"][2]["x"].get<double>(), 0.1 * 3);
      EXPECT_EQ(j["robots"][0]["role"], hm::kRoleDog);
    } else if (ch.topic == "/herding/cmd_vel") {
      EXPECT_DOUBLE_EQ(j["angular"].get<double>(), -1.5);
    } else if (ch.topic == "/herding/immune_signal") {
      EXPECT_EQ(j["antibody_ids"], nlohmann::json({2, 3}));
      EXPECT_EQ(j["concentrations"][1], 2.0);
    } else if (ch.topic == "/herding/episode_event") {
      EXPECT_EQ(j["detail"], "success");
    } else if (ch.topic == "/herding/arena_info") {
      EXPECT_DOUBLE_EQ(j["safety_zone"]["radius"].get<double>(), 0.25);
    }
  }
  EXPECT_EQ(per_topic["/herding/world_state"], 50);
  EXPECT_EQ(per_topic["/herding/cmd_vel"], 50);
  EXPECT_EQ(per_topic["/herding/immune_signal"], 1);
  EXPECT_EQ(per_topic["/herding/episode_event"], 1);
  EXPECT_EQ(per_topic["/herding/arena_info"], 1);
  std::remove(path.c_str());
}

// Tests that taps get the recorded samples decoded, also without a file, and that only the
// tapped topics reach them.
TEST(BusRecorder, HandsRecordedSamplesToTaps) {
  herding_dds::Participant recorder_participant;
  herding_dds::Participant p;
  std::mutex mutex;
  std::vector<std::uint64_t> ticks;
  std::vector<std::int32_t> targets;
  hr::RecorderTaps taps;
  taps.on_world_state = [&](const hm::WorldState& s, dds_instance_handle_t) {
    std::lock_guard<std::mutex> lock(mutex);
    ticks.push_back(s.tick);
  };
  taps.on_immune_signal = [&](const hm::ImmuneSignal& s, dds_instance_handle_t) {
    std::lock_guard<std::mutex> lock(mutex);
    targets.push_back(s.target_sheep_id);
  };
  hr::BusRecorder rec(recorder_participant, "", hr::herding_topics(taps));
  herding_dds::Writer<hm::WorldState> ws(p, hm::topics::kWorldState, QosProfile::kState);
  herding_dds::Writer<hm::ImmuneSignal> sig(p, hm::topics::kImmuneSignal, QosProfile::kSignals);
  herding_dds::Writer<hm::Clock> clock(p, hm::topics::kClock, QosProfile::kState);
  ASSERT_TRUE(ws.wait_for_readers(1, 5.0));
  ASSERT_TRUE(sig.wait_for_readers(1, 5.0));
  ASSERT_TRUE(clock.wait_for_readers(1, 5.0));
  for (std::uint64_t k = 0; k < 5; ++k) {
    hm::WorldState s{};
    s.tick = k;
    ws.write(s);
    clock.write(hm::Clock{});
  }
  hm::ImmuneSignal is{};
  is.target_sheep_id = 12;
  sig.write(is);
  ASSERT_TRUE(herding_testing::poll_until([&] { return rec.stats().messages >= 11; }, 10.0));
  rec.stop();
  EXPECT_EQ(ticks, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(targets, std::vector<std::int32_t>{12});
}

// Tests that a topic listed twice, or one without a schema when recording to a file, is a
// clear error naming the topic (and that a file-less recorder needs no schemas).
TEST(BusRecorder, RejectsDuplicateTopicsAndMissingSchemas) {
  herding_dds::Participant participant;
  auto topics = hr::herding_topics();
  topics.push_back(topics.front());
  try {
    hr::BusRecorder rec(participant, "", topics);
    FAIL() << "duplicate accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rt/herding/world_state listed twice"), std::string::npos)
        << e.what();
  }
  std::vector<hr::RecordedTopic> no_schema = {
      hr::recorded_topic<hm::Clock>(hm::topics::kClock, QosProfile::kState, "")};
  no_schema[0].schema_msg.clear();
  try {
    hr::BusRecorder rec(participant, temp_path("no_schema.mcap"), no_schema);
    FAIL() << "missing schema accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no ros2msg schema for rosgraph_msgs::msg::dds_::Clock_ "
                                         "(topic rt/clock)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(hr::BusRecorder(participant, "", no_schema));
}
