#pragma once
#include <dds/dds.h>

#include <memory>
#include <string>
#include <vector>

#include "herding_dds/entity.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/listeners.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/qos.hpp"
#include "herding_dds/topic.hpp"

namespace herding_dds {

// Whether queue() may hold samples back until flush(), so that several samples written in a
// row (one command per robot of a sheep process, both levels of a dog's signal) leave in one
// packet per destination instead of one each.
enum class Batching { kOff, kOn };

namespace detail {
// Creates every Writer's entity; a batching one with Cyclone's write batching on.
dds_entity_t create_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos,
                           const dds_listener_t* listener, Batching batching);
}  // namespace detail

// A typed data writer on its own topic entity. `partitions`: where it publishes (none: the
// default partition; writer_identities.hpp).
template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic_name, QosProfile profile,
         const QosOptions& options = {}, WriterCallbacks callbacks = {},
         Batching batching = Batching::kOff, const std::vector<std::string>& partitions = {})
      : callbacks_(std::make_unique<WriterCallbacks>(std::move(callbacks))),
        batching_(batching),
        topic_(participant, topic_name, Qos(profile, options)) {
    Qos qos(profile, options);
    qos.set_partitions(partitions);
    dds_listener_t* listener = make_listener(callbacks_.get());
    const dds_entity_t w =
        detail::create_writer(participant.handle(), topic_.handle(), qos.get(), listener, batching);
    if (listener) dds_delete_listener(listener);
    check(w, ("dds_create_writer(" + topic_name + ")").c_str());
    writer_ = Entity(w);
  }

  // Writes and sends at once (with anything queue()d before).
  void write(const T& sample) {
    queue(sample);
    if (batching_ == Batching::kOn) flush();
  }
  // Writes; a batching writer sends it with the next flush() (or write()).
  void queue(const T& sample) { check(dds_write(writer_.handle(), &sample), "dds_write"); }
  void flush() { dds_write_flush(writer_.handle()); }
  // Tells readers the instance of `key_sample` is gone (NOT_ALIVE_DISPOSED).
  void dispose(const T& key_sample) {
    check(dds_dispose(writer_.handle(), &key_sample), "dds_dispose");
  }
  // Unregisters the instance of `key_sample`: a transient-local writer drops its history of it,
  // so a reader matching later gets none of it (a reused agent's last episode, issue 28).
  void unregister(const T& key_sample) {
    check(dds_unregister_instance(writer_.handle(), &key_sample), "dds_unregister_instance");
  }
  void assert_liveliness() {
    check(dds_assert_liveliness(writer_.handle()), "dds_assert_liveliness");
  }

  uint32_t matched_readers() const {
    dds_publication_matched_status_t status;
    check(dds_get_publication_matched_status(writer_.handle(), &status),
          "dds_get_publication_matched_status");
    return status.current_count;
  }
  // Waits until at least `count` readers matched, instead of sleeping and hoping.
  bool wait_for_readers(uint32_t count, double timeout_s) const {
    return poll_until([&] { return matched_readers() >= count; }, timeout_s);
  }
  // Waits until every matched reliable reader has acknowledged everything written so far
  // (false on timeout). Before a process exits: its last samples are then delivered, without
  // a guessed sleep.
  bool wait_for_acks(double timeout_s) const {
    const dds_return_t rc =
        dds_wait_for_acks(writer_.handle(), static_cast<dds_duration_t>(timeout_s * 1e9));
    if (rc == DDS_RETCODE_TIMEOUT) return false;
    check(rc, ("dds_wait_for_acks(" + topic_name() + ")").c_str());
    return true;
  }
  dds_entity_t handle() const { return writer_.handle(); }
  const std::string& topic_name() const { return topic_.name(); }

 private:
  std::unique_ptr<WriterCallbacks> callbacks_;  // outlives writer_ (declared first)
  Batching batching_ = Batching::kOff;
  Topic<T> topic_;
  Entity writer_;
};

}  // namespace herding_dds
