// Records DDS topics to MCAP with the serialized samples exactly as they crossed the wire (CDR
// with its 4-byte encapsulation header, from herding_dds::SerializedReader), as a ROS 2 bag
// the way rosbag2's MCAP storage writes one: profile "ros2", channels with the ROS 2 topic
// names (the DDS name without "rt/", e.g. "/herding/world_state"), ros2msg schemas named by
// the ROS 2 type (RecordedTopic), cdr messages, each channel's offered_qos_profiles, and the
// "rosbag2" Metadata record at the end (rosbag2_metadata.hpp). The DDS name is kept in the
// channel metadata too ("dds_topic").
//
// Samples are taken and written where they arrive, in the readers' data-available listeners
// on Cyclone's receive thread: a thread of our own woken per sample cost a thread wake-up per
// message, which in lockstep is most of a tick's cost (docs/performance.md). The same samples
// can be handed to the application decoded (taps), so a runner needs no readers of its own.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "herding_dds/participant.hpp"
#include "herding_recording/recorded_topic.hpp"

namespace herding_recording {

class McapWriter;

struct RecorderStats {
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
};

struct BusRecorderOptions {
  std::string library = "herding_recording";  // the MCAP Header's library: who recorded
  int depth = 256;  // history of every reader (see RecordedTopic::profile)
};

class BusRecorder {
 public:
  // Creates a reader for every topic of `topics` on `participant` and writes to `mcap_path`
  // (empty: no file, taps only), as `mcap_path`.partial renamed when stop() closes it. Give
  // the recorder a participant without other readers or writers of those topics: its readers
  // keep a deeper history than the applications', and Cyclone refuses one topic with two QoS
  // in one participant. Throws std::invalid_argument for a topic listed twice or, when
  // recording to a file, without a ros2msg schema. Recording starts at once.
  BusRecorder(const herding_dds::Participant& participant, const std::string& mcap_path,
              std::vector<RecordedTopic> topics, BusRecorderOptions options = {});
  ~BusRecorder();  // stop()s
  BusRecorder(const BusRecorder&) = delete;
  BusRecorder& operator=(const BusRecorder&) = delete;

  // Writes what is buffered to the file, so a killed process keeps it (call it now and then:
  // the runner does, twice a second).
  void flush();
  // Takes what is pending, closes the MCAP file (summary, footer, rename); no tap is called
  // after it returns. Idempotent.
  void stop();
  // Readers currently matched to at least one writer, summed over topics.
  std::uint32_t matched_writers() const;
  // Writers of one topic this recorder's reader has matched (0 for a topic not recorded).
  std::uint32_t matched_writers(const std::string& dds_topic) const;
  // The participant GUID of a writer of `dds_topic` (a tap's `writer`), while it is matched.
  std::optional<std::string> writer_participant(const std::string& dds_topic,
                                                dds_instance_handle_t writer) const;
  // The partitions of that writer, while it is matched (herding_dds/writer_identities.hpp).
  std::optional<std::vector<std::string>> writer_partitions(const std::string& dds_topic,
                                                            dds_instance_handle_t writer) const;
  RecorderStats stats() const;
  // Takes and writes what is pending now, from the caller's thread (tests, final drain).
  void drain();

  struct Channel;  // one topic's reader (implementation detail)

 private:
  void take(Channel& channel);

  std::unique_ptr<McapWriter> writer_;
  // Declared before the readers, whose deletion waits for running listeners.
  mutable std::mutex mutex_;  // writer_, stats_, open_, error_, bytes_
  RecorderStats stats_;
  bool open_ = true;
  std::string error_;  // from a listener: reported by flush() and stop()
  std::vector<std::uint8_t> bytes_;
  std::string file_name_;  // of the recording, for the rosbag2 metadata
  // Taps run under this one (not mutex_): a tap may write to the bus, and the local delivery
  // of that sample runs a recorder listener on the same thread.
  std::recursive_mutex tap_mutex_;
  bool taps_on_ = true;
  std::vector<std::unique_ptr<Channel>> channels_;
};

}  // namespace herding_recording
