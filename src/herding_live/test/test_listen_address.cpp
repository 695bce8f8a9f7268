#include "herding_live/listen_address.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace herding_live {
namespace {

// Tests that a bare port listens on IPv4 loopback.
TEST(ListenAddress, PortAloneIsLoopback) {
  const ListenAddress a = parse_listen_address("8765");
  EXPECT_EQ(a.address, "127.0.0.1");
  EXPECT_EQ(a.port, 8765);
  EXPECT_EQ(parse_listen_address("0").port, 0);  // any free port
}

// Tests that loopback addresses, IPv4 and IPv6, are taken as given.
TEST(ListenAddress, LoopbackAddresses) {
  EXPECT_EQ(parse_listen_address("127.0.0.2:9000").address, "127.0.0.2");
  const ListenAddress v6 = parse_listen_address("[::1]:9001");
  EXPECT_EQ(v6.address, "::1");
  EXPECT_EQ(v6.port, 9001);
}

// Tests that another address is refused unless allowed, and the refusal says how to allow it.
TEST(ListenAddress, RemoteNeedsPermission) {
  try {
    parse_listen_address("0.0.0.0:8765");
    FAIL() << "0.0.0.0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--live-allow-remote"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_listen_address("0.0.0.0:8765", true).address, "0.0.0.0");
  EXPECT_FALSE(is_loopback("192.168.1.2"));
  EXPECT_TRUE(is_loopback("127.255.0.1"));
}

// Tests that bad ports and names are refused with what is wrong.
TEST(ListenAddress, BadInput) {
  for (const char* bad : {"", "65536", "80x", "localhost:8765", "1.2.3:80", "127.0.0.1:"}) {
    EXPECT_THROW(parse_listen_address(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace herding_live
