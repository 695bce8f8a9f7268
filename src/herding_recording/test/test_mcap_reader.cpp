#include "herding_recording/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "herding_recording/mcap_format.hpp"
#include "herding_recording/mcap_writer.hpp"

namespace hr = herding_recording;

namespace {
std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/" + std::to_string(::getpid()) + "_" + name;
}
std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// Writes 3 channels x 200 messages in small chunks.
std::string write_sample(const std::string& name, std::size_t chunk_bytes = 2048) {
  const std::string path = temp_path(name);
  hr::McapWriterOptions o;
  o.chunk_size_bytes = chunk_bytes;
  hr::McapWriter w(path, o);
  const auto s1 = w.add_schema("pkg::msg::dds_::A_", "omgidl", "module pkg { struct A_ {}; };");
  const auto s2 = w.add_schema("pkg::msg::dds_::B_", "omgidl", "x");
  EXPECT_EQ(w.add_schema("pkg::msg::dds_::A_", "omgidl", "module pkg { struct A_ {}; };"), s1);
  const auto c1 = w.add_channel(s1, "/a", "cdr", {{"dds_topic", "rt/a"}});
  const auto c2 = w.add_channel(s2, "/b", "cdr");
  const auto c3 = w.add_channel(s1, "/c", "cdr");
  for (std::uint32_t i = 0; i < 200; ++i) {
    const std::uint8_t payload[8] = {0, 1, 0, 0, static_cast<std::uint8_t>(i), 0, 0, 0};
    w.write_message(c1, 1000 + i, 900 + i, payload, sizeof(payload));
    w.write_message(c2, 1000 + i, 900 + i, payload, 4);
    w.write_message(c3, 1000 + i, 900 + i, payload, 6);
  }
  w.close();
  return path;
}
}  // namespace

// Tests that a written file starts and ends with the magic, has the record order the spec
// asks for (Header first, DataEnd before the summary, Footer last) and gives back every
// schema, channel and message with its content.
TEST(McapReader, RoundTripsLayoutAndContent) {
  const auto path = write_sample("roundtrip.mcap");
  const auto bytes = slurp(path);
  ASSERT_GE(bytes.size(), 16u);
  EXPECT_EQ(0, std::memcmp(bytes.data(), hr::mcap::kMagic, 8));
  EXPECT_EQ(0, std::memcmp(bytes.data() + bytes.size() - 8, hr::mcap::kMagic, 8));

  const auto f = hr::McapReader::read(path);
  EXPECT_TRUE(f.complete);
  EXPECT_TRUE(f.has_summary);
  EXPECT_EQ(f.profile, "");  // McapWriterOptions' default: no profile
  ASSERT_EQ(f.schemas.size(), 2u);
  ASSERT_EQ(f.channels.size(), 3u);
  EXPECT_EQ(f.channels.at(1).topic, "/a");
  EXPECT_EQ(f.channels.at(1).metadata.at("dds_topic"), "rt/a");
  EXPECT_EQ(f.channels.at(2).schema_id, 2);
  ASSERT_EQ(f.messages.size(), 600u);
  EXPECT_EQ(f.statistics_message_count, 600u);
  EXPECT_GT(f.chunk_count, 5u);  // small chunks: flushed often
  EXPECT_EQ(f.chunk_index_count, f.chunk_count);
  EXPECT_EQ(f.messages[3].data.size(), 8u);
  EXPECT_EQ(f.messages[3].data[4], 1);
  EXPECT_EQ(f.messages[3].log_time_ns, 1001u);
  EXPECT_EQ(f.messages[3].publish_time_ns, 901u);
  EXPECT_EQ(f.messages[3].sequence, 1u);

  ASSERT_FALSE(f.opcodes.empty());
  EXPECT_EQ(f.opcodes.front(), hr::mcap::kHeader);
  EXPECT_EQ(f.opcodes.back(), hr::mcap::kFooter);
  const auto data_end = std::find(f.opcodes.begin(), f.opcodes.end(), hr::mcap::kDataEnd);
  ASSERT_NE(data_end, f.opcodes.end());
  EXPECT_EQ(std::count(data_end, f.opcodes.end(), hr::mcap::kChunk), 0);
  EXPECT_GT(std::count(data_end, f.opcodes.end(), hr::mcap::kChunkIndex), 0);
  EXPECT_GT(std::count(data_end, f.opcodes.end(), hr::mcap::kSummaryOffset), 0);
  std::remove(path.c_str());
}

