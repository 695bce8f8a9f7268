#pragma once
#include <dds/dds.h>

#include <memory>
#include <string>

#include "herding_dds/entity.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/listeners.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/qos.hpp"
#include "herding_dds/topic.hpp"

namespace herding_dds {

// A typed data writer on its own topic entity.
template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic_name, QosProfile profile,
         const QosOptions& options = {}, WriterCallbacks callbacks = {})
      : callbacks_(std::make_unique<WriterCallbacks>(std::move(callbacks))),
        topic_(participant, topic_name, Qos(profile, options)) {
    const Qos qos(profile, options);
    dds_listener_t* listener = make_listener(callbacks_.get());
    const dds_entity_t w = dds_create_writer(participant.handle(), topic_.handle(), qos.get(),
                                             listener);
    if (listener) dds_delete_listener(listener);
    check(w, ("dds_create_writer(" + topic_name + ")").c_str());
    writer_ = Entity(w);
  }

  void write(const T& sample) { check(dds_write(writer_.handle(), &sample), "dds_write"); }
  // Tells readers the instance of `key_sample` is gone (NOT_ALIVE_DISPOSED).
  void dispose(const T& key_sample) {
    check(dds_dispose(writer_.handle(), &key_sample), "dds_dispose");
  }
  void assert_liveliness() { check(dds_assert_liveliness(writer_.handle()), "dds_assert_liveliness"); }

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
  dds_entity_t handle() const { return writer_.handle(); }
  const std::string& topic_name() const { return topic_.name(); }

 private:
  std::unique_ptr<WriterCallbacks> callbacks_;  // outlives writer_ (declared first)
  Topic<T> topic_;
  Entity writer_;
};

}  // namespace herding_dds
