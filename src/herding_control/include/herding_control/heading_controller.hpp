// Turns a desired world-frame velocity or a target point into (linear, angular) for a
// differential-drive robot (REP-103: x forward, yaw counter-clockwise), within speed limits.
#pragma once

#include <Eigen/Core>

#include "herding_control/agent_config.hpp"

namespace herding_control {

struct Twist {
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

class HeadingController {
 public:
  explicit HeadingController(const ControlConfig& config) : config_(config) {}

  // Turns towards the direction of `velocity_mps` with angular = heading_gain * error
  // (saturated) and drives at |velocity| * cos(error) (capped at max_linear_mps), so a robot
  // facing away turns on the spot first. With allow_reverse a goal behind is driven backwards.
  Twist track_velocity(double yaw_rad, const Eigen::Vector2d& velocity_mps) const;
  // Drives to `target_m` at position_gain * distance (capped); stops within arrival_tolerance_m.
  Twist track_point(const Eigen::Vector2d& position_m, double yaw_rad,
                    const Eigen::Vector2d& target_m) const;

  const ControlConfig& config() const { return config_; }

 private:
  ControlConfig config_;
};

}  // namespace herding_control
