#include "recording_judge.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "herding_msgs/msgs.hpp"
#include "herding_recording/cdr_decoder.hpp"
#include "herding_recording/mcap_reader.hpp"
#include "herding_recording/recorded_topic.hpp"

namespace experiment_runner {

namespace hm = herding_msgs;
namespace hr = herding_recording;

namespace {

// A fleet's WorldState stamps are the system clock (seconds since 1970); a simulated world's
// start at 0. Anything past a year is a wall-clock stamp.
constexpr double kWallClockStampS = 365.0 * 24 * 3600;

double seconds_of(const nlohmann::json& time) {
  return time.at("sec").get<double>() + 1e-9 * time.at("nanosec").get<double>();
}

// The recording's channels of one topic, each with a decoder of its schema.
struct TopicChannels {
  std::map<std::uint16_t, std::shared_ptr<hr::CdrDecoder>> decoders;
  std::map<std::uint16_t, std::string> type_names;
};

class Judge {
 public:
  Judge(std::string path, const EpisodePlan& plan)
      : path_(std::move(path)),
        plan_(plan),
        monitor_(
            std::make_unique<EpisodeMonitor>(plan, "recording", EpisodeMonitor::kSignalLagTicks)) {}

  JudgedRecording run() {
    hr::McapFile file;
    try {
      file = hr::McapReader::read(path_);
    } catch (const std::exception& e) {
      throw RecordingError(std::string(e.what()));
    }
    map_channels(file);
    if (world_.decoders.empty()) {
      throw RecordingError(path_ + ": no " + hr::ros_topic_name(hm::topics::kWorldState) +
                           " channel: nothing to judge");
    }
    std::vector<const hr::McapMessage*> messages;
    for (const hr::McapMessage& m : file.messages) messages.push_back(&m);
    std::stable_sort(messages.begin(), messages.end(),
                     [](const auto* a, const auto* b) { return a->log_time_ns < b->log_time_ns; });
    for (const hr::McapMessage* m : messages) {
      if (monitor_->finished()) break;
      feed(*m);
    }
    if (world_states_ == 0) throw RecordingError(path_ + ": no WorldState recorded");
    if (!monitor_->finished()) {
      std::ostringstream why;
      why << "the recording ends at " << monitor_->time_s() << " s of "
          << plan_.scenario.time_limit_s << " s, before an outcome";
      monitor_->abort(Outcome::kInterrupted, why.str());
    }
    JudgedRecording judged;
    judged.recording = {{"path", path_},
                        {"library", file.library},
                        {"complete", file.complete},
                        {"messages", file.messages.size()},
                        {"world_states", world_states_},
                        {"session_id", session_id_.value_or(0)},
                        {"other_session_states", other_session_states_},
                        {"states_after_world_ended", states_after_end_},
                        {"states_before_every_robot_seen", states_before_every_robot_seen_},
                        {"time", wall_clock_.value_or(false)
                                     ? "ros time from the first WorldState with every robot seen"
                                     : "sim time"}};
    judged.monitor = std::move(monitor_);
    return judged;
  }

 private:
  void map_channels(const hr::McapFile& file) {
    const std::map<std::string, TopicChannels*> wanted = {
        {hr::ros_topic_name(hm::topics::kWorldState), &world_},
        {hr::ros_topic_name(hm::topics::kImmuneSignal), &signals_},
        {hr::ros_topic_name(hm::topics::kEpisodeEvent), &events_},
        {hr::ros_topic_name(hm::topics::kArenaInfo), &arena_}};
    for (const auto& [id, channel] : file.channels) {
      const auto topic = wanted.find(channel.topic);
      if (topic == wanted.end()) continue;
      const auto schema = file.schemas.find(channel.schema_id);
      // ros2msg: a ROS 2 bag (bus.mcap now, or rosbag2's); omgidl: bus.mcap before it was one.
      if (schema == file.schemas.end() ||
          (schema->second.encoding != "ros2msg" && schema->second.encoding != "omgidl") ||
          channel.message_encoding != "cdr") {
        throw RecordingError(path_ + ": " + channel.topic +
                             ": needs a ros2msg or omgidl schema and cdr messages to be read");
      }
      try {
        topic->second->decoders[id] = std::make_shared<hr::CdrDecoder>(hr::CdrDecoder::of_schema(
            schema->second.encoding, schema->second.name, schema->second.data));
      } catch (const std::exception& e) {
        throw RecordingError(path_ + ": " + channel.topic + ": schema: " + e.what());
      }
      topic->second->type_names[id] = schema->second.name;
    }
  }

  // The sample decoded, if `m` is of one of `channels`.
  std::optional<nlohmann::json> decode(const TopicChannels& channels,
                                       const hr::McapMessage& m) const {
    const auto decoder = channels.decoders.find(m.channel_id);
    if (decoder == channels.decoders.end()) return std::nullopt;
    try {
      return decoder->second->decode(channels.type_names.at(m.channel_id), m.data);
    } catch (const std::exception& e) {
      throw RecordingError(path_ + ": message " + std::to_string(m.sequence) + " of channel " +
                           std::to_string(m.channel_id) + ": " + e.what());
    }
  }

  void feed(const hr::McapMessage& m) {
    if (auto w = decode(world_, m)) return on_world_state(*w);
    if (auto s = decode(signals_, m)) return on_signal(*s);
    if (auto e = decode(events_, m)) return on_event(*e);
    if (auto a = decode(arena_, m)) return check_arena(*a);
  }

