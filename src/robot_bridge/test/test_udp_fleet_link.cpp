#include "robot_bridge/udp_fleet_link.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace robot_bridge;

namespace {
// Fixed ports in a gap between DDS domains' unicast port ranges, never ephemeral ones: with
// ROS_DOMAIN_ID >= 102, Cyclone's discovery ports fall in the ephemeral range and a socket
// bound to port 0 can receive other processes' SPDP datagrams.
constexpr std::uint16_t kVisionPort = 10080;
constexpr std::uint16_t kRadioPort = 10081;
struct Fixture {
  UdpSocket camera{Endpoint{"127.0.0.1", 0}};
  UdpSocket robots{Endpoint{"127.0.0.1", kRadioPort}};
  std::unique_ptr<UdpFleetLink> link;
  Endpoint vision;
  Fixture() {
    UdpLinkConfig c;
    c.vision_bind = {"127.0.0.1", kVisionPort};
    c.radio_target = {"127.0.0.1", kRadioPort};
    link = std::make_unique<UdpFleetLink>(c);
    vision = {"127.0.0.1", link->vision_port()};
  }
  void send(const std::vector<std::uint8_t>& bytes) {
    ASSERT_TRUE(camera.send_to(vision, bytes.data(), bytes.size()));
  }
  const VisionFrame* receive() { return link->receive(1.0); }
};
std::vector<std::uint8_t> vision_bytes(std::uint32_t sequence) {
  VisionFrame f;
  f.sequence = sequence;
  f.frame_number = sequence;
  f.detections = {{1, 0.1f, 0.2f, 0.3f}};
  std::vector<std::uint8_t> b;
  encode(f, &b);
  return b;
}
}  // namespace

// Tests that a valid vision frame over loopback UDP comes out decoded.
TEST(UdpFleetLink, ReceivesVisionFrames) {
  Fixture fx;
  fx.send(vision_bytes(1));
  const VisionFrame* f = fx.receive();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->detections.at(0).robot_id, 1u);
  EXPECT_EQ(fx.link->counters().accepted, 1u);
}

// Tests that short, corrupt, foreign, oversized, replayed and old datagrams are counted by cause
// and dropped, and that valid frames still pass afterwards.
TEST(UdpFleetLink, CountsAndDropsMalformed) {
  Fixture fx;
  fx.send(vision_bytes(10));
  ASSERT_NE(fx.receive(), nullptr);
  fx.send({'H', 'V', 1, 0, 0});  // short
  EXPECT_EQ(fx.receive(), nullptr);
  auto corrupt = vision_bytes(11);
  corrupt[25] ^= 0x40;
  fx.send(corrupt);
  EXPECT_EQ(fx.receive(), nullptr);
  auto foreign = vision_bytes(12);
  foreign[0] = 'X';
  fx.send(foreign);
  EXPECT_EQ(fx.receive(), nullptr);
  fx.send(std::vector<std::uint8_t>(9000, 0x55));  // larger than any frame
  EXPECT_EQ(fx.receive(), nullptr);
  fx.send(vision_bytes(10));  // replayed
  EXPECT_EQ(fx.receive(), nullptr);
  fx.send(vision_bytes(3));  // old
  EXPECT_EQ(fx.receive(), nullptr);
  fx.send(vision_bytes(13));
  EXPECT_NE(fx.receive(), nullptr);
  const LinkCounters& c = fx.link->counters();
  EXPECT_EQ(c.too_short, 1u);
  EXPECT_EQ(c.bad_checksum, 1u);
  EXPECT_EQ(c.bad_magic, 1u);
  EXPECT_EQ(c.oversized, 1u);
  EXPECT_EQ(c.replayed, 1u);
  EXPECT_EQ(c.old, 1u);
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.dropped(), 6u);
  EXPECT_EQ(c.datagrams, 8u);
}

// Tests that radio frames arrive at the target with increasing sequence numbers.
TEST(UdpFleetLink, SendsRadioFrames) {
  Fixture fx;
  RadioFrame r;
  r.commands = {to_wheels(1, 0.2, 1.0, 0.06)};
  ASSERT_TRUE(fx.link->send(&r));
  ASSERT_TRUE(fx.link->send(&r));
  std::uint8_t buf[512];
  RadioFrame got;
  for (std::uint32_t expect = 1; expect <= 2; ++expect) {
    const long n = fx.robots.receive(buf, sizeof(buf), 1.0);
    ASSERT_GT(n, 0);
    ASSERT_EQ(decode(buf, static_cast<std::size_t>(n), &got), DecodeError::kNone);
    EXPECT_EQ(got.sequence, expect);
  }
  EXPECT_FLOAT_EQ(got.commands.at(0).left_mps, 0.2f - 0.03f);
  EXPECT_FLOAT_EQ(got.commands.at(0).right_mps, 0.2f + 0.03f);
  double v = 0, w = 0;
  from_wheels(got.commands[0], 0.06, &v, &w);
  EXPECT_NEAR(v, 0.2, 1e-6);
  EXPECT_NEAR(w, 1.0, 1e-5);
}

// Tests that binding a busy port is a clear error naming the address.
TEST(UdpFleetLink, BusyPortIsClearError) {
  Fixture fx;
  UdpLinkConfig c;
  c.vision_bind = {"127.0.0.1", fx.link->vision_port()};
  try {
    UdpFleetLink second(c);
    FAIL() << "no error";
  } catch (const UdpError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(fx.link->vision_port())),
              std::string::npos)
        << e.what();
  }
}
