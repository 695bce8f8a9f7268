// Records every herding topic to MCAP with the serialized samples exactly as they crossed the
// wire (CDR with its 4-byte encapsulation header, taken with dds_takecdr), on a thread of its
// own. Channels use the ROS 2 topic names (the DDS name without "rt/", e.g.
// "/herding/world_state"), as rosbag2 and Foxglove show them; the DDS name is kept in the
// channel metadata ("dds_topic"). Schemas are herding_msgs' self-contained omgidl texts.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "herding_dds/participant.hpp"

namespace experiment_runner {

class McapWriter;

// "rt/herding/world_state" -> "/herding/world_state" (names without "rt/" get a leading "/").
std::string ros_topic_name(const std::string& dds_topic);

struct RecorderStats {
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
};

class BusRecorder {
 public:
  // Creates a reader for every topic of herding_msgs on `participant` and writes to
  // `mcap_path`. Give the recorder a participant of its own: its readers keep a deeper history
  // than the applications' topics, and Cyclone refuses one topic with two QoS in one
  // participant. Recording starts at once on a background thread.
  BusRecorder(const herding_dds::Participant& participant, const std::string& mcap_path);
  ~BusRecorder();  // stop()s
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  // Drains what is pending, closes the MCAP file (summary, footer). Idempotent.
  void stop();
  // Readers currently matched to at least one writer, summed over topics.
  std::uint32_t matched_writers() const;
  RecorderStats stats() const;
  // Takes and writes what is pending now, from the caller's thread (tests, final drain).
  void drain();

  struct Channel;  // one typed reader (implementation detail)

 private:
  void run();

  std::unique_ptr<McapWriter> writer_;
  std::vector<std::unique_ptr<Channel>> channels_;
  mutable std::mutex mutex_;  // writer_ and stats_
  RecorderStats stats_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  dds_entity_t waitset_ = 0;
};

}  // namespace experiment_runner
