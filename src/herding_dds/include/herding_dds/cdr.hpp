#pragma once
// CDR bytes as they cross the wire (a 4-byte encapsulation header, then the XCDR1 body) to
// and from a generated type, without a participant: what a reader does to a received sample.
// Decoding validates the bytes first with Cyclone's own normaliser (the check every received
// sample passes), so malformed input is refused instead of read out of bounds; it is the entry
// point of the CDR fuzz target (src/herding_fuzz).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "herding_dds/type_support.hpp"

namespace herding_dds {

// Little-endian XCDR1 with its encapsulation header (CDR_LE), as Cyclone writes @final types.
std::vector<std::uint8_t> encode_cdr(TopicType type, const void* sample);
// Decodes into *sample (zero-initialised storage of `type`); false, with *sample untouched,
// for bytes that are not a valid XCDR1 sample of `type` (XCDR2 is refused: see cdr.cpp). Free a
// decoded sample's contents with free_sample_contents.
bool decode_cdr(TopicType type, const std::uint8_t* data, std::size_t size, void* sample);
void free_sample_contents(TopicType type, void* sample);

// The typed forms: decode_cdr<T> calls visit(const T&) and frees the sample afterwards.
template <typename T>
std::vector<std::uint8_t> encode_cdr(const T& sample) {
  return encode_cdr(TopicType::of<T>(), &sample);
}
template <typename T, typename Visitor>
bool decode_cdr(const std::uint8_t* data, std::size_t size, Visitor&& visit) {
  T sample{};
  if (!decode_cdr(TopicType::of<T>(), data, size, &sample)) return false;
  struct Free {
    T* sample;
    ~Free() { free_sample_contents(TopicType::of<T>(), sample); }
  } free_contents{&sample};
  visit(static_cast<const T&>(sample));
  return true;
}

}  // namespace herding_dds
