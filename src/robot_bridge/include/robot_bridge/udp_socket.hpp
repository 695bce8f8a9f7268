// A bound IPv4 UDP socket (RAII) with a bounded-wait receive.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "robot_bridge/fleet_config.hpp"

namespace robot_bridge {

class UdpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class UdpSocket {
 public:
  // Binds to `local` (port 0: any free port). Throws UdpError naming the address.
  explicit UdpSocket(const Endpoint& local);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  // Sends one datagram; false (and errno-based text in last_error()) on failure.
  bool send_to(const Endpoint& target, const std::uint8_t* data, std::size_t size);
  // Waits up to timeout_s (0: poll) for one datagram. Returns its size (a datagram larger than
  // capacity is truncated and returns capacity + 1), 0 on timeout, -1 on error.
  long receive(std::uint8_t* buffer, std::size_t capacity, double timeout_s);

  std::uint16_t local_port() const { return port_; }
  int fd() const { return fd_; }
  const std::string& last_error() const { return last_error_; }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::string last_error_;
};

}  // namespace robot_bridge
