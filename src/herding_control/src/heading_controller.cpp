#include "herding_control/heading_controller.hpp"

#include <algorithm>
#include <cmath>

#include "herding_geometry/angle.hpp"

namespace herding_control {

using herding_geometry::wrap_angle;

Twist HeadingController::track_velocity(double yaw_rad, const Eigen::Vector2d& velocity_mps) const {
  Twist t;
  const double speed = std::min(velocity_mps.norm(), config_.max_linear_mps);
  if (!std::isfinite(speed) || speed < 1e-9) return t;
  double error = wrap_angle(std::atan2(velocity_mps.y(), velocity_mps.x()) - yaw_rad);
  double direction = 1.0;
  if (config_.allow_reverse && std::abs(error) > M_PI_2) {
    error = wrap_angle(error - M_PI);  // align the robot's back with the goal
    direction = -1.0;
  }
  t.angular_radps = std::clamp(config_.heading_gain * error, -config_.max_angular_radps,
                               config_.max_angular_radps);
  t.linear_mps = direction * speed * std::max(0.0, std::cos(error));
  return t;
}

Twist HeadingController::track_point(const Eigen::Vector2d& position_m, double yaw_rad,
                                     const Eigen::Vector2d& target_m) const {
  const Eigen::Vector2d d = target_m - position_m;
  const double distance_m = d.norm();
  if (!std::isfinite(distance_m) || distance_m <= config_.arrival_tolerance_m) return Twist{};
  const double speed = std::min(config_.position_gain * distance_m, config_.max_linear_mps);
  return track_velocity(yaw_rad, d / distance_m * speed);
}

}  // namespace herding_control
