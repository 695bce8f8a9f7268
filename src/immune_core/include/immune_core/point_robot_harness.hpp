// A kinematic point-robot world (no physics) for tests, benchmarks and quick experiments:
// dogs run DogStrategy objects, sheep run SheepModel objects, signals reach peers a tick later.
//
// Per step: every live dog decides on the state of the previous step with the peer signals of
// the previous step, then every sheep decides; then all move (speed-clipped, Euler), overlaps
// are pushed apart, robots are clamped into the arena, and sheep that reach the safety zone are
// penned (frozen there) when pen_sheep_in_zone is set.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "immune_core/strategy.hpp"
#include "immune_core/types.hpp"

namespace immune_core {

struct HarnessConfig {
  double dt_s = 0.02;  ///< 50 Hz
  double dog_max_speed_mps = 0.5;
  double sheep_max_speed_mps = 0.35;
  double robot_radius_m = 0.0375;  ///< MiroSot robot, 7.5 cm
  double dog_perception_range_m = 10.0;
  double sheep_perception_range_m = 10.0;
  bool pen_sheep_in_zone = true;
  bool resolve_overlaps = true;
  ArenaBounds arena;
  SafetyZone zone;
  std::vector<CircleObstacle> obstacles;
};

class PointRobotHarness {
 public:
  using DecisionHook =
      std::function<void(std::uint32_t dog_id, const Observation&, const Decision&)>;

  explicit PointRobotHarness(const HarnessConfig& config = {});

  void add_dog(std::uint32_t id, const Eigen::Vector2d& position_m,
               std::unique_ptr<DogStrategy> strategy);
  void add_sheep(std::uint32_t id, const Eigen::Vector2d& position_m,
                 std::unique_ptr<SheepModel> model);
  /// Takes a dog out of the world (its signals stop at once).
  void remove_dog(std::uint32_t id);

  void step();
  /// Steps until every sheep is penned/in the zone or max_time_s passes; true on success.
  bool run_until_all_in_zone(double max_time_s);

  bool all_sheep_in_zone() const;
  bool sheep_in_zone(std::uint32_t id) const;
  Eigen::Vector2d dog_position(std::uint32_t id) const;
  Eigen::Vector2d sheep_position(std::uint32_t id) const;
  const Decision& last_decision(std::uint32_t dog_id) const;
  DogStrategy& dog_strategy(std::uint32_t id);
  /// Time at which a sheep was penned (negative if never).
  double sheep_in_zone_time_s(std::uint32_t id) const;

  double time_s() const { return time_s_; }
  std::uint64_t tick() const { return tick_; }
  const HarnessConfig& config() const { return config_; }
  /// Called after every decision of every dog.
  void set_decision_hook(DecisionHook hook) { hook_ = std::move(hook); }

  /// The observation dog `id` gets now (perception-filtered).
  Observation observe_dog(std::uint32_t id) const;

 private:
  struct Dog {
    std::uint32_t id;
    Eigen::Vector2d position_m;
    Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
    std::unique_ptr<DogStrategy> strategy;
    Decision last;
  };
  struct Sheep {
    std::uint32_t id;
    Eigen::Vector2d position_m;
    Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
    std::unique_ptr<SheepModel> model;
    bool penned = false;
    double penned_time_s = -1.0;
  };
  Dog* find_dog(std::uint32_t id);
  const Dog* find_dog(std::uint32_t id) const;
  const Sheep* find_sheep(std::uint32_t id) const;
  void clamp(Eigen::Vector2d* p) const;

  HarnessConfig config_;
  std::vector<Dog> dogs_;
  std::vector<Sheep> sheep_;
  std::vector<PeerSignal> signals_;  ///< broadcast last step
  std::uint64_t tick_ = 0;
  double time_s_ = 0.0;
  DecisionHook hook_;
};

}  // namespace immune_core
