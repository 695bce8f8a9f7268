// Angles in the REP-103 world frame: yaw counter-clockwise from +x, radians.
#pragma once

#include <cmath>

namespace herding_geometry {

// The angle wrapped into (-pi, pi], the range every published yaw is in.
inline double wrap_angle(double angle_rad) {
  const double a = std::remainder(angle_rad, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace herding_geometry
