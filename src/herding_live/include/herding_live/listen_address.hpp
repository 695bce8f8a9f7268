// Where a live server listens: "[ADDR:]PORT" as a user types it after --live. Loopback unless
// the user asks for more: a live view serves the whole bus, unauthenticated, to whoever
// connects, so another address is refused unless it is allowed explicitly.
#pragma once

#include <cstdint>
#include <string>

namespace herding_live {

struct ListenAddress {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;
};

// "8765" -> 127.0.0.1:8765; "127.0.0.1:8765", "0.0.0.0:8765", "[::1]:8765". The address must
// be a numeric IPv4 or IPv6 address, the port 0-65535 (0: any free one, which the server says).
// Throws std::invalid_argument saying what is wrong; also for a non-loopback address unless
// `allow_remote`.
ListenAddress parse_listen_address(const std::string& text, bool allow_remote = false);

// 127.0.0.0/8 or ::1.
bool is_loopback(const std::string& address);

}  // namespace herding_live
