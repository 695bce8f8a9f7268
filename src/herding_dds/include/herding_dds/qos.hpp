#pragma once
#include <dds/dds.h>

#include <memory>
#include <string>
#include <vector>

namespace herding_dds {

// The workspace's named QoS profiles.
enum class QosProfile {
  kState,     // WorldState, Clock: reliable, keep last 4, volatile
  kCommands,  // VelocityCommand: reliable, keep last 1024 (keyless: all robots), volatile
  kSignals,   // ImmuneSignal: reliable, keep last 64 (keyless: all dogs), transient-local
  kLatched,   // ArenaInfo: reliable, transient-local, keep last 1 (late joiners get it)
  kEvents,    // EpisodeEvent: reliable, keep last 256, volatile
  // ROS 2 robots' odometry and poses: best-effort, keep last 1, volatile. A best-effort reader
  // matches both sensor-data (best-effort) and default-QoS (reliable) publishers.
  kSensorData,
};

struct QosOptions {
  // Automatic liveliness lease: a writer whose process dies is reported as not alive after
  // this long. Negative: Cyclone's default (infinite).
  double liveliness_lease_s = -1.0;
  // Requested/offered deadline between samples of an instance. Negative: none.
  double deadline_s = -1.0;
  // Overrides the profile's history depth when positive.
  int depth = 0;
  // Readers and writers of the same participant do not match (a dog does not hear its own
  // broadcast). Also keeps a write from running this participant's own listeners on the
  // writing thread, which can deadlock a listener that writes while holding its own lock.
  bool ignore_own_participant = false;
};

// An owned dds_qos_t.
class Qos {
 public:
  Qos(QosProfile profile, const QosOptions& options = {});
  const dds_qos_t* get() const { return qos_.get(); }
  // A writer's partitions (its implicit publisher's); none: the default partition only.
  // Never a topic's (DDS has no topic partition). writer_identities.hpp says what for.
  void set_partitions(const std::vector<std::string>& partitions);

 private:
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos_;
};

}  // namespace herding_dds
