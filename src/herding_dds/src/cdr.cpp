#include "herding_dds/cdr.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsrt/endian.h>

#include <cstring>
#include <limits>
#include <stdexcept>

namespace herding_dds {

namespace {
constexpr std::size_t kHeaderBytes = 4;
// Cyclone's XCDR version number of CDR_BE/CDR_LE (CDR_ENC_VERSION_1 in its q_protocol.h).
constexpr std::uint32_t kXcdr1 = 1;

// Only XCDR1 (CDR_BE 0x0000, CDR_LE 0x0001) is accepted. Cyclone 0.10.x's normaliser checks
// only 4 bytes for each 8-byte value of an XCDR2 body (the alignment, not the size: fixed
// upstream in 11.0, commit 9dd9e7527), so a truncated XCDR2 sample passes it, is byte-swapped
// past the end of the buffer when big-endian, and read past it either way (fuzz_cdr, with
// that normaliser built with ASan: corpus/cdr/crash-xcdr2-be-truncated-uint64). Every writer
// of the workspace, and ROS 2's rmw_cyclonedds, writes XCDR1 for these @final types.
struct Encapsulation {
  bool valid = false;
  bool big_endian = false;
};
Encapsulation encapsulation_of(const std::uint8_t* header) {
  const unsigned id = (static_cast<unsigned>(header[0]) << 8) | header[1];
  Encapsulation e;
  if (id <= 0x0001) e = {true, id == 0x0000};
  return e;
}
}  // namespace

std::vector<std::uint8_t> encode_cdr(TopicType type, const void* sample) {
  if (!type.descriptor()) throw std::invalid_argument("encode_cdr: no topic type");
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, kXcdr1);
  dds_stream_writeLE(&os, static_cast<const char*>(sample), type.descriptor()->m_ops);
  std::vector<std::uint8_t> out(kHeaderBytes + os.x.m_index);
  out[1] = 0x01;  // CDR_LE
  if (os.x.m_index > 0) std::memcpy(out.data() + kHeaderBytes, os.x.m_buffer, os.x.m_index);
  dds_ostreamLE_fini(&os);
  return out;
}

bool decode_cdr(TopicType type, const std::uint8_t* data, std::size_t size, void* sample) {
  if (!type.descriptor()) throw std::invalid_argument("decode_cdr: no topic type");
  if (data == nullptr || size < kHeaderBytes) return false;
  if (size - kHeaderBytes > std::numeric_limits<std::uint32_t>::max()) return false;
  const Encapsulation e = encapsulation_of(data);
  if (!e.valid) return false;
  const bool bswap = e.big_endian != (DDSRT_ENDIAN == DDSRT_BIG_ENDIAN);
  // The normaliser swaps in place and reads aligned words: a copy of the body in new storage.
  // Every herding type serializes to at least one byte; an empty body would also hand the
  // normaliser a null buffer (found by fuzz_cdr: corpus/cdr/crash-empty-body).
  if (size == kHeaderBytes) return false;
  std::vector<std::uint8_t> body(data + kHeaderBytes, data + size);
  const auto body_size = static_cast<std::uint32_t>(body.size());
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(reinterpret_cast<char*>(body.data()), &offset, body_size, bswap,
                                kXcdr1, type.descriptor()->m_ops) == nullptr) {
    return false;
  }
  dds_istream_t is;
  dds_istream_init(&is, body_size, body.data(), kXcdr1);
  dds_stream_read(&is, static_cast<char*>(sample), type.descriptor()->m_ops);
  dds_istream_fini(&is);
  return true;
}

void free_sample_contents(TopicType type, void* sample) {
  dds_sample_free(sample, type.descriptor(), DDS_FREE_CONTENTS);
}

}  // namespace herding_dds
