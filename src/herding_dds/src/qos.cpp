#include "herding_dds/qos.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace herding_dds {

Qos::Qos(QosProfile profile, const QosOptions& options) : qos_(dds_create_qos(), dds_delete_qos) {
  if (!qos_) throw std::runtime_error("dds_create_qos failed: out of memory");
  dds_qos_t* q = qos_.get();
  int depth = 1;
  dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
  dds_reliability_kind_t reliability = DDS_RELIABILITY_RELIABLE;
  switch (profile) {
    case QosProfile::kState:
      depth = 4;
      break;
    case QosProfile::kCommands:
      // Keyless (as ROS 2 builds the .msg): every robot's commands share one instance, and
      // one writer may drive several robots. Deep enough for every robot's command of a tick.
      depth = 1024;
      break;
    case QosProfile::kSignals:
      // Transient-local: a dog whose reader matches a peer's writer only after the peer's last
      // broadcast (discovery still settling at tick 0) gets it from the writer's history,
      // instead of waiting out the peer timeout (a lockstep test saw exactly that). Keyless:
      // every dog's two levels share one instance, so several ticks of all of them.
      depth = 64;
      durability = DDS_DURABILITY_TRANSIENT_LOCAL;
      break;
    case QosProfile::kLatched:
      depth = 1;
      durability = DDS_DURABILITY_TRANSIENT_LOCAL;
      break;
    case QosProfile::kEvents:
      depth = 256;
      break;
    case QosProfile::kSensorData:
      depth = 1;
      reliability = DDS_RELIABILITY_BEST_EFFORT;
      break;
  }
  if (options.depth > 0) depth = options.depth;
  dds_qset_reliability(q, reliability, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, durability);
  if (durability == DDS_DURABILITY_TRANSIENT_LOCAL) {
    // What a late joiner gets is the writer's durability-service history, 1 sample per
    // instance by default, not its history depth: a dog matching late got only the newest of
    // a peer's signals, not the one of the tick it waited for. Keep as many as the history.
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  // Reliable keep-last: a slow reader loses old samples, never blocks the writer for long.
  dds_qset_resource_limits(q, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  if (options.liveliness_lease_s >= 0) {
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC,
                        static_cast<dds_duration_t>(options.liveliness_lease_s * 1e9));
  }
  if (options.ignore_own_participant) dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
  if (options.deadline_s >= 0) {
    dds_qset_deadline(q, static_cast<dds_duration_t>(options.deadline_s * 1e9));
  }
}

void Qos::set_partitions(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return;
  std::vector<const char*> names;
  for (const std::string& n : partitions) names.push_back(n.c_str());
  dds_qset_partition(qos_.get(), static_cast<uint32_t>(names.size()), names.data());
}

}  // namespace herding_dds
