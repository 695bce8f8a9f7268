#include "robot_bridge/radio_link.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>

#include "robot_bridge/udp_fleet_link.hpp"
#include "robot_bridge/udp_socket.hpp"
#include "robot_bridge/wire_frames.hpp"

using namespace robot_bridge;

namespace {
// A pseudo-terminal pair standing in for a USB radio dongle.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) return;
    slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
  // Reads exactly n bytes (or fewer on a 1 s timeout).
  std::vector<std::uint8_t> read_bytes(std::size_t n) {
    std::vector<std::uint8_t> out;
    while (out.size() < n) {
      pollfd p{master, POLLIN, 0};
      if (poll(&p, 1, 1000) <= 0) break;
      std::uint8_t buf[256];
      const ssize_t got = read(master, buf, std::min(sizeof(buf), n - out.size()));
      if (got <= 0) break;
      out.insert(out.end(), buf, buf + got);
    }
    return out;
  }
};

std::vector<std::uint8_t> frame_bytes(std::uint32_t sequence) {
  RadioFrame f;
  f.sequence = sequence;
  f.commands = {{1, 0.1f, 0.2f}, {2, -0.1f, 0.0f}};
  std::vector<std::uint8_t> b;
  encode(f, &b);
  return b;
}
}  // namespace

// Tests that radio frames written to a serial device arrive byte-exact and back to back.
TEST(RadioLink, SerialWritesWholeFrames) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty()) << "no pseudo-terminal available";
  auto radio = make_serial_radio(pty.slave, 115200);
  EXPECT_EQ(radio->describe(), "serial " + pty.slave);
  const auto a = frame_bytes(1);
  const auto b = frame_bytes(2);
  ASSERT_TRUE(radio->write(a.data(), a.size()));
  ASSERT_TRUE(radio->write(b.data(), b.size()));
  const auto got = pty.read_bytes(a.size() + b.size());
  ASSERT_EQ(got.size(), a.size() + b.size());
  RadioFrame f;
  ASSERT_EQ(decode(got.data(), a.size(), &f), DecodeError::kNone);
  EXPECT_EQ(f.sequence, 1u);
  ASSERT_EQ(decode(got.data() + a.size(), b.size(), &f), DecodeError::kNone);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_FLOAT_EQ(f.commands[0].right_mps, 0.2f);
}

// Tests that the fleet link sends its radio frames to the serial device when configured.
TEST(RadioLink, FleetLinkUsesSerialWhenConfigured) {
  Pty pty;
  ASSERT_FALSE(pty.slave.empty());
  UdpLinkConfig c;
  c.vision_bind = {"127.0.0.1", 10082};  // between DDS domains' port ranges
  c.radio_serial_device = pty.slave;
  UdpFleetLink link(c);
  EXPECT_EQ(link.radio_description(), "serial " + pty.slave);
  RadioFrame r;
  r.commands = {to_wheels(3, 0.2, 0.0, 0.06)};
  ASSERT_TRUE(link.send(&r));
  const auto got = pty.read_bytes(kRadioHeaderBytes + kRadioCommandBytes + kChecksumBytes);
  RadioFrame f;
  ASSERT_EQ(decode(got.data(), got.size(), &f), DecodeError::kNone);
  EXPECT_EQ(f.sequence, 1u);
  EXPECT_EQ(f.commands.at(0).robot_id, 3u);
}

// Tests that a missing device, a non-terminal file and an unsupported baud rate are clear errors.
TEST(RadioLink, BadSerialSetupIsClearError) {
  auto message = [](const std::string& device, int baud) {
    try {
      make_serial_radio(device, baud);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("/dev/does_not_exist", 115200).find("/dev/does_not_exist"), std::string::npos);
  char path[] = "/tmp/robot_bridge_not_a_tty_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  EXPECT_NE(message(path, 115200).find("not a terminal"), std::string::npos);
  std::remove(path);
  EXPECT_NE(message("/dev/null", 12345).find("unsupported baud rate 12345"), std::string::npos);
  EXPECT_TRUE(valid_serial_baud(921600));
  EXPECT_FALSE(valid_serial_baud(0));
}

// Tests that the UDP radio sends one datagram per frame.
TEST(RadioLink, UdpSendsDatagrams) {
  UdpSocket rx(Endpoint{"127.0.0.1", 10083});
  auto radio = make_udp_radio("127.0.0.1", {"127.0.0.1", 10083});
  const auto a = frame_bytes(9);
  ASSERT_TRUE(radio->write(a.data(), a.size()));
  std::uint8_t buf[256];
  EXPECT_EQ(rx.receive(buf, sizeof(buf), 1.0), static_cast<long>(a.size()));
}

// Tests that the fleet file's serial keys are validated.
TEST(RadioLink, FleetFileSerialKeys) {
  const std::string robots = "robots:\n  - {id: 1, role: dog, transport: udp}\n";
  const auto ok = parse_fleet_config(
      "udp: {radio_serial_device: /dev/ttyUSB0, radio_serial_baud: 230400}\n" + robots, "f.yaml");
  EXPECT_EQ(ok.udp.radio_serial_device, "/dev/ttyUSB0");
  EXPECT_EQ(ok.udp.radio_serial_baud, 230400);
  EXPECT_THROW(parse_fleet_config("udp: {radio_serial_device: ttyUSB0}\n" + robots, "f.yaml"),
               FleetConfigError);
  try {
    parse_fleet_config("udp: {radio_serial_baud: 1234}\n" + robots, "f.yaml");
    FAIL();
  } catch (const FleetConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.yaml:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("udp.radio_serial_baud"), std::string::npos);
  }
}
