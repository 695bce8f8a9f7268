// Reads and checks an MCAP file written by McapWriter (or any unchunked/uncompressed MCAP):
// magic at both ends, record framing, Header first, chunk CRCs, the data-section CRC in
// DataEnd, the summary CRC in the Footer, chunk, message and metadata indexes pointing at real
// records.
// A file cut short (a killed recorder) is read up to its last complete record and reported
// as not complete instead of failing.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace herding_recording {

class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> metadata;
};

struct McapFile {
  std::string profile, library;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;   // in file order
  std::vector<McapMetadata> metadata;  // Metadata records, in file order
  std::vector<std::uint8_t> opcodes;   // top-level record opcodes in file order
  std::size_t chunk_count = 0;
  std::size_t chunk_index_count = 0;
  std::uint64_t statistics_message_count = 0;
  bool has_summary = false;
  // False when the file ends before DataEnd/Footer/magic (truncated recording).
  bool complete = false;
};

class McapReader {
 public:
  // Throws McapFormatError naming the file, offset and what is wrong.
  static McapFile read(const std::string& path);
  static McapFile parse(const std::vector<std::uint8_t>& bytes, const std::string& name);
};

}  // namespace herding_recording
