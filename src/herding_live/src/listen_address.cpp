#include "herding_live/listen_address.hpp"

#include <arpa/inet.h>

#include <cstring>
#include <stdexcept>

namespace herding_live {

namespace {

bool is_ipv4(const std::string& a, in_addr* out) { return inet_pton(AF_INET, a.c_str(), out) == 1; }

bool is_ipv6(const std::string& a, in6_addr* out) {
  return inet_pton(AF_INET6, a.c_str(), out) == 1;
}

std::uint16_t parse_port(const std::string& text, const std::string& whole) {
  if (text.empty() || text.size() > 5 || text.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("--live " + whole + ": the port must be a number 0-65535");
  const unsigned long port = std::stoul(text);
  if (port > 65535)
    throw std::invalid_argument("--live " + whole + ": the port must be a number 0-65535");
  return static_cast<std::uint16_t>(port);
}

}  // namespace

bool is_loopback(const std::string& address) {
  in_addr v4{};
  if (is_ipv4(address, &v4)) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return is_ipv6(address, &v6) && IN6_IS_ADDR_LOOPBACK(&v6);
}

ListenAddress parse_listen_address(const std::string& text, bool allow_remote) {
  ListenAddress out;
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    out.port = parse_port(text, text);
    return out;
  }
  std::string address = text.substr(0, colon);
  if (address.size() >= 2 && address.front() == '[' && address.back() == ']')
    address = address.substr(1, address.size() - 2);
  in_addr v4{};
  in6_addr v6{};
  if (!is_ipv4(address, &v4) && !is_ipv6(address, &v6)) {
    throw std::invalid_argument("--live " + text + ": '" + address +
                                "' is not a numeric IPv4 or IPv6 address");
  }
  out.address = address;
  out.port = parse_port(text.substr(colon + 1), text);
  if (!allow_remote && !is_loopback(address)) {
    throw std::invalid_argument(
        "--live " + text + ": " + address +
        " is not a loopback address; the live view serves the whole bus to anyone who "
        "connects, unauthenticated: add --live-allow-remote to listen there anyway");
  }
  return out;
}

}  // namespace herding_live
