// A small MCAP (https://mcap.dev, format version 0) writer with no library behind it.
//
// Layout: magic, Header, then the data section (Schema and Channel records as they are
// registered, Chunks of Message records each followed by its MessageIndex records, Metadata
// records between chunks), DataEnd with the data-section CRC, a Summary section (Schemas,
// Channels, Statistics, MetadataIndexes, ChunkIndexes),
// SummaryOffsets, Footer with the summary CRC, magic. CRC-32 is zlib's.
//
// Crash tolerance: a chunk is written and the file flushed when it grows past
// chunk_size_bytes or when flush_interval_s of log time passed since the chunk opened, so a
// process killed mid-run leaves a file whose complete chunks are readable (no summary).
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace herding_recording {

struct McapWriterOptions {
  // The Header's profile: "ros2" for ROS 2 bags (ros2msg schemas, cdr messages), as the bus
  // recorder writes; empty for none.
  std::string profile;
  std::string library = "herding_recording";  // the Header's library: who wrote the file
  std::size_t chunk_size_bytes = std::size_t{256} * 1024;
  std::uint64_t flush_interval_ns = 500'000'000;  // 0.5 s of log time
};

class McapWriter {
 public:
  // Opens (truncates) `path`.partial, which close() renames to `path`; throws
  // std::runtime_error naming the file on failure.
  explicit McapWriter(const std::string& path, McapWriterOptions options = {});
  ~McapWriter();  // close()s
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Returns the schema id (>= 1). Same name + encoding + data registered twice: same id.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  // Returns the channel id. schema_id 0: no schema.
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void write_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                     std::uint64_t publish_time_ns, const void* data, std::size_t size);
  // Writes a Metadata record (after the open chunk, which it closes), indexed in the summary.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  // Writes the open chunk (if any) and fflush()es.
  void flush();
  // Writes the last chunk, DataEnd, summary and footer. Idempotent.
  void close();

  std::uint64_t message_count() const { return message_count_; }
  // Messages written on `channel_id` so far.
  std::uint64_t channel_message_count(std::uint16_t channel_id) const {
    const auto it = channel_counts_.find(channel_id);
    return it == channel_counts_.end() ? 0 : it->second;
  }
  // Log times of the first and last message (0 before any).
  std::uint64_t start_ns() const { return start_ns_; }
  std::uint64_t end_ns() const { return end_ns_; }
  const std::string& path() const { return path_; }
  // Where the recording is until close(): `path` + ".partial".
  std::string partial_path() const { return path_ + ".partial"; }

 private:
  void write_raw(const void* data, std::size_t size);
  void close_chunk();
  // The summary section's records, by kind.
  std::vector<std::uint8_t> schema_records() const;
  std::vector<std::uint8_t> channel_records() const;
  std::vector<std::uint8_t> statistics_record() const;
  std::vector<std::uint8_t> chunk_index_records() const;
  std::vector<std::uint8_t> metadata_index_records() const;

  std::string path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;

  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::map<std::uint16_t, std::uint32_t> sequences_;

  // Open chunk.
  std::vector<std::uint8_t> chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool chunk_open_ = false;

  std::uint64_t message_count_ = 0;
  std::uint64_t start_ns_ = 0, end_ns_ = 0;
};

}  // namespace herding_recording
