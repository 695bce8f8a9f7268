// The antigen of Section 3: the scene one dog sees, encoded as the paper's dogs do it
// (azimuth and distance of every robot in detection range) plus the safety zone and the borders.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "immune_core/types.hpp"

namespace immune_core {

/// Azimuth (world frame, rad, (-pi, pi]) and distance (m) of something seen from the dog.
struct PolarCode {
  std::uint32_t id = 0;
  double azimuth_rad = 0.0;
  double distance_m = 0.0;
};

/// How finely antigen patterns are quantised for the immune memory.
struct AntigenQuantisation {
  double distance_cell_m = 0.05;
  double azimuth_cell_rad = 0.2617993877991494;  // 15 deg
  double border_cell_m = 0.1;
};

class Antigen {
 public:
  /// Encodes an observation. Azimuths are measured in the world frame, not the body frame,
  /// because the nine motion antibodies are world-frame directions: a memorised motion must
  /// mean the same thing whatever the dog's yaw was.
  static Antigen encode(const Observation& observation);

  /// Integer pattern for memory keys: zone, then dogs and sheep sorted by id (id, cells of the
  /// world-frame offset x and y, azimuth cell when finer), then the four border distances.
  /// Nearby scenes give equal patterns.
  std::vector<std::int32_t> quantise(const AntigenQuantisation& q) const;

  std::vector<PolarCode> dogs;   ///< sorted by id
  std::vector<PolarCode> sheep;  ///< sorted by id
  PolarCode zone;                ///< centre of the safety zone (id 0)
  double zone_radius_m = 0.0;
  /// Distance to the +x, -x, +y, -y borders (m).
  std::array<double, 4> border_distance_m{{0, 0, 0, 0}};
};

/// Polar code of `p` seen from `origin` (world-frame azimuth).
PolarCode polar_code(std::uint32_t id, const Eigen::Vector2d& origin, const Eigen::Vector2d& p);

}  // namespace immune_core
