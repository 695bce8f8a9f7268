#include "herding_recording/mcap_reader.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <set>

#include "herding_recording/mcap_format.hpp"

namespace herding_recording {

namespace {

class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size, std::string where)
      : p_(data), size_(size), where_(std::move(where)) {}
  std::uint64_t le(int n) {
    need(static_cast<std::size_t>(n));
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t n = u32();
    need(n);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::map<std::string, std::string> str_map() {
    const std::uint32_t n = u32();
    need(n);
    Cursor inner(p_ + pos_, n, where_);
    pos_ += n;
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      std::string k = inner.str();
      m[k] = inner.str();
    }
    return m;
  }
  void need(std::size_t n) const {
    if (pos_ + n > size_) {
      throw McapFormatError(where_ + ": field runs past the end of its record");
    }
  }
  const std::uint8_t* here() const { return p_ + pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  void skip(std::size_t n) {
    need(n);
    pos_ += n;
  }
  bool done() const { return pos_ == size_; }

 private:
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string where_;
};

std::string at(const std::string& name, std::uint64_t offset) {
  return name + ": offset " + std::to_string(offset);
}

struct RecordView {
  std::uint8_t opcode;
  std::uint64_t offset;  // of the opcode byte
  const std::uint8_t* body;
  std::uint64_t length;
};

// Splits [data, data+size) into records; stops at a cut-off record when allow_truncation.
std::vector<RecordView> split(const std::uint8_t* data, std::size_t size, std::uint64_t base,
                              const std::string& name, bool allow_truncation, bool* truncated) {
  std::vector<RecordView> out;
  std::size_t pos = 0;
  while (pos < size) {
    if (size - pos < 9) {
      if (allow_truncation) {
        *truncated = true;
        return out;
      }
      throw McapFormatError(at(name, base + pos) + ": record header cut off");
    }
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(data[pos + 1 + i]) << (8 * i);
    if (len > size - pos - 9) {
      if (allow_truncation) {
        *truncated = true;
        return out;
      }
      throw McapFormatError(at(name, base + pos) + ": record length " + std::to_string(len) +
                            " runs past the end");
    }
    out.push_back({data[pos], base + pos, data + pos + 9, len});
    pos += 9 + len;
  }
  return out;
}

void parse_message(const RecordView& r, const std::string& name, McapFile* file) {
  Cursor c(r.body, r.length, at(name, r.offset) + " Message");
  McapMessage m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time_ns = c.u64();
  m.publish_time_ns = c.u64();
  m.data.assign(c.here(), c.here() + c.remaining());
  if (!file->channels.count(m.channel_id)) {
    throw McapFormatError(at(name, r.offset) + ": Message on channel " +
                          std::to_string(m.channel_id) + " before its Channel record");
  }
  file->messages.push_back(std::move(m));
}

void parse_schema(const RecordView& r, const std::string& name, McapFile* file) {
  Cursor c(r.body, r.length, at(name, r.offset) + " Schema");
  McapSchema s;
  s.id = c.u16();
  s.name = c.str();
  s.encoding = c.str();
  s.data = c.str();
  if (s.id == 0) throw McapFormatError(at(name, r.offset) + ": Schema id 0 is reserved");
  file->schemas[s.id] = s;
}

void parse_channel(const RecordView& r, const std::string& name, McapFile* file) {
  Cursor c(r.body, r.length, at(name, r.offset) + " Channel");
  McapChannel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.str();
  ch.message_encoding = c.str();
  ch.metadata = c.str_map();
  if (ch.schema_id != 0 && !file->schemas.count(ch.schema_id)) {
    throw McapFormatError(at(name, r.offset) + ": Channel " + ch.topic + " uses unknown schema " +
                          std::to_string(ch.schema_id));
  }
  file->channels[ch.id] = ch;
}

// Schema, Channel and Message: the records a data section and a chunk both hold. False for
// any other opcode.
bool parse_data_record(const RecordView& r, const std::string& name, McapFile* file) {
  switch (r.opcode) {
    case mcap::kSchema:
      parse_schema(r, name, file);
      return true;
    case mcap::kChannel:
      parse_channel(r, name, file);
      return true;
    case mcap::kMessage:
      parse_message(r, name, file);
      return true;
    default:
      return false;
  }
}

// One file's top-level records in order, with what later records are checked against.
class McapParser {
 public:
  McapParser(const std::vector<std::uint8_t>& bytes, const std::string& name)
      : bytes_(bytes), name_(name) {}

  McapFile parse();

