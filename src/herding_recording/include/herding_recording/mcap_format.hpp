// MCAP record opcodes and little-endian serialization helpers shared by the writer and reader.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace herding_recording {
namespace mcap {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// zlib CRC-32 of a buffer, continuing from `crc`.
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size);

// Appends little-endian fields to a byte buffer.
class Buffer {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void raw(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  std::size_t size() const { return bytes_.size(); }
  std::vector<std::uint8_t>& bytes() { return bytes_; }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  // Overwrites a u32/u64 placed earlier (for length prefixes).
  void patch_u32(std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

// Wraps `body` as one record: opcode, u64 length, body.
inline void append_record(std::vector<std::uint8_t>* out, std::uint8_t opcode,
                          const std::vector<std::uint8_t>& body) {
  out->push_back(opcode);
  const std::uint64_t n = body.size();
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  out->insert(out->end(), body.begin(), body.end());
}

}  // namespace mcap
}  // namespace herding_recording
