#include "herding_dds/writer.hpp"

#include <mutex>

namespace herding_dds {
namespace detail {

dds_entity_t create_batching_writer(dds_entity_t participant, dds_entity_t topic,
                                    const dds_qos_t* qos, const dds_listener_t* listener) {
  // Process-wide switch, copied into each writer at creation: on only for this one. A writer
  // another thread creates meanwhile may batch too, which is harmless: write() flushes.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  dds_write_set_batch(true);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, listener);
  dds_write_set_batch(false);
  return writer;
}

}  // namespace detail
}  // namespace herding_dds
