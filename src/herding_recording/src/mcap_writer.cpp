#include "herding_recording/mcap_writer.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "herding_recording/mcap_format.hpp"

namespace herding_recording {

namespace mcap {
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size) {
  const auto* p = static_cast<const Bytef*>(data);
  // zlib takes uInt lengths: feed large buffers in pieces.
  while (size > 0) {
    const uInt n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = static_cast<std::uint32_t>(::crc32(crc, p, n));
    p += n;
    size -= n;
  }
  return crc;
}
}  // namespace mcap

using mcap::Buffer;

namespace {
void map_str(Buffer* b, const std::map<std::string, std::string>& m) {
  Buffer inner;
  for (const auto& [k, v] : m) {
    inner.str(k);
    inner.str(v);
  }
  b->u32(static_cast<std::uint32_t>(inner.size()));
  b->raw(inner.bytes().data(), inner.size());
}
}  // namespace

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : path_(path), options_(std::move(options)) {
  // Written under a temporary name and renamed by close(): `path` only ever names a finished
  // recording (or the previous one). A runner killed outright leaves `path`.partial, readable
  // up to its last flushed chunk.
  file_ = std::fopen(partial_path().c_str(), "wb");
  if (!file_) {
    throw std::runtime_error(partial_path() + ": cannot open for writing: " + std::strerror(errno));
  }
  write_raw(mcap::kMagic, sizeof(mcap::kMagic));
  Buffer header;
  header.str(options_.profile);
  header.str(options_.library);
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kHeader, header.bytes());
  write_raw(rec.data(), rec.size());
  std::fflush(file_);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() errors were already reported if called explicitly.
  }
}

void McapWriter::write_raw(const void* data, std::size_t size) {
  if (size == 0) return;
  if (std::fwrite(data, 1, size, file_) != size) {
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  }
  data_crc_ = mcap::crc32(data_crc_, data, size);
  offset_ += size;
}

static std::vector<std::uint8_t> schema_record(std::uint16_t id, const std::string& name,
                                               const std::string& encoding,
                                               const std::string& data) {
  Buffer b;
  b.u16(id);
  b.str(name);
  b.str(encoding);
  b.str(data);  // bytes: u32 length + content, same layout as a string
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kSchema, b.bytes());
  return rec;
}

static std::vector<std::uint8_t> channel_record(std::uint16_t id, std::uint16_t schema_id,
                                                const std::string& topic,
                                                const std::string& encoding,
                                                const std::map<std::string, std::string>& md) {
  Buffer b;
  b.u16(id);
  b.u16(schema_id);
  b.str(topic);
  b.str(encoding);
  map_str(&b, md);
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kChannel, b.bytes());
  return rec;
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  for (const auto& s : schemas_) {
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  }
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, data});
  // Outside chunks, ahead of any chunk that uses it.
  const auto rec = schema_record(id, name, encoding, data);
  write_raw(rec.data(), rec.size());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument("mcap: unknown schema id");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  const auto rec = channel_record(id, schema_id, topic, message_encoding, metadata);
  write_raw(rec.data(), rec.size());
  return id;
}

void McapWriter::write_message(std::uint16_t channel_id, std::uint64_t log_time_ns,
                               std::uint64_t publish_time_ns, const void* data, std::size_t size) {
  if (!file_) throw std::logic_error("mcap: write after close");
  if (channel_id == 0 || channel_id > channels_.size()) {
    throw std::invalid_argument("mcap: unknown channel id");
  }
  if (!chunk_open_) {
    chunk_open_ = true;
    chunk_start_ns_ = log_time_ns;
    chunk_end_ns_ = log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Buffer b;
  b.u16(channel_id);
  b.u32(sequences_[channel_id]++);
  b.u64(log_time_ns);
  b.u64(publish_time_ns);
  b.raw(data, size);
  mcap::append_record(&chunk_, mcap::kMessage, b.bytes());
  if (message_count_ == 0) {
    start_ns_ = end_ns_ = log_time_ns;
  }
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size_bytes ||
      chunk_end_ns_ - chunk_start_ns_ >= options_.flush_interval_ns) {
    flush();
  }
}

void McapWriter::add_metadata(const std::string& name,
                              const std::map<std::string, std::string>& metadata) {
  if (!file_) throw std::logic_error("mcap: metadata after close");
  close_chunk();
  Buffer b;
  b.str(name);
  map_str(&b, metadata);
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kMetadata, b.bytes());
  metadata_indexes_.push_back({offset_, rec.size(), name});
  write_raw(rec.data(), rec.size());
}

void McapWriter::close_chunk() {
  if (!chunk_open_) return;
  Buffer body;
  body.u64(chunk_start_ns_);
  body.u64(chunk_end_ns_);
  body.u64(chunk_.size());
  body.u32(mcap::crc32(0, chunk_.data(), chunk_.size()));
  body.str("");  // no compression
  body.u64(chunk_.size());
  body.raw(chunk_.data(), chunk_.size());
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kChunk, body.bytes());
  ChunkIndex index{chunk_start_ns_, chunk_end_ns_, offset_, rec.size(), {}, 0, chunk_.size()};
  write_raw(rec.data(), rec.size());

  // One MessageIndex per channel of the chunk, right after it.
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    Buffer mi;
    mi.u16(channel);
    mi.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      mi.u64(t);
      mi.u64(off);
    }
    std::vector<std::uint8_t> mrec;
    mcap::append_record(&mrec, mcap::kMessageIndex, mi.bytes());
    index.index_offsets[channel] = offset_;
    write_raw(mrec.data(), mrec.size());
  }
  index.index_length = offset_ - index_start;
  chunk_indexes_.push_back(index);
  chunk_.clear();
  chunk_index_.clear();
  chunk_open_ = false;
}

