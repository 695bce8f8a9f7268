#include "robot_bridge/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace robot_bridge {

namespace {
sockaddr_in to_sockaddr(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  if (inet_pton(AF_INET, e.address.c_str(), &a.sin_addr) != 1) {
    throw UdpError("not an IPv4 address: '" + e.address + "'");
  }
  return a;
}
}  // namespace

UdpSocket::UdpSocket(const Endpoint& local) {
  const sockaddr_in addr = to_sockaddr(local);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw UdpError(std::string("socket(): ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw UdpError("cannot bind UDP " + local.address + ":" + std::to_string(local.port) + ": " +
                   why);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSocket::send_to(const Endpoint& target, const std::uint8_t* data, std::size_t size) {
  const sockaddr_in addr = to_sockaddr(target);
  const ssize_t n =
      ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
  if (n < 0 || static_cast<std::size_t>(n) != size) {
    last_error_ = std::string("sendto(): ") + std::strerror(errno);
    return false;
  }
  return true;
}

long UdpSocket::receive(std::uint8_t* buffer, std::size_t capacity, double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int timeout_ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1e3));
  const int r = ::poll(&p, 1, timeout_ms);
  if (r == 0) return 0;
  if (r < 0) {
    if (errno == EINTR) return 0;
    last_error_ = std::string("poll(): ") + std::strerror(errno);
    return -1;
  }
  // MSG_TRUNC: the return value is the real datagram size even when it did not fit.
  const ssize_t n = ::recv(fd_, buffer, capacity, MSG_TRUNC | MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
    last_error_ = std::string("recv(): ") + std::strerror(errno);
    return -1;
  }
  if (static_cast<std::size_t>(n) > capacity) return static_cast<long>(capacity) + 1;
  return static_cast<long>(n);
}

}  // namespace robot_bridge
