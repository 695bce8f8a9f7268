#include "herding_recording/bus_recorder.hpp"

#include <chrono>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/serialized_reader.hpp"
#include "herding_recording/mcap_writer.hpp"
#include "herding_recording/rosbag2_metadata.hpp"

namespace herding_recording {

namespace {
std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}
herding_dds::QosOptions deep(int depth) {
  herding_dds::QosOptions o;
  o.depth = depth;
  return o;
}
}  // namespace

struct BusRecorder::Channel {
  Channel(const herding_dds::Participant& p, const RecordedTopic& t, int depth)
      : tap(t.tap), reader(p, t.dds_topic, t.type, t.profile, deep(depth)) {}
  std::function<void(const herding_dds::SerializedSample&)> tap;
  herding_dds::SerializedReader reader;
  std::uint16_t channel_id = 0;
  std::string dds_topic;
  Rosbag2Topic bag_topic;  // what the rosbag2 metadata says of it (without the count)
};

BusRecorder::BusRecorder(const herding_dds::Participant& participant, const std::string& mcap_path,
                         std::vector<RecordedTopic> topics, BusRecorderOptions options) {
  std::set<std::string> seen;
  for (const RecordedTopic& t : topics) {
    if (!seen.insert(t.dds_topic).second) {
      throw std::invalid_argument("bus recorder: topic " + t.dds_topic + " listed twice");
    }
    if (!mcap_path.empty() && (t.schema_msg.empty() || t.ros2_type.empty())) {
      throw std::invalid_argument("bus recorder: no ros2msg schema for " +
                                  std::string(t.type.name()) + " (topic " + t.dds_topic + ")");
    }
  }
  if (!mcap_path.empty()) {
    McapWriterOptions mcap;
    mcap.profile = "ros2";
    mcap.library = options.library;
    writer_ = std::make_unique<McapWriter>(mcap_path, mcap);
    file_name_ = std::filesystem::path(mcap_path).filename().string();
  }
  for (const RecordedTopic& t : topics) {
    auto ch = std::make_unique<Channel>(participant, t, options.depth);
    if (writer_) {
      // As rosbag2's MCAP storage writes a topic: ros2msg schema named by the ROS 2 type,
      // cdr messages, the publishers' QoS; the DDS name too, for tools that look it up.
      ch->bag_topic = {ros_topic_name(t.dds_topic), t.ros2_type,
                       offered_qos_profiles_yaml(t.profile), 0};
      const auto schema = writer_->add_schema(t.ros2_type, "ros2msg", t.schema_msg);
      ch->channel_id =
          writer_->add_channel(schema, ch->bag_topic.name, "cdr",
                               {{"offered_qos_profiles", ch->bag_topic.offered_qos_profiles},
                                {"dds_topic", t.dds_topic}});
    }
    ch->dds_topic = t.dds_topic;
    channels_.push_back(std::move(ch));
  }
  // Listeners last: they use every member. What arrived before is taken at once.
  for (auto& ch : channels_) {
    Channel* c = ch.get();
    c->reader.listen(herding_dds::ReaderCallbacks{[this, c] { take(*c); }, {}, {}, {}});
  }
  drain();
}

BusRecorder::~BusRecorder() {
  try {
    stop();
  } catch (...) {
  }
}

void BusRecorder::take(Channel& ch) {
  std::vector<herding_dds::SerializedSample> to_tap;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    try {
      const std::uint64_t now = wall_ns();
      ch.reader.take([&](herding_dds::SerializedSample& sample) {
        if (!sample.valid_data()) return;  // an instance state change: nothing on the wire
        if (writer_) {
          sample.copy_to(&bytes_);
          const std::uint64_t publish =
              sample.source_timestamp_ns() > 0 ? sample.source_timestamp_ns() : now;
          writer_->write_message(ch.channel_id, now, publish, bytes_.data(), bytes_.size());
        }
        ++stats_.messages;
        stats_.bytes += sample.size();
        if (ch.tap) to_tap.push_back(std::move(sample));
      });
    } catch (const std::exception& e) {
      // Never into Cyclone's thread; flush() and stop() report it.
      if (error_.empty()) error_ = e.what();
    }
  }
  if (to_tap.empty()) return;  // untapped topics never wait for a running tap
  std::lock_guard<std::recursive_mutex> lock(tap_mutex_);
  for (const herding_dds::SerializedSample& sample : to_tap) {
    if (!taps_on_) break;
    try {
      ch.tap(sample);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> l(mutex_);
      if (error_.empty()) error_ = std::string("recorder tap: ") + e.what();
    }
  }
}

void BusRecorder::drain() {
  for (auto& ch : channels_) take(*ch);
}

void BusRecorder::flush() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!error_.empty()) throw std::runtime_error("bus recorder: " + error_);
  if (writer_) writer_->flush();
}

void BusRecorder::stop() {
  {
    std::lock_guard<std::recursive_mutex> lock(tap_mutex_);
    if (!taps_on_ && !open_) return;
    taps_on_ = false;
  }
  drain();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!open_) return;
  open_ = false;
  if (writer_) {
    // The metadata rosbag2 writes when it closes a bag: what `ros2 bag info` shows.
    Rosbag2Bag bag{
        file_name_, writer_->start_ns(), writer_->end_ns(), writer_->message_count(), {}};
    for (const auto& ch : channels_) {
      bag.topics.push_back(ch->bag_topic);
      bag.topics.back().message_count = writer_->channel_message_count(ch->channel_id);
    }
    writer_->add_metadata("rosbag2", {{"serialized_metadata", rosbag2_serialized_metadata(bag)}});
    writer_->close();
  }
  writer_.reset();
  if (!error_.empty()) throw std::runtime_error("bus recorder: " + error_);
}

std::uint32_t BusRecorder::matched_writers() const {
  std::uint32_t total = 0;
  for (const auto& ch : channels_) total += ch->reader.matched_writers();
  return total;
}

std::uint32_t BusRecorder::matched_writers(const std::string& dds_topic) const {
  for (const auto& ch : channels_) {
    if (ch->dds_topic == dds_topic) return ch->reader.matched_writers();
  }
  return 0;
}

std::optional<std::string> BusRecorder::writer_participant(const std::string& dds_topic,
                                                           dds_instance_handle_t writer) const {
  for (const auto& ch : channels_) {
    if (ch->dds_topic == dds_topic)
      return herding_dds::writer_participant_guid(ch->reader.handle(), writer);
  }
  return std::nullopt;
}

std::optional<std::vector<std::string>> BusRecorder::writer_partitions(
    const std::string& dds_topic, dds_instance_handle_t writer) const {
  for (const auto& ch : channels_) {
    if (ch->dds_topic == dds_topic)
      return herding_dds::writer_partitions(ch->reader.handle(), writer);
  }
  return std::nullopt;
}

RecorderStats BusRecorder::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace herding_recording
