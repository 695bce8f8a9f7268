#include "herding_dds/cdr.hpp"

#include <gtest/gtest.h>

#include <string>

#include "TestSample.h"
#include "test_sample_support.hpp"

using herding_dds::decode_cdr;
using herding_dds::encode_cdr;

namespace {
herding_dds_test_Sample sample_of(const char* text) {
  herding_dds_test_Sample s{};
  s.id = 7;
  s.seq = 0x0102030405060708ull;
  s.text = const_cast<char*>(text);
  return s;
}
}  // namespace

// Tests that a sample survives encode/decode, and that the bytes are CDR_LE with the layout a
// reader expects (header 00 01 00 00, then id, padding to 8, seq, string length incl. NUL).
TEST(Cdr, RoundTripsALittleEndianXcdr1Sample) {
  const auto s = sample_of("herd");
  const std::vector<std::uint8_t> bytes = encode_cdr(s);
  ASSERT_EQ(bytes.size(), 4u + 4 + 4 + 8 + 4 + 5);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[1], 0x01);
  EXPECT_EQ(bytes[4], 7);
  EXPECT_EQ(bytes[12], 0x08);  // seq, little-endian, 8-aligned
  std::string text;
  std::uint64_t seq = 0;
  ASSERT_TRUE(decode_cdr<herding_dds_test_Sample>(bytes.data(), bytes.size(),
                                                  [&](const herding_dds_test_Sample& d) {
                                                    text = d.text;
                                                    seq = d.seq;
                                                  }));
  EXPECT_EQ(text, "herd");
  EXPECT_EQ(seq, 0x0102030405060708ull);
}

// Tests that big-endian input decodes (another vendor may send CDR_BE).
TEST(Cdr, DecodesBigEndianInput) {
  const std::vector<std::uint8_t> be = {0x00, 0x00, 0x00, 0x00, 0, 0, 0, 7, 0, 0, 0, 0, 0,
                                        0,    0,    0,    0,    0, 0, 9, 0, 0, 0, 1, 0};
  std::uint64_t seq = 0;
  std::uint32_t id = 0;
  ASSERT_TRUE(decode_cdr<herding_dds_test_Sample>(be.data(), be.size(),
                                                  [&](const herding_dds_test_Sample& d) {
                                                    seq = d.seq;
                                                    id = d.id;
                                                  }));
  EXPECT_EQ(id, 7u);
  EXPECT_EQ(seq, 9u);
}

// Tests that malformed bytes are refused: short, unknown encapsulation, truncated bodies, a
// string length past the end and a string without its terminating NUL.
TEST(Cdr, RefusesMalformedBytes) {
  const auto good = encode_cdr(sample_of("herd"));
  auto refused = [](const std::vector<std::uint8_t>& b) {
    return !decode_cdr<herding_dds_test_Sample>(b.data(), b.size(),
                                                [](const herding_dds_test_Sample&) {});
  };
  EXPECT_TRUE(refused({}));
  EXPECT_TRUE(refused({0x00, 0x01}));
  std::vector<std::uint8_t> b = good;
  b[1] = 0x02;  // PL_CDR_BE: not a final type's encoding
  EXPECT_TRUE(refused(b));
  for (std::size_t n = 4; n < good.size(); ++n) {
    EXPECT_TRUE(refused(std::vector<std::uint8_t>(good.begin(), good.begin() + n))) << n;
  }
  b = good;
  b[20] = 0xff;  // string length 255
  EXPECT_TRUE(refused(b));
  b = good;
  b.back() = 'x';  // no NUL
  EXPECT_TRUE(refused(b));
}

// Tests that XCDR2 bodies are refused, well-formed or not: Cyclone 0.10's normaliser checks 4
// bytes for each 8-byte XCDR2 value, so these bytes would reach it and be read past the end
// (corpus/cdr/crash-xcdr2-be-truncated-uint64 of herding_fuzz is the same flaw found by fuzzing).
TEST(Cdr, RefusesXcdr2Bodies) {
  // id 7, seq 9 (4-aligned in XCDR2), string "herd": a valid XCDR2 sample, in both byte orders.
  const std::vector<std::uint8_t> xcdr2_le = {0x00, 0x07, 0, 0, 7, 0, 0, 0,   9,   0,   0,   0, 0,
                                              0,    0,    0, 5, 0, 0, 0, 'h', 'e', 'r', 'd', 0};
  std::vector<std::uint8_t> xcdr2_be = {0x00, 0x06, 0, 0, 0, 0, 0, 7,   0,   0,   0,   0, 0,
                                        0,    0,    9, 0, 0, 0, 5, 'h', 'e', 'r', 'd', 0};
  for (const auto& bytes : {xcdr2_le, xcdr2_be}) {
    EXPECT_FALSE(decode_cdr<herding_dds_test_Sample>(bytes.data(), bytes.size(),
                                                     [](const herding_dds_test_Sample&) {}));
  }
  // The same sample as XCDR1 (seq 8-aligned) decodes: only the encoding is refused.
  const std::vector<std::uint8_t> xcdr1_be = {0x00, 0x00, 0, 0, 0,   0,   0,   7,   0, 0,
                                              0,    0,    0, 0, 0,   0,   0,   0,   0, 9,
                                              0,    0,    0, 5, 'h', 'e', 'r', 'd', 0};
  EXPECT_TRUE(decode_cdr<herding_dds_test_Sample>(xcdr1_be.data(), xcdr1_be.size(),
                                                  [](const herding_dds_test_Sample&) {}));
}
