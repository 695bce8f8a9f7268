// A robot's perception (Section 4.1): it knows the azimuth and distance of the robots within
// its detection range, with Gaussian noise on both and random missed detections.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "herding_control/agent_config.hpp"
#include "herding_control/neighbour_grid.hpp"
#include "herding_control/world_snapshot.hpp"

namespace herding_control {

struct Detection {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // world frame, noisy
  bool alive = true;
};

class PerceptionModel {
 public:
  // `seed` makes the noise reproducible: the draws depend only on (seed, observer, tick,
  // robot id), not on call order, so a re-answered tick sees exactly the same scene.
  explicit PerceptionModel(std::uint64_t seed) : seed_(seed) {}

  // Every robot other than `observer_id` that `config` lets the observer see, in id order.
  // An observer missing from `world` sees nothing.
  std::vector<Detection> perceive(const WorldSnapshot& world, std::uint32_t observer_id,
                                  const PerceptionConfig& config) const;
  // The same, looking only at the robots `grid` finds round the observer (the sheep process's
  // many short-sighted observers; a grid that reaches less far than config's range falls back
  // to every robot). `scratch` holds the candidates between calls.
  std::vector<Detection> perceive(const NeighbourGrid& grid, std::uint32_t observer_id,
                                  const PerceptionConfig& config,
                                  std::vector<std::size_t>* scratch) const;

 private:
  // Whether `self` sees `r` under `config`, and where (*det): perceive()'s test of one robot.
  bool detect(const WorldSnapshot& world, const RobotSnapshot& self, const RobotSnapshot& r,
              const PerceptionConfig& config, bool noisy, Detection* det) const;

  std::uint64_t seed_;
};

// A 64-bit mix of several values (splitmix64 steps): the project's order-free random streams.
std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b, std::uint64_t c = 0, std::uint64_t d = 0);

}  // namespace herding_control
