#include "ode_world/diff_drive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ode_world {

const char* to_string(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted:
      return "accepted";
    case CommandStatus::kClamped:
      return "clamped to the wheel velocity limit";
    case CommandStatus::kUnknownRobot:
      return "unknown robot id";
    case CommandStatus::kRobotFailed:
      return "robot is marked failed";
    case CommandStatus::kNotFinite:
      return "NaN or infinite command";
    case CommandStatus::kOutOfRange:
      return "command out of range";
  }
  return "?";
}

DiffDrive::DiffDrive(double wheel_radius_m, double wheel_separation_m, double max_wheel_radps,
                     double reject_factor)
    : wheel_radius_m_(wheel_radius_m),
      wheel_separation_m_(wheel_separation_m),
      max_wheel_radps_(max_wheel_radps),
      reject_factor_(reject_factor) {
  if (!(wheel_radius_m > 0) || !(wheel_separation_m > 0) || !(max_wheel_radps > 0) ||
      !(reject_factor >= 1.0) ||
      !std::isfinite(wheel_radius_m + wheel_separation_m + max_wheel_radps + reject_factor)) {
    throw std::invalid_argument(
        "DiffDrive: radius, separation and wheel limit must be > 0 and reject_factor >= 1");
  }
}

CommandStatus DiffDrive::compute(double linear_mps, double angular_radps, WheelRates* rates) const {
  if (!std::isfinite(linear_mps) || !std::isfinite(angular_radps)) return CommandStatus::kNotFinite;
  if (std::abs(linear_mps) > reject_factor_ * max_linear_mps() ||
      std::abs(angular_radps) > reject_factor_ * max_angular_radps()) {
    return CommandStatus::kOutOfRange;
  }
  const double half_track = 0.5 * wheel_separation_m_;
  double left = (linear_mps - angular_radps * half_track) / wheel_radius_m_;
  double right = (linear_mps + angular_radps * half_track) / wheel_radius_m_;
  const double peak = std::max(std::abs(left), std::abs(right));
  CommandStatus status = CommandStatus::kAccepted;
  if (peak > max_wheel_radps_) {
    const double scale = max_wheel_radps_ / peak;
    left *= scale;
    right *= scale;
    status = CommandStatus::kClamped;
  }
  if (rates) *rates = {left, right};
  return status;
}

}  // namespace ode_world
