#include "herding_control/sheep_brain.hpp"

#include <algorithm>
#include <cmath>

#include "immune_core/registry.hpp"

namespace herding_control {

SheepBrain::SheepBrain(std::vector<std::uint32_t> robot_ids, const ModelFactory& make_model,
                       const AgentConfig& config)
    : ids_(std::move(robot_ids)),
      perception_(mix_seed(config.seed, 0x5EE9ULL)),
      faults_(config.perception, config.faults, mix_seed(config.seed, 0x5EE9ULL, 1)),
      controller_(config.control),
      default_dt_s_(config.control.default_dt_s) {
  for (std::uint32_t id : ids_) models_[id] = make_model(id);
  sheep_perceive_sheep_ = std::any_of(models_.begin(), models_.end(),
                                      [](const auto& m) { return m.second->perceives_sheep(); });
}

std::unique_ptr<SheepBrain> SheepBrain::make(std::vector<std::uint32_t> robot_ids,
                                             const AgentConfig& config) {
  return std::make_unique<SheepBrain>(
      std::move(robot_ids),
      [&](std::uint32_t id) {
        return make_seeded_sheep_model(config.sheep_model, config.seed, id);
      },
      config);
}

void SheepBrain::reset() {
  for (auto& kv : models_) kv.second->reset();
  last_time_s_ = -1.0;
}

immune_core::SheepObservation SheepBrain::observe(std::uint32_t id, const WorldSnapshot& world,
                                                  const ArenaConfig& arena, double dt_s) const {
  return observe(id, world, arena, dt_s, nullptr);
}

immune_core::SheepObservation SheepBrain::observe(std::uint32_t id, const WorldSnapshot& world,
                                                  const ArenaConfig& arena, double dt_s,
                                                  const NeighbourGrid* grid) const {
  immune_core::SheepObservation obs;
  obs.self_id = id;
  obs.arena = arena;
  obs.time_s = world.time_s;
  obs.dt_s = dt_s;
  const RobotSnapshot* self = world.find(id);
  if (self == nullptr) return obs;
  obs.position_m = self->position_m;
  obs.velocity_mps =
      self->linear_mps * Eigen::Vector2d(std::cos(self->yaw_rad), std::sin(self->yaw_rad));
  const PerceptionConfig config = faults_.perception_at(world.time_s);
  const std::vector<Detection> seen = grid ? perception_.perceive(*grid, id, config, &candidates_)
                                           : perception_.perceive(world, id, config);
  for (const Detection& d : seen) {
    if (!d.alive) continue;
    if (d.role == Role::kDog) {
      obs.dogs.push_back({d.id, d.position_m});
    } else {
      obs.sheep.push_back({d.id, d.position_m});
    }
  }
  return obs;
}

std::vector<RobotCommand> SheepBrain::decide(const WorldSnapshot& world, const ArenaConfig& arena,
                                             const std::vector<immune_core::PeerSignal>&,
                                             std::vector<immune_core::PeerSignal>*) {
  double dt_s = default_dt_s_;
  if (last_time_s_ >= 0.0 && world.time_s > last_time_s_ && world.time_s - last_time_s_ < 1.0) {
    dt_s = world.time_s - last_time_s_;
  }
  last_time_s_ = world.time_s;
  // Every sheep looks a short way: the robots round each are found on one grid of the tick
  // (each sheep against every robot was a third of a 10 + 1000 episode's CPU). Sheep that
  // react to dogs alone look for dogs alone (the neighbour search of a dense flock was an
  // eighth of a 10 + 1000 episode's CPU, for detections the paper's sheep never read).
  const NeighbourGrid grid(world, faults_.perception_at(world.time_s).detection_range_m,
                           !sheep_perceive_sheep_);
  std::vector<RobotCommand> out;
  out.reserve(ids_.size());
  for (std::uint32_t id : ids_) {
    RobotCommand c{id, {}};
    const RobotSnapshot* self = world.find(id);
    if (self != nullptr && self->alive) {
      const Eigen::Vector2d v =
          models_.at(id)->desired_velocity(observe(id, world, arena, dt_s, &grid));
      if (v.allFinite()) c.twist = controller_.track_velocity(self->yaw_rad, v);
    }
    out.push_back(c);
  }
  return out;
}

std::unique_ptr<immune_core::SheepModel> make_seeded_sheep_model(const BehaviourConfig& model,
                                                                 std::uint64_t seed,
                                                                 std::uint32_t id) {
  if (model.params.count("seed") == 0) {
    immune_core::Parameters params = model.params;
    params["seed"] = static_cast<double>(mix_seed(seed, id) % 1000003ULL);
    try {
      return immune_core::make_sheep_model(model.name, params);
    } catch (const immune_core::ParameterError& e) {
      if (e.key() != "seed") throw;  // the model takes no seed: build it without one
    }
  }
  return immune_core::make_sheep_model(model.name, model.params);
}

}  // namespace herding_control
