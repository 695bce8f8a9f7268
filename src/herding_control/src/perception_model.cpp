#include "herding_control/perception_model.hpp"

#include <cmath>
#include <random>

namespace herding_control {

namespace {
std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  std::uint64_t h = splitmix(a);
  h = splitmix(h ^ b);
  h = splitmix(h ^ c);
  return splitmix(h ^ d);
}

bool PerceptionModel::detect(const WorldSnapshot& world, const RobotSnapshot& self,
                             const RobotSnapshot& r, const PerceptionConfig& config, bool noisy,
                             Detection* det) const {
  const Eigen::Vector2d d = r.position_m - self.position_m;
  double distance_m = d.norm();
  if (distance_m > config.detection_range_m) return false;
  *det = Detection{r.id, r.role, r.position_m, r.alive};
  if (noisy) {
    // One stream per (observer, tick, target): independent of order and of other robots.
    std::mt19937_64 rng(mix_seed(seed_, self.id, world.tick, r.id));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(rng) < config.dropout_probability) return false;
    double bearing_rad = std::atan2(d.y(), d.x());
    if (config.bearing_noise_std_rad > 0.0) {
      bearing_rad += std::normal_distribution<double>(0.0, config.bearing_noise_std_rad)(rng);
    }
    if (config.distance_noise_std_m > 0.0) {
      distance_m += std::normal_distribution<double>(0.0, config.distance_noise_std_m)(rng);
      distance_m = std::max(0.0, distance_m);
    }
    det->position_m = self.position_m +
                      distance_m * Eigen::Vector2d(std::cos(bearing_rad), std::sin(bearing_rad));
  }
  return true;
}

namespace {
bool is_noisy(const PerceptionConfig& config) {
  return config.bearing_noise_std_rad > 0.0 || config.distance_noise_std_m > 0.0 ||
         config.dropout_probability > 0.0;
}
}  // namespace

std::vector<Detection> PerceptionModel::perceive(const WorldSnapshot& world,
                                                 std::uint32_t observer_id,
                                                 const PerceptionConfig& config) const {
  std::vector<Detection> out;
  const RobotSnapshot* self = world.find(observer_id);
  if (self == nullptr) return out;
  const bool noisy = is_noisy(config);
  Detection det;
  for (const RobotSnapshot& r : world.robots) {
    if (r.id != observer_id && detect(world, *self, r, config, noisy, &det)) out.push_back(det);
  }
  return out;
}

std::vector<Detection> PerceptionModel::perceive(const NeighbourGrid& grid,
                                                 std::uint32_t observer_id,
                                                 const PerceptionConfig& config,
                                                 std::vector<std::size_t>* scratch) const {
  const WorldSnapshot& world = grid.world();
  // A grid that reaches less far than this observer sees cannot answer for it.
  if (!(config.detection_range_m <= grid.reach_m())) return perceive(world, observer_id, config);
  std::vector<Detection> out;
  const RobotSnapshot* self = world.find(observer_id);
  if (self == nullptr) return out;
  const bool noisy = is_noisy(config);
  grid.candidates(self->position_m, scratch);
  out.reserve(scratch->size());  // at most every candidate: one allocation
  Detection det;
  for (std::size_t i : *scratch) {
    const RobotSnapshot& r = world.robots[i];
    if (r.id != observer_id && detect(world, *self, r, config, noisy, &det)) out.push_back(det);
  }
  return out;
}

}  // namespace herding_control
