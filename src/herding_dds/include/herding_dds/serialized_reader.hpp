#pragma once
// A reader that hands out samples as they crossed the wire (CDR with its 4-byte encapsulation
// header) instead of deserialized: what a recorder writes to a file, without a decode and an
// encode per sample. A sample can still be decoded into its generated type on demand.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "herding_dds/entity.hpp"
#include "herding_dds/listeners.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/qos.hpp"
#include "herding_dds/type_support.hpp"

struct ddsi_serdata;  // Cyclone's reference-counted serialized sample

namespace herding_dds {

// One serialized sample and its sample info. Holds a reference on Cyclone's buffer (no copy),
// so it may be kept after the take that produced it; move-only.
class SerializedSample {
 public:
  SerializedSample() = default;
  SerializedSample(SerializedSample&& other) noexcept;
  SerializedSample& operator=(SerializedSample&& other) noexcept;
  SerializedSample(const SerializedSample&) = delete;
  SerializedSample& operator=(const SerializedSample&) = delete;
  ~SerializedSample();

  const dds_sample_info_t& info() const { return info_; }
  // False for a sample that only reports an instance state (disposed, no writers): no bytes.
  bool valid_data() const { return info_.valid_data && data_ != nullptr; }
  // The writer's source timestamp (ns since the epoch); 0 when it has none.
  std::uint64_t source_timestamp_ns() const {
    return info_.source_timestamp > 0 ? static_cast<std::uint64_t>(info_.source_timestamp) : 0;
  }
  TopicType type() const { return type_; }
  // Bytes on the wire, the encapsulation header included; 0 without data.
  std::size_t size() const;
  // Copies those bytes into `out` (resized to size()).
  void copy_to(std::vector<std::uint8_t>* out) const;

  // Deserializes into T (which must be the reader's type) and calls visit(const T&). Returns
  // false, without calling visit, for a sample without data or bytes that do not decode.
  template <typename T, typename Visitor>
  bool decode(Visitor&& visit) const {
    if (TopicType::of<T>() != type_) {
      throw std::logic_error(std::string("SerializedSample::decode: sample of ") + type_.name() +
                             " decoded as " + TopicType::of<T>().name());
    }
    if (!valid_data()) return false;
    T sample{};
    struct Free {
      T* sample;
      ~Free() { dds_sample_free(sample, TypeSupport<T>::descriptor(), DDS_FREE_CONTENTS); }
    } free_contents{&sample};
    if (!to_sample(&sample)) return false;
    visit(static_cast<const T&>(sample));
    return true;
  }

 private:
  friend class SerializedReader;
  SerializedSample(ddsi_serdata* data, const dds_sample_info_t& info, TopicType type)
      : data_(data), info_(info), type_(type) {}
  bool to_sample(void* sample) const;

  ddsi_serdata* data_ = nullptr;
  dds_sample_info_t info_{};
  TopicType type_;
};

// A reader of one topic whose samples stay serialized.
class SerializedReader {
 public:
  SerializedReader(const Participant& participant, const std::string& topic_name, TopicType type,
                   QosProfile profile, const QosOptions& options = {});
  SerializedReader(const SerializedReader&) = delete;
  SerializedReader& operator=(const SerializedReader&) = delete;

  // Calls visit(SerializedSample&) for every sample taken, oldest first, including those
  // without data (valid_data() false). The visitor may move a sample out to keep it. Returns
  // the number of samples taken.
  std::size_t take(const std::function<void(SerializedSample&)>& visit);
  // As Reader::listen: installs callbacks once; samples already waiting raise no
  // on_data_available, so call the handler once afterwards.
  void listen(ReaderCallbacks callbacks);

  std::uint32_t matched_writers() const;
  bool wait_for_writers(std::uint32_t count, double timeout_s) const {
    return poll_until([&] { return matched_writers() >= count; }, timeout_s);
  }
  dds_entity_t handle() const { return reader_.handle(); }
  const std::string& topic_name() const { return topic_name_; }
  TopicType type() const { return type_; }

 private:
  std::unique_ptr<ReaderCallbacks> callbacks_;  // outlives reader_ (declared first)
  std::string topic_name_;
  TopicType type_;
  Entity topic_;
  Entity reader_;
};

}  // namespace herding_dds