// Tests that Metadata records (rosbag2's, written by the bus recorder at the end) are read back
// with their map, between chunks, counted in Statistics and indexed in the summary, and the
// profile given is the Header's.
TEST(McapReader, RoundTripsMetadataRecordsAndProfile) {
  const std::string path = temp_path("metadata.mcap");
  {
    hr::McapWriterOptions o;
    o.profile = "ros2";
    hr::McapWriter w(path, o);
    const auto s = w.add_schema("pkg/msg/A", "ros2msg", "int32 a\n");
    const auto c = w.add_channel(s, "/a", "cdr");
    const std::uint8_t payload[8] = {0, 1, 0, 0, 7, 0, 0, 0};
    w.write_message(c, 5, 5, payload, sizeof(payload));
    w.add_metadata("rosbag2", {{"serialized_metadata", "version: 9\n"}});
    w.write_message(c, 6, 6, payload, sizeof(payload));
    w.add_metadata("other", {});
    EXPECT_EQ(w.channel_message_count(c), 2u);
    EXPECT_EQ(w.start_ns(), 5u);
    EXPECT_EQ(w.end_ns(), 6u);
    w.close();
  }
  const auto f = hr::McapReader::read(path);
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.profile, "ros2");
  ASSERT_EQ(f.metadata.size(), 2u);
  EXPECT_EQ(f.metadata[0].name, "rosbag2");
  EXPECT_EQ(f.metadata[0].metadata.at("serialized_metadata"), "version: 9\n");
  EXPECT_TRUE(f.metadata[1].metadata.empty());
  EXPECT_EQ(f.messages.size(), 2u);
  EXPECT_EQ(f.chunk_count, 2u);  // a Metadata record closes the chunk before it
  EXPECT_EQ(std::count(f.opcodes.begin(), f.opcodes.end(), hr::mcap::kMetadataIndex), 2);
  std::remove(path.c_str());
}

// Tests that a flipped byte inside a chunk, in the data section or in the summary is caught by
// the CRCs, each with an error that says which CRC failed.
TEST(McapReader, DetectsCorruptionByCrc) {
  const auto path = write_sample("crc.mcap");
  const auto good = slurp(path);
  const auto f = hr::McapReader::parse(good, "good");
  ASSERT_TRUE(f.complete);

  // A message payload byte (inside the first chunk's records).
  auto bad = good;
  const std::uint8_t needle[8] = {0, 1, 0, 0, 7, 0, 0, 0};
  auto it = std::search(bad.begin(), bad.end(), needle, needle + 8);
  ASSERT_NE(it, bad.end());
  it[4] = 0x55;
  try {
    hr::McapReader::parse(bad, "bad");
    FAIL() << "corrupt chunk accepted";
  } catch (const hr::McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("chunk CRC"), std::string::npos) << e.what();
  }

  // The Header's library string: outside any chunk, only the data-section CRC sees it.
  bad = good;
  const std::string lib = "herding_recording";
  auto jt = std::search(bad.begin(), bad.end(), lib.begin(), lib.end());
  ASSERT_NE(jt, bad.end());
  *jt = 'X';
  try {
    hr::McapReader::parse(bad, "bad");
    FAIL() << "corrupt data section accepted";
  } catch (const hr::McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("data section CRC"), std::string::npos) << e.what();
  }

  // A byte in the summary (the last Statistics/ChunkIndex region, just before the footer).
  bad = good;
  bad[bad.size() - 8 - 29 - 40] ^= 0x01;
  EXPECT_THROW(hr::McapReader::parse(bad, "bad"), hr::McapFormatError);
  std::remove(path.c_str());
}

// Tests that a file cut off mid-recording (a killed recorder) still yields every message of
// its complete chunks and is reported as incomplete instead of failing.
TEST(McapReader, ReadsTruncatedFileUpToLastCompleteRecord) {
  const auto path = write_sample("trunc.mcap");
  auto bytes = slurp(path);
  const auto full = hr::McapReader::parse(bytes, "full");
  // Cut in the middle of the data section.
  bytes.resize(bytes.size() / 2);
  const auto f = hr::McapReader::parse(bytes, "cut");
  EXPECT_FALSE(f.complete);
  EXPECT_GT(f.messages.size(), 100u);
  EXPECT_LT(f.messages.size(), full.messages.size());
  EXPECT_EQ(f.channels.size(), 3u);
  std::remove(path.c_str());
}

// Tests that files that are not MCAP, or with a broken record length, are rejected with the
// file name in the message.
TEST(McapReader, RejectsBadMagicAndFraming) {
  std::vector<std::uint8_t> junk = {'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', 0, 0};
  try {
    hr::McapReader::parse(junk, "junk.mcap");
    FAIL();
  } catch (const hr::McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.mcap"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos);
  }
  const auto path = write_sample("framing.mcap");
  auto bytes = slurp(path);
  // The Header record length (bytes 9..16) made huge while both magics stay intact.
  bytes[9 + 6] = 0x7f;
  EXPECT_THROW(hr::McapReader::parse(bytes, "framing"), hr::McapFormatError);
  std::remove(path.c_str());
}

// Tests that a recording appears under its own name only once it is complete: while it is
// being written it is `path`.partial (a killed recorder leaves that, never a half-written file
// under the final name), and close() renames it, replacing an older recording.
TEST(McapWriter, FileHasItsNameOnlyWhenClosed) {
  const std::string path = temp_path("atomic.mcap");
  std::ofstream(path) << "an older recording";
  {
    hr::McapWriter w(path);
    const auto c = w.add_channel(0, "/a", "cdr");
    const std::uint8_t payload[4] = {0, 1, 0, 0};
    w.write_message(c, 1, 1, payload, sizeof(payload));
    w.flush();
    EXPECT_EQ(slurp(path).size(), std::strlen("an older recording"));  // untouched so far
    EXPECT_FALSE(hr::McapReader::parse(slurp(w.partial_path()), "partial").complete);
    w.close();
    std::ifstream gone(w.partial_path());
    EXPECT_FALSE(gone.good());
  }
  const auto f = hr::McapReader::read(path);
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.messages.size(), 1u);
  std::remove(path.c_str());
}
