// Differential-drive kinematics: body twist (linear m/s, angular rad/s) to wheel rates, with
// validation and clamping to the wheel joints' velocity limit.
#pragma once

#include <string>

namespace ode_world {

enum class CommandStatus {
  kAccepted,      // applied as given
  kClamped,       // applied, scaled down to the wheel velocity limit
  kUnknownRobot,  // no robot with that id
  kRobotFailed,   // robot is marked failed and ignores commands
  kNotFinite,     // NaN or infinite component: rejected, robot brakes
  kOutOfRange,    // beyond reject_factor x the robot's limits: rejected, robot brakes
};

const char* to_string(CommandStatus status);
// True when the command moves the robot (kAccepted or kClamped).
inline bool applied(CommandStatus s) {
  return s == CommandStatus::kAccepted || s == CommandStatus::kClamped;
}

struct WheelRates {
  double left_radps = 0.0;   // forward-positive
  double right_radps = 0.0;  // forward-positive
};

class DiffDrive {
 public:
  // reject_factor: commands with |linear| > reject_factor * max_linear or |angular| >
  // reject_factor * max_angular are rejected as out of range; smaller ones are clamped.
  DiffDrive(double wheel_radius_m, double wheel_separation_m, double max_wheel_radps,
            double reject_factor);

  // Validates (linear, angular); on success writes forward-positive wheel rates into *rates,
  // scaled together (keeping the turn radius) so that neither exceeds the wheel limit.
  CommandStatus compute(double linear_mps, double angular_radps, WheelRates* rates) const;

  double max_linear_mps() const { return max_wheel_radps_ * wheel_radius_m_; }
  double max_angular_radps() const { return 2.0 * max_linear_mps() / wheel_separation_m_; }
  double wheel_radius_m() const { return wheel_radius_m_; }
  double wheel_separation_m() const { return wheel_separation_m_; }

 private:
  double wheel_radius_m_;
  double wheel_separation_m_;
  double max_wheel_radps_;
  double reject_factor_;
};

}  // namespace ode_world
