// Plain, validated copies of what the world publishes (WorldState, ArenaInfo): what the
// perception model, the brains and the tests work on, free of DDS types.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "herding_geometry/role.hpp"
#include "immune_core/types.hpp"

namespace herding_control {

// The workspace's one Role (herding_geometry).
using herding_geometry::Role;

struct RobotSnapshot {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  bool alive = true;
};

struct WorldSnapshot {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::uint32_t session_id = 0;
  std::vector<RobotSnapshot> robots;  // sorted by id, ids unique, every pose finite
  const RobotSnapshot* find(std::uint32_t id) const;
};

struct ArenaSnapshot {
  immune_core::ArenaBounds bounds;
  immune_core::SafetyZone zone;
  std::vector<immune_core::CircleObstacle> obstacles;
};

}  // namespace herding_control
