#include "robot_bridge/wire_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace robot_bridge;

namespace {
VisionFrame sample_vision() {
  VisionFrame f;
  f.sequence = 0xdeadbeef;
  f.frame_number = 42;
  f.capture_time_ns = 1234567890123ull;
  f.detections = {{1, 0.5f, -0.25f, 1.5f}, {10, -1.0f, 0.75f, -3.0f}};
  return f;
}
}  // namespace

// Tests that a vision frame survives encode/decode and has the documented size and layout.
TEST(WireFrames, VisionRoundTripAndLayout) {
  std::vector<std::uint8_t> bytes;
  encode(sample_vision(), &bytes);
  ASSERT_EQ(bytes.size(), kVisionHeaderBytes + 2 * kVisionDetectionBytes + kChecksumBytes);
  EXPECT_EQ(bytes[0], 'H');
  EXPECT_EQ(bytes[1], 'V');
  EXPECT_EQ(bytes[2], 1);
  EXPECT_EQ(bytes[4], 0xef);  // little-endian sequence
  EXPECT_EQ(bytes[20], 2);    // detection count
  VisionFrame out;
  ASSERT_EQ(decode(bytes.data(), bytes.size(), &out), DecodeError::kNone);
  EXPECT_EQ(out.sequence, 0xdeadbeefu);
  EXPECT_EQ(out.frame_number, 42u);
  EXPECT_EQ(out.capture_time_ns, 1234567890123ull);
  ASSERT_EQ(out.detections.size(), 2u);
  EXPECT_EQ(out.detections[1].robot_id, 10u);
  EXPECT_FLOAT_EQ(out.detections[1].y_m, 0.75f);
  EXPECT_FLOAT_EQ(out.detections[0].yaw_rad, 1.5f);
}

// Tests that a radio frame survives encode/decode, flags included.
TEST(WireFrames, RadioRoundTrip) {
  RadioFrame f;
  f.sequence = 7;
  f.send_time_ns = 99;
  f.flags = RadioFrame::kFlagEStop;
  f.commands = {{1, 0.1f, -0.2f}, {2, 0.0f, 0.3f}, {3, -0.4f, -0.4f}};
  std::vector<std::uint8_t> bytes;
  encode(f, &bytes);
  ASSERT_EQ(bytes.size(), kRadioHeaderBytes + 3 * kRadioCommandBytes + kChecksumBytes);
  RadioFrame out;
  ASSERT_EQ(decode(bytes.data(), bytes.size(), &out), DecodeError::kNone);
  EXPECT_EQ(out.sequence, 7u);
  EXPECT_EQ(out.flags, RadioFrame::kFlagEStop);
  ASSERT_EQ(out.commands.size(), 3u);
  EXPECT_FLOAT_EQ(out.commands[0].right_mps, -0.2f);
  EXPECT_EQ(out.commands[2].robot_id, 3u);
}

// Tests that the checksum is zlib's CRC-32 (check value of "123456789").
TEST(WireFrames, ChecksumIsCrc32) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
}

// Tests that short, truncated, oversized, mis-typed, corrupt and NaN frames are refused by cause.
TEST(WireFrames, MalformedFramesAreRefused) {
  std::vector<std::uint8_t> good;
  encode(sample_vision(), &good);
  VisionFrame out;
  EXPECT_EQ(decode(nullptr, 0, &out), DecodeError::kTooShort);
  EXPECT_EQ(decode(good.data(), 5, &out), DecodeError::kTooShort);
  EXPECT_EQ(decode(good.data(), good.size() - 1, &out), DecodeError::kBadLength);
  std::vector<std::uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(decode(longer.data(), longer.size(), &out), DecodeError::kBadLength);
  std::vector<std::uint8_t> bad = good;
  bad[1] = 'R';
  EXPECT_EQ(decode(bad.data(), bad.size(), &out), DecodeError::kBadMagic);
  RadioFrame radio;
  EXPECT_EQ(decode(good.data(), good.size(), &radio), DecodeError::kBadMagic);
  bad = good;
  bad[2] = 2;
  EXPECT_EQ(decode(bad.data(), bad.size(), &out), DecodeError::kBadVersion);
  bad = good;
  bad[30] ^= 0x01;
  EXPECT_EQ(decode(bad.data(), bad.size(), &out), DecodeError::kBadChecksum);
  bad = good;
  bad[20] = 0xff;  // count says 255 detections
  EXPECT_EQ(decode(bad.data(), bad.size(), &out), DecodeError::kBadLength);
  VisionFrame nan_frame = sample_vision();
  nan_frame.detections[0].x_m = std::numeric_limits<float>::quiet_NaN();
  encode(nan_frame, &bad);
  EXPECT_EQ(decode(bad.data(), bad.size(), &out), DecodeError::kNotFinite);
  RadioFrame inf_frame;
  inf_frame.commands = {{1, std::numeric_limits<float>::infinity(), 0.0f}};
  encode(inf_frame, &bad);
  EXPECT_EQ(decode(bad.data(), bad.size(), &radio), DecodeError::kNotFinite);
}

// Tests that random bytes and every truncation of a valid frame never crash the decoder.
TEST(WireFrames, RandomBytesNeverCrash) {
  std::mt19937 rng(3);
  std::vector<std::uint8_t> buf;
  VisionFrame v;
  RadioFrame r;
  int accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    buf.resize(rng() % 200);
    for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
    if (buf.size() > 2 && (i % 2)) {
      buf[0] = 'H';
      buf[1] = 'V';
      buf[2] = 1;
    }
    accepted += decode(buf.data(), buf.size(), &v) == DecodeError::kNone;
    accepted += decode(buf.data(), buf.size(), &r) == DecodeError::kNone;
  }
  EXPECT_EQ(accepted, 0);
  std::vector<std::uint8_t> good;
  encode(sample_vision(), &good);
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_NE(decode(good.data(), n, &v), DecodeError::kNone) << n;
  }
}

// Tests that encoding more entries than a frame holds is an error, not a wrapped count.
TEST(WireFrames, TooManyEntriesThrow) {
  VisionFrame f;
  f.detections.resize(kMaxEntriesPerFrame + 1);
  std::vector<std::uint8_t> bytes;
  EXPECT_THROW(encode(f, &bytes), std::invalid_argument);
}
