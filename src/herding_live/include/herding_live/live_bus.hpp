// The bus served live: every recorded topic as a Foxglove channel carrying the samples exactly
// as they crossed the wire (CDR, with the schemas bus.mcap has), plus the scene
// ("/herding/scene", foxglove.SceneUpdate in JSON) and the status ("/herding/live_status")
// drawn from them, and the sim time of the latest WorldState as the server's clock. It rides
// on a BusRecorder's taps, so serving adds no reader to the bus.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "herding_live/foxglove_server.hpp"
#include "herding_live/scene_builder.hpp"
#include "herding_recording/recorded_topic.hpp"

namespace herding_live {

class LiveBus {
 public:
  static constexpr const char* kSceneTopic = "/herding/scene";
  static constexpr const char* kStatusTopic = "/herding/live_status";

  // Starts the server (throws std::runtime_error if it cannot listen) with the scene and
  // status channels.
  explicit LiveBus(FoxgloveServerOptions options);

  // Adds a channel for each of `topics` and wraps its tap, so that every sample the recorder
  // takes is served too (then handed to the tap it had). Call before the recorder is made.
  void serve(std::vector<herding_recording::RecordedTopic>* topics);

  std::uint16_t port() const { return server_.port(); }
  // ws://ADDRESS:PORT, what Foxglove's "Open connection" takes.
  std::string url() const;
  // Clients subscribed to the scene: a live episode can wait for its watcher.
  std::size_t scene_subscribers() const { return server_.subscribers(scene_channel_); }
  ServerStats stats() const { return server_.stats(); }
  void stop() { server_.stop(); }

 private:
  void on_sample(FoxgloveServer::ChannelId channel, const herding_dds::SerializedSample& sample);
  void on_world_state(FoxgloveServer::ChannelId channel,
                      const herding_dds::SerializedSample& sample);

  std::string address_;
  FoxgloveServer server_;
  FoxgloveServer::ChannelId scene_channel_ = 0, status_channel_ = 0;
  std::mutex mutex_;  // scene_ (taps run on several receive threads)
  SceneBuilder scene_;
  // The log time of what is served: the sim time of the latest WorldState (ns).
  std::atomic<std::uint64_t> sim_time_ns_{0};
};

}  // namespace herding_live