 private:
  void header(const RecordView& r);
  void record(const RecordView& r, bool first);
  void chunk(const RecordView& r);
  void data_end(const RecordView& r);
  void chunk_index(const RecordView& r);
  void footer(const RecordView& r);
  void check_indexes() const;

  const std::vector<std::uint8_t>& bytes_;
  const std::string& name_;
  McapFile file_;
  bool data_end_seen_ = false;
  bool footer_seen_ = false;
  std::set<std::uint64_t> chunk_offsets_;
  std::set<std::uint64_t> message_index_offsets_;
  struct PendingChunkIndex {
    std::uint64_t offset, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  std::vector<PendingChunkIndex> chunk_indexes_;
  std::set<std::uint64_t> metadata_offsets_;
  struct PendingMetadataIndex {
    std::uint64_t offset, metadata_offset;
  };
  std::vector<PendingMetadataIndex> metadata_indexes_;
  std::uint64_t summary_start_ = 0;
};

McapFile McapParser::parse() {
  constexpr std::size_t kMagicSize = sizeof(mcap::kMagic);
  if (bytes_.size() < kMagicSize || std::memcmp(bytes_.data(), mcap::kMagic, kMagicSize) != 0) {
    throw McapFormatError(name_ + ": does not start with the MCAP magic");
  }
  const bool end_magic =
      bytes_.size() >= 2 * kMagicSize &&
      std::memcmp(bytes_.data() + bytes_.size() - kMagicSize, mcap::kMagic, kMagicSize) == 0;
  const std::size_t body_end = end_magic ? bytes_.size() - kMagicSize : bytes_.size();
  bool truncated = false;
  const auto records = split(bytes_.data() + kMagicSize, body_end - kMagicSize, kMagicSize, name_,
                             !end_magic, &truncated);
  if (records.empty() || records.front().opcode != mcap::kHeader) {
    throw McapFormatError(name_ + ": first record is not a Header");
  }
  header(records.front());
  for (const auto& r : records) record(r, &r == &records.front());
  check_indexes();
  if (file_.has_summary && file_.statistics_message_count != file_.messages.size()) {
    throw McapFormatError(name_ + ": Statistics count " +
                          std::to_string(file_.statistics_message_count) + " but " +
                          std::to_string(file_.messages.size()) + " messages in the file");
  }
  file_.complete = end_magic && footer_seen_ && data_end_seen_ && !truncated;
  if (end_magic && !footer_seen_) throw McapFormatError(name_ + ": ends with magic but no Footer");
  return std::move(file_);
}

void McapParser::header(const RecordView& r) {
  Cursor c(r.body, r.length, name_ + " Header");
  file_.profile = c.str();
  file_.library = c.str();
}

void McapParser::record(const RecordView& r, bool first) {
  file_.opcodes.push_back(r.opcode);
  if (footer_seen_) throw McapFormatError(at(name_, r.offset) + ": record after the Footer");
  if (parse_data_record(r, name_, &file_)) return;
  switch (r.opcode) {
    case mcap::kHeader:
      if (!first) throw McapFormatError(at(name_, r.offset) + ": second Header");
      break;
    case mcap::kChunk:
      chunk(r);
      break;
    case mcap::kMessageIndex:
      message_index_offsets_.insert(r.offset);
      break;
    case mcap::kDataEnd:
      data_end(r);
      break;
    case mcap::kChunkIndex:
      chunk_index(r);
      break;
    case mcap::kStatistics: {
      Cursor c(r.body, r.length, at(name_, r.offset) + " Statistics");
      file_.statistics_message_count = c.u64();
      file_.has_summary = true;
      break;
    }
    case mcap::kFooter:
      footer(r);
      break;
    case mcap::kMetadata: {
      if (data_end_seen_) throw McapFormatError(at(name_, r.offset) + ": Metadata after DataEnd");
      Cursor c(r.body, r.length, at(name_, r.offset) + " Metadata");
      McapMetadata m;
      m.name = c.str();
      m.metadata = c.str_map();
      metadata_offsets_.insert(r.offset);
      file_.metadata.push_back(std::move(m));
      break;
    }
    case mcap::kMetadataIndex: {
      Cursor c(r.body, r.length, at(name_, r.offset) + " MetadataIndex");
      metadata_indexes_.push_back({r.offset, c.u64()});
      break;
    }
    default:
      break;  // other records (attachments, summary offsets) are not checked
  }
}

void McapParser::chunk(const RecordView& r) {
  if (data_end_seen_) throw McapFormatError(at(name_, r.offset) + ": Chunk after DataEnd");
  Cursor c(r.body, r.length, at(name_, r.offset) + " Chunk");
  c.u64();
  c.u64();
  const std::uint64_t uncompressed_size = c.u64();
  const std::uint32_t crc = c.u32();
  const std::string compression = c.str();
  const std::uint64_t n = c.u64();
  c.need(n);
  if (!compression.empty()) {
    throw McapFormatError(at(name_, r.offset) + ": compression '" + compression +
                          "' not supported by this reader");
  }
  if (n != uncompressed_size) {
    throw McapFormatError(at(name_, r.offset) + ": uncompressed chunk size mismatch");
  }
  if (crc != 0 && crc != mcap::crc32(0, c.here(), n)) {
    throw McapFormatError(at(name_, r.offset) + ": chunk CRC mismatch");
  }
  const std::uint64_t records_offset = r.offset + 9 + (r.length - c.remaining());
  bool inner_truncated = false;
  for (const auto& ir : split(c.here(), n, records_offset, name_, false, &inner_truncated)) {
    if (!parse_data_record(ir, name_, &file_)) {
      throw McapFormatError(at(name_, ir.offset) + ": opcode " + std::to_string(ir.opcode) +
                            " not allowed inside a chunk");
    }
  }
  chunk_offsets_.insert(r.offset);
  ++file_.chunk_count;
}

void McapParser::data_end(const RecordView& r) {
  Cursor c(r.body, r.length, at(name_, r.offset) + " DataEnd");
  const std::uint32_t crc = c.u32();
  if (crc != 0 && crc != mcap::crc32(0, bytes_.data(), r.offset)) {
    throw McapFormatError(at(name_, r.offset) + ": data section CRC mismatch");
  }
  data_end_seen_ = true;
  summary_start_ = r.offset + 9 + r.length;
}

void McapParser::chunk_index(const RecordView& r) {
  Cursor c(r.body, r.length, at(name_, r.offset) + " ChunkIndex");
  PendingChunkIndex ci;
  ci.offset = r.offset;
  c.u64();
  c.u64();
  ci.chunk_offset = c.u64();
  ci.chunk_length = c.u64();
  const std::uint32_t map_len = c.u32();
  for (std::uint32_t k = 0; k < map_len / 10; ++k) {
    const std::uint16_t ch = c.u16();
    ci.index_offsets[ch] = c.u64();
  }
  chunk_indexes_.push_back(ci);
  ++file_.chunk_index_count;
}

void McapParser::footer(const RecordView& r) {
  Cursor c(r.body, r.length, at(name_, r.offset) + " Footer");
  const std::uint64_t s_start = c.u64();
  c.u64();
  const std::uint32_t crc = c.u32();
  if (s_start != 0 && s_start != summary_start_) {
    throw McapFormatError(at(name_, r.offset) + ": Footer summary_start " +
                          std::to_string(s_start) + " is not where the summary begins (" +
                          std::to_string(summary_start_) + ")");
  }
  if (crc != 0 && s_start != 0) {
    const std::uint64_t crc_end = r.offset + 9 + 16;
    if (crc != mcap::crc32(0, bytes_.data() + s_start, crc_end - s_start)) {
      throw McapFormatError(at(name_, r.offset) + ": summary CRC mismatch");
    }
  }
  footer_seen_ = true;
}

// Chunk, message and metadata indexes point at records that are there.
void McapParser::check_indexes() const {
  for (const auto& mi : metadata_indexes_) {
    if (!metadata_offsets_.count(mi.metadata_offset)) {
      throw McapFormatError(at(name_, mi.offset) + ": MetadataIndex points at offset " +
                            std::to_string(mi.metadata_offset) + ", which is not a Metadata");
    }
  }
  for (const auto& ci : chunk_indexes_) {
    if (!chunk_offsets_.count(ci.chunk_offset)) {
      throw McapFormatError(at(name_, ci.offset) + ": ChunkIndex points at offset " +
                            std::to_string(ci.chunk_offset) + ", which is not a Chunk");
    }
    for (const auto& [ch, off] : ci.index_offsets) {
      if (!message_index_offsets_.count(off)) {
        throw McapFormatError(at(name_, ci.offset) + ": MessageIndex of channel " +
                              std::to_string(ch) + " not at offset " + std::to_string(off));
      }
    }
  }
}

}  // namespace

McapFile McapReader::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw McapFormatError(path + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  return parse(bytes, path);
}

McapFile McapReader::parse(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  return McapParser(bytes, name).parse();
}

}  // namespace herding_recording
