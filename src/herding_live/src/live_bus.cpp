#include "herding_live/live_bus.hpp"

#include <utility>

namespace herding_live {

namespace hm = herding_msgs;
using herding_dds::SerializedSample;
using herding_dds::TopicType;

namespace {

std::uint64_t nanoseconds(const hm::Time& t) {
  return static_cast<std::uint64_t>(t.sec) * 1'000'000'000ULL + t.nanosec;
}

}  // namespace

LiveBus::LiveBus(FoxgloveServerOptions options)
    : address_(options.address), server_(std::move(options)) {
  scene_channel_ = server_.add_channel({kSceneTopic, "json", SceneBuilder::kSceneSchemaName,
                                        "jsonschema", SceneBuilder::scene_schema(), false});
  status_channel_ = server_.add_channel({kStatusTopic, "json", SceneBuilder::kStatusSchemaName,
                                         "jsonschema", SceneBuilder::status_schema(), false});
}

std::string LiveBus::url() const {
  const bool v6 = address_.find(':') != std::string::npos;
  return "ws://" + (v6 ? "[" + address_ + "]" : address_) + ":" + std::to_string(port());
}

void LiveBus::serve(std::vector<herding_recording::RecordedTopic>* topics) {
  for (herding_recording::RecordedTopic& t : *topics) {
    // The channel bus.mcap has for it: ROS 2 name, CDR, the type's ros2msg definition.
    const auto channel = server_.add_channel({herding_recording::ros_topic_name(t.dds_topic), "cdr",
                                              t.ros2_type, "ros2msg", t.schema_msg,
                                              t.profile == herding_dds::QosProfile::kLatched});
    const bool world_state = t.type == TopicType::of<hm::WorldState>();
    auto tap = std::move(t.tap);
    t.tap = [this, channel, world_state, tap = std::move(tap)](const SerializedSample& sample) {
      if (world_state) {
        on_world_state(channel, sample);
      } else {
        on_sample(channel, sample);
      }
      if (tap) tap(sample);
    };
  }
}

void LiveBus::on_sample(FoxgloveServer::ChannelId channel, const SerializedSample& sample) {
  if (sample.type() == TopicType::of<hm::ArenaInfo>()) {
    sample.decode<hm::ArenaInfo>([this](const hm::ArenaInfo& a) {
      std::lock_guard<std::mutex> lock(mutex_);
      scene_.set_arena(a);
    });
  } else if (sample.type() == TopicType::of<hm::ImmuneSignal>()) {
    sample.decode<hm::ImmuneSignal>([this](const hm::ImmuneSignal& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      scene_.note_signal(s);
    });
  }
  std::vector<std::uint8_t> bytes;
  sample.copy_to(&bytes);
  server_.publish(channel, sim_time_ns_.load(), bytes.data(), bytes.size());
}

// The state first, then the scene and status drawn from it, all stamped with its sim time,
// then the clock moves there.
void LiveBus::on_world_state(FoxgloveServer::ChannelId channel, const SerializedSample& sample) {
  std::string scene, status;
  std::uint64_t stamp_ns = 0;
  // Drawn only for someone: a live run nobody watches costs a decode per state, no more.
  const bool draw_scene = server_.subscribers(scene_channel_) > 0;
  const bool draw_status = server_.subscribers(status_channel_) > 0;
  const bool decoded = sample.decode<hm::WorldState>([&](const hm::WorldState& w) {
    stamp_ns = nanoseconds(w.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    if (draw_scene) scene = scene_.scene(w).dump();
    if (draw_status) status = scene_.status(w).dump();
  });
  if (!decoded) return;
  sim_time_ns_.store(stamp_ns);
  std::vector<std::uint8_t> bytes;
  sample.copy_to(&bytes);
  server_.publish(channel, stamp_ns, bytes.data(), bytes.size());
  if (draw_scene) server_.publish(scene_channel_, stamp_ns, scene.data(), scene.size());
  if (draw_status) server_.publish(status_channel_, stamp_ns, status.data(), status.size());
  server_.broadcast_time(stamp_ns);
}

}  // namespace herding_live
