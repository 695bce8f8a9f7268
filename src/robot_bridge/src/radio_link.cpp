#include "robot_bridge/radio_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "robot_bridge/udp_socket.hpp"

namespace robot_bridge {

namespace {

class UdpRadio : public RadioLink {
 public:
  UdpRadio(const std::string& local_address, const Endpoint& target)
      : socket_(Endpoint{local_address, 0}), target_(target) {}
  bool write(const std::uint8_t* data, std::size_t size) override {
    if (socket_.send_to(target_, data, size)) return true;
    last_error_ = socket_.last_error();
    return false;
  }
  std::string describe() const override {
    return "udp " + target_.address + ":" + std::to_string(target_.port);
  }

 private:
  UdpSocket socket_;
  Endpoint target_;
};

speed_t to_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

class SerialRadio : public RadioLink {
 public:
  SerialRadio(const std::string& device, int baud) : device_(device) {
    if (to_speed(baud) == B0) {
      throw std::runtime_error("serial radio " + device + ": unsupported baud rate " +
                               std::to_string(baud));
    }
    fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
      throw std::runtime_error("serial radio " + device + ": cannot open: " + std::strerror(errno));
    }
    termios tio{};
    if (::tcgetattr(fd_, &tio) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("serial radio " + device + ": not a terminal device: " + why);
    }
    ::cfmakeraw(&tio);  // 8 data bits, no parity, no echo, no line discipline
    tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
    tio.c_cflag |= CLOCAL | CREAD;
    ::cfsetispeed(&tio, to_speed(baud));
    ::cfsetospeed(&tio, to_speed(baud));
    if (::tcsetattr(fd_, TCSANOW, &tio) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("serial radio " + device + ": cannot configure: " + why);
    }
  }
  ~SerialRadio() override { ::close(fd_); }
  bool write(const std::uint8_t* data, std::size_t size) override {
    // Whole frames or nothing: a frame cut by a full buffer would be resynchronised by the
    // receiver anyway, but waiting briefly keeps the stream clean. Never blocks for long.
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::write(fd_, data + done, size - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EINTR) {
        last_error_ = device_ + ": write: " + std::strerror(errno);
        return false;
      }
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 5) <= 0) {
        last_error_ = device_ + ": write timed out (radio not draining)";
        return false;
      }
    }
    return true;
  }
  std::string describe() const override { return "serial " + device_; }

 private:
  std::string device_;
  int fd_ = -1;
};

}  // namespace

bool valid_serial_baud(int baud) { return to_speed(baud) != B0; }

std::unique_ptr<RadioLink> make_udp_radio(const std::string& local_address,
                                          const Endpoint& target) {
  return std::make_unique<UdpRadio>(local_address, target);
}

std::unique_ptr<RadioLink> make_serial_radio(const std::string& device, int baud) {
  return std::make_unique<SerialRadio>(device, baud);
}

}  // namespace robot_bridge
