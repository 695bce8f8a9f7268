// Where radio frames go: a UDP datagram per frame (default), or a serial port (a radio dongle)
// with frames written back to back. On a byte stream a receiver finds frames by their magic
// 'H' 'R', reads the count from the header and accepts the frame only when its CRC-32 matches,
// otherwise it skips one byte and searches again (docs/robot_bridge.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "robot_bridge/fleet_config.hpp"

namespace robot_bridge {

class RadioLink {
 public:
  virtual ~RadioLink() = default;
  // Sends one whole frame; false on failure (last_error() says why).
  virtual bool write(const std::uint8_t* data, std::size_t size) = 0;
  virtual std::string describe() const = 0;
  const std::string& last_error() const { return last_error_; }

 protected:
  std::string last_error_;
};

// UDP from an ephemeral port on `local_address` to `target`. Throws UdpError.
std::unique_ptr<RadioLink> make_udp_radio(const std::string& local_address, const Endpoint& target);
// A serial device in raw 8N1 mode at `baud` (one of 9600 ... 921600). Throws
// std::runtime_error naming the device.
std::unique_ptr<RadioLink> make_serial_radio(const std::string& device, int baud);

// Serial baud rates accepted by make_serial_radio.
bool valid_serial_baud(int baud);

}  // namespace robot_bridge
