#pragma once
#include <dds/dds.h>

namespace herding_dds {

// Maps a generated C type onto its idlc topic descriptor. Message packages specialise it:
//   template <> struct TypeSupport<my_msgs_msg_dds__Foo_> {
//     static const dds_topic_descriptor_t* descriptor() { return &my_msgs_msg_dds__Foo__desc; }
//   };
template <typename T>
struct TypeSupport;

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
