#include "herding_dds/writer.hpp"

#include <mutex>

namespace herding_dds {
namespace detail {

dds_entity_t create_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                           const dds_listener_t* listener, Batching batching) {
  // Cyclone's batching switch is process-wide and copied into each writer at creation, so
  // every writer of ours is created under one lock: the switch is on only for the creation
  // of a batching writer, and no other writer can pick it up by accident.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  if (batching == Batching::kOff) return dds_create_writer(participant, topic, qos, listener);
  dds_write_set_batch(true);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, listener);
  dds_write_set_batch(false);
  return writer;
}

}  // namespace detail
}  // namespace herding_dds