void McapWriter::flush() {
  if (!file_) return;
  close_chunk();
  std::fflush(file_);
}

namespace {

// A group of same-opcode records in the summary section, for its SummaryOffset record.
struct SummaryGroup {
  std::uint8_t opcode;
  std::uint64_t start, length;
};

std::vector<std::uint8_t> summary_offset_records(const std::vector<SummaryGroup>& groups) {
  std::vector<std::uint8_t> recs;
  for (const auto& g : groups) {
    Buffer b;
    b.u8(g.opcode);
    b.u64(g.start);
    b.u64(g.length);
    mcap::append_record(&recs, mcap::kSummaryOffset, b.bytes());
  }
  return recs;
}

}  // namespace

std::vector<std::uint8_t> McapWriter::schema_records() const {
  std::vector<std::uint8_t> recs;
  for (const auto& s : schemas_) {
    const auto r = schema_record(s.id, s.name, s.encoding, s.data);
    recs.insert(recs.end(), r.begin(), r.end());
  }
  return recs;
}

std::vector<std::uint8_t> McapWriter::channel_records() const {
  std::vector<std::uint8_t> recs;
  for (const auto& c : channels_) {
    const auto r = channel_record(c.id, c.schema_id, c.topic, c.message_encoding, c.metadata);
    recs.insert(recs.end(), r.begin(), r.end());
  }
  return recs;
}

std::vector<std::uint8_t> McapWriter::statistics_record() const {
  Buffer b;
  b.u64(message_count_);
  b.u16(static_cast<std::uint16_t>(schemas_.size()));
  b.u32(static_cast<std::uint32_t>(channels_.size()));
  b.u32(0);  // attachments
  b.u32(static_cast<std::uint32_t>(metadata_indexes_.size()));
  b.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  b.u64(start_ns_);
  b.u64(end_ns_);
  b.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
  for (const auto& [ch, n] : channel_counts_) {
    b.u16(ch);
    b.u64(n);
  }
  std::vector<std::uint8_t> rec;
  mcap::append_record(&rec, mcap::kStatistics, b.bytes());
  return rec;
}

std::vector<std::uint8_t> McapWriter::metadata_index_records() const {
  std::vector<std::uint8_t> recs;
  for (const auto& mi : metadata_indexes_) {
    Buffer b;
    b.u64(mi.offset);
    b.u64(mi.length);
    b.str(mi.name);
    mcap::append_record(&recs, mcap::kMetadataIndex, b.bytes());
  }
  return recs;
}

std::vector<std::uint8_t> McapWriter::chunk_index_records() const {
  std::vector<std::uint8_t> recs;
  for (const auto& ci : chunk_indexes_) {
    Buffer b;
    b.u64(ci.start_ns);
    b.u64(ci.end_ns);
    b.u64(ci.chunk_offset);
    b.u64(ci.chunk_length);
    b.u32(static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
    for (const auto& [ch, off] : ci.index_offsets) {
      b.u16(ch);
      b.u64(off);
    }
    b.u64(ci.index_length);
    b.str("");
    b.u64(ci.size);  // compressed size == uncompressed size (no compression)
    b.u64(ci.size);
    mcap::append_record(&recs, mcap::kChunkIndex, b.bytes());
  }
  return recs;
}

void McapWriter::close() {
  if (!file_) return;
  close_chunk();
  {
    Buffer b;
    b.u32(data_crc_);
    std::vector<std::uint8_t> rec;
    mcap::append_record(&rec, mcap::kDataEnd, b.bytes());
    write_raw(rec.data(), rec.size());
  }
  // Summary section; its CRC runs from here through the footer's offset fields.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::uint8_t> summary;
  std::vector<SummaryGroup> groups;
  auto group = [&](std::uint8_t opcode, const std::vector<std::uint8_t>& records) {
    if (records.empty()) return;
    groups.push_back({opcode, summary_start + summary.size(), records.size()});
    summary.insert(summary.end(), records.begin(), records.end());
  };
  group(mcap::kSchema, schema_records());
  group(mcap::kChannel, channel_records());
  group(mcap::kStatistics, statistics_record());
  group(mcap::kMetadataIndex, metadata_index_records());
  group(mcap::kChunkIndex, chunk_index_records());
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  const std::vector<std::uint8_t> recs = summary_offset_records(groups);
  summary.insert(summary.end(), recs.begin(), recs.end());
  // Footer: opcode, length, summary_start, summary_offset_start, then the CRC over everything
  // from summary_start up to (not including) the CRC field.
  Buffer footer;
  footer.u8(mcap::kFooter);
  footer.u64(8 + 8 + 4);
  footer.u64(summary.empty() ? 0 : summary_start);
  footer.u64(recs.empty() ? 0 : summary_offset_start);
  summary_crc = mcap::crc32(0, summary.data(), summary.size());
  summary_crc = mcap::crc32(summary_crc, footer.bytes().data(), footer.size());
  footer.u32(summary_crc);
  write_raw(summary.data(), summary.size());
  write_raw(footer.bytes().data(), footer.size());
  write_raw(mcap::kMagic, sizeof(mcap::kMagic));
  const bool ok = std::fflush(file_) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) throw std::runtime_error(partial_path() + ": flush failed");
  if (std::rename(partial_path().c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(partial_path() + ": cannot rename to " + path_ + ": " +
                             std::strerror(errno));
  }
}

}  // namespace herding_recording
