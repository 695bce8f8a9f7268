#pragma once
#include <dds/dds.h>

namespace herding_dds {

// Maps a generated C type onto its idlc topic descriptor. Message packages specialise it:
//   template <> struct TypeSupport<my_msgs_msg_dds__Foo_> {
//     static const dds_topic_descriptor_t* descriptor() { return &my_msgs_msg_dds__Foo__desc; }
//   };
template <typename T>
struct TypeSupport;

// A message type with T erased: for code that handles topics of several types alike (a
// recorder of serialized samples).
class TopicType {
 public:
  TopicType() = default;  // no type: name() is empty
  template <typename T>
  static TopicType of() {
    return TopicType(TypeSupport<T>::descriptor());
  }
  // The DDS type name, e.g. "herding_msgs::msg::dds_::WorldState_".
  const char* name() const { return descriptor_ ? descriptor_->m_typename : ""; }
  const dds_topic_descriptor_t* descriptor() const { return descriptor_; }
  bool operator==(const TopicType& other) const { return descriptor_ == other.descriptor_; }
  bool operator!=(const TopicType& other) const { return descriptor_ != other.descriptor_; }

 private:
  explicit TopicType(const dds_topic_descriptor_t* descriptor) : descriptor_(descriptor) {}
  const dds_topic_descriptor_t* descriptor_ = nullptr;
};

// Wraps a std::vector (or any contiguous range) as an idlc sequence for writing, without a copy.
// The sequence does not own the buffer (_release false); keep the range alive while writing.
template <typename Seq, typename Range>
Seq borrow_sequence(Range& range) {
  Seq seq{};
  seq._maximum = static_cast<uint32_t>(range.size());
  seq._length = static_cast<uint32_t>(range.size());
  seq._buffer = range.data();
  seq._release = false;
  return seq;
}

}  // namespace herding_dds