  void on_world_state(const nlohmann::json& w) {
    const auto session = w.at("session_id").get<std::uint32_t>();
    if (!session_id_) session_id_ = session;
    if (session != *session_id_) {
      ++other_session_states_;
      return;
    }
    if (world_ended_) {
      ++states_after_end_;
      return;
    }
    const double stamp_s = seconds_of(w.at("stamp"));
    if (!wall_clock_) wall_clock_ = stamp_s > kWallClockStampS;
    WorldObs obs;
    obs.tick = w.at("tick").get<std::uint64_t>();
    bool every_robot_seen = true;
    for (const nlohmann::json& r : w.at("robots")) {
      obs.robots.push_back({r.at("robot_id").get<std::uint32_t>(),
                            r.at("role").get<int>() == hm::kRoleDog ? Role::kDog : Role::kSheep,
                            r.at("x").get<double>(), r.at("y").get<double>(),
                            r.at("yaw").get<double>(), r.at("alive").get<bool>()});
      every_robot_seen = every_robot_seen && obs.robots.back().alive;
    }
    // A fleet's episode starts once the camera (or odometry) has seen every robot: before, the
    // bridge lists them not alive at the origin, which is the zone's centre in some scenarios.
    // Its ticks count published states only, so they count from there too.
    if (*wall_clock_ && !first_tick_ && !every_robot_seen) {
      ++states_before_every_robot_seen_;
      return;
    }
    if (!first_tick_) {
      first_tick_ = *wall_clock_ ? obs.tick : 0;
      first_stamp_s_ = *wall_clock_ ? stamp_s : 0.0;
    }
    obs.tick -= *first_tick_;
    obs.time_s = stamp_s - first_stamp_s_;
    ++world_states_;
    monitor_->observe(obs);
  }

  // As a DDS episode takes them: allocation and motion levels only.
  void on_signal(const nlohmann::json& s) {
    const int level = s.at("level").get<int>();
    if (level != hm::kLevelAllocation && level != hm::kLevelMotion) return;
    monitor_->note_signal(s.at("sender").get<std::uint32_t>(), s.at("tick").get<std::uint64_t>(),
                          level == hm::kLevelMotion, s.at("target_sheep_id").get<std::uint32_t>(),
                          s.at("chosen_antibody").get<std::int32_t>());
  }

  // A lost controller or a missed deadline is a fault of the episode, as in a DDS episode; the
  // world's ENDED closes it.
  void on_event(const nlohmann::json& e) {
    const int kind = e.at("kind").get<int>();
    if (kind == hm::event::kEnded && e.at("robot_id").get<std::uint32_t>() == 0) {
      world_ended_ = session_id_.has_value();
      return;
    }
    const bool lost = kind == hm::event::kControllerLost;
    if (!lost && kind != hm::event::kCommandDeadlineMissed) return;
    monitor_->note_fault(
        lost ? "controller_lost" : "deadline_missed", 1,
        wall_clock_.value_or(false) ? monitor_->time_s() : seconds_of(e.at("stamp")),
        {{"tick", e.at("tick")}, {"robot_id", e.at("robot_id")}, {"detail", e.at("detail")}});
  }

  // The zone and bounds the run had must be the scenario's: judged against another zone, the
  // outcome would mean nothing.
  void check_arena(const nlohmann::json& a) const {
    const herding_geometry::ArenaConfig& arena = plan_.scenario.arena;
    const nlohmann::json& zone = a.at("safety_zone");
    const double recorded[] = {zone.at("x").get<double>(),      zone.at("y").get<double>(),
                               zone.at("radius").get<double>(), a.at("x_min").get<double>(),
                               a.at("x_max").get<double>(),     a.at("y_min").get<double>(),
                               a.at("y_max").get<double>()};
    const double expected[] = {arena.safety_zone.x_m,      arena.safety_zone.y_m,
                               arena.safety_zone.radius_m, arena.bounds.x_min_m,
                               arena.bounds.x_max_m,       arena.bounds.y_min_m,
                               arena.bounds.y_max_m};
    const char* names[] = {"safety_zone.x", "safety_zone.y", "safety_zone.radius", "x_min", "x_max",
                           "y_min",         "y_max"};
    for (std::size_t i = 0; i < std::size(names); ++i) {
      if (std::fabs(recorded[i] - expected[i]) > 1e-6) {
        std::ostringstream why;
        why << path_ << ": " << hr::ros_topic_name(hm::topics::kArenaInfo) << ": " << names[i]
            << " is " << recorded[i] << " m, the scenario's (seed " << plan_.seeds.episode << ") "
            << expected[i] << " m: judge with the scenario and seed the run used";
        throw RecordingError(why.str());
      }
    }
  }

  std::string path_;
  const EpisodePlan& plan_;
  std::unique_ptr<EpisodeMonitor> monitor_;
  TopicChannels world_, signals_, events_, arena_;
  std::optional<std::uint32_t> session_id_;
  std::optional<bool> wall_clock_;           // from the first WorldState's stamp
  std::optional<std::uint64_t> first_tick_;  // of the first state judged
  double first_stamp_s_ = 0.0;
  std::uint64_t states_before_every_robot_seen_ = 0;
  bool world_ended_ = false;
  std::uint64_t world_states_ = 0, other_session_states_ = 0, states_after_end_ = 0;
};

}  // namespace

JudgedRecording judge_recording(const std::string& mcap_path, const EpisodePlan& plan) {
  return Judge(mcap_path, plan).run();
}

}  // namespace experiment_runner
