#include "herding_control/dog_brain.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "immune_core/memory_base.hpp"
#include "immune_core/registry.hpp"

namespace herding_control {

DogBrain::DogBrain(std::uint32_t robot_id, std::unique_ptr<immune_core::DogStrategy> strategy,
                   const AgentConfig& config)
    : ids_{robot_id},
      strategy_(std::move(strategy)),
      perception_(mix_seed(config.seed, robot_id)),
      faults_(config.perception, config.faults, mix_seed(config.seed, robot_id, 1)),
      controller_(config.control),
      robot_radius_m_(config.control.robot_radius_m) {}

std::unique_ptr<DogBrain> DogBrain::make(std::uint32_t robot_id, const AgentConfig& config) {
  auto brain = std::make_unique<DogBrain>(
      robot_id, immune_core::make_dog_strategy(config.strategy.name, config.strategy.params),
      config);
  brain->memory_save_dir_ = config.memory.save_dir;
  const bool keeps = !config.memory.load_dir.empty() || !config.memory.save_dir.empty();
  immune_core::MemoryBase* memory = brain->strategy_->memory_base();
  if (keeps && memory == nullptr) {
    throw std::invalid_argument("strategy '" + config.strategy.name +
                                "' has no memory base to load or save (memory: in " +
                                config.source + ")");
  }
  if (!config.memory.load_dir.empty()) {
    try {
      memory->load(memory_file(config.memory.load_dir, robot_id));
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string(e.what()) + " (memory.load in " + config.source +
                                  ")");
    }
  }
  return brain;
}

std::string DogBrain::memory_file(const std::string& dir, std::uint32_t robot_id) {
  return dir + "/dog_" + std::to_string(robot_id) + ".memory";
}

void DogBrain::finish() {
  immune_core::MemoryBase* memory = strategy_->memory_base();
  if (memory_save_dir_.empty() || memory == nullptr) return;
  std::filesystem::create_directories(memory_save_dir_);
  memory->save(memory_file(memory_save_dir_, ids_.front()));
}

immune_core::Observation DogBrain::observe(const WorldSnapshot& world,
                                           const ArenaConfig& arena) const {
  immune_core::Observation obs;
  const std::uint32_t id = ids_.front();
  obs.tick = world.tick;
  obs.time_s = world.time_s;
  obs.self_id = id;
  obs.arena = arena;
  const RobotSnapshot* self = world.find(id);
  if (self == nullptr) return obs;
  obs.position_m = self->position_m;
  obs.yaw_rad = self->yaw_rad;
  obs.velocity_mps =
      self->linear_mps * Eigen::Vector2d(std::cos(self->yaw_rad), std::sin(self->yaw_rad));
  const std::vector<Detection> seen =
      perception_.perceive(world, id, faults_.perception_at(world.time_s));
  obs.sheep.reserve(seen.size());  // one allocation, not one per doubling
  for (const Detection& d : seen) {
    if (!d.alive) {
      // A failed robot stays in the way.
      obs.failed_robots.push_back({d.position_m.x(), d.position_m.y(), robot_radius_m_});
    } else if (d.role == Role::kDog) {
      obs.dogs.push_back({d.id, d.position_m});
    } else {
      obs.sheep.push_back({d.id, d.position_m});
    }
  }
  return obs;
}

std::vector<RobotCommand> DogBrain::decide(const WorldSnapshot& world, const ArenaConfig& arena,
                                           const std::vector<immune_core::PeerSignal>& peers,
                                           std::vector<immune_core::PeerSignal>* signals) {
  const std::uint32_t id = ids_.front();
  RobotCommand command{id, {}};
  const RobotSnapshot* self = world.find(id);
  immune_core::Decision decision;
  if (self != nullptr && self->alive) {
    const immune_core::Observation obs = observe(world, arena);
    decision = strategy_->decide(obs, peers);
    if (decision.has_velocity && decision.velocity_mps.allFinite()) {
      command.twist = controller_.track_velocity(self->yaw_rad, decision.velocity_mps);
    } else if (decision.has_target && decision.target_m.allFinite()) {
      command.twist = controller_.track_point(self->position_m, self->yaw_rad, decision.target_m);
    }
  }
  if (signals != nullptr) {
    for (immune_core::PeerSignal s : decision.signals) {
      s.sender = id;  // whatever the strategy wrote, the signal is ours and of this tick
      s.tick = world.tick;
      signals->push_back(std::move(s));
    }
    if (decision.signals.empty()) {
      immune_core::PeerSignal heartbeat;
      heartbeat.sender = id;
      heartbeat.tick = world.tick;
      heartbeat.level = immune_core::SignalLevel::kAllocation;
      heartbeat.target_sheep_id = decision.target_sheep_id;
      signals->push_back(heartbeat);
    }
  }
  last_decision_ = std::move(decision);
  return {command};
}

}  // namespace herding_control
