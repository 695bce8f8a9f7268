// One dog: perception -> immune_core::DogStrategy -> heading controller, plus the signals it
// broadcasts. Free of DDS, so tests drive it directly.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "herding_control/agent_config.hpp"
#include "herding_control/fault_schedule.hpp"
#include "herding_control/heading_controller.hpp"
#include "herding_control/perception_model.hpp"
#include "herding_control/robot_controller.hpp"
#include "immune_core/strategy.hpp"

namespace herding_control {

class DogBrain : public RobotController {
 public:
  DogBrain(std::uint32_t robot_id, std::unique_ptr<immune_core::DogStrategy> strategy,
           const AgentConfig& config);
  // The dog the agent configuration describes: config.strategy from the registry (plugins
  // loaded), as dog_agent and the in-process engine both build it, its memory base loaded from
  // config.memory.load_dir. Throws std::invalid_argument for an unknown strategy, a refused
  // parameter, or a memory it cannot load (or a strategy without one).
  static std::unique_ptr<DogBrain> make(std::uint32_t robot_id, const AgentConfig& config);

  // A dog missing from the world or failed (alive false) stands still and broadcasts an empty
  // allocation signal (a heartbeat: peers still hear it every tick and it claims no sheep).
  // A strategy that broadcasts nothing (greedy) sends the heartbeat too, carrying the sheep it
  // decided on, so whoever listens (the runner's metrics) learns its allocation from the bus.
  std::vector<RobotCommand> decide(const WorldSnapshot& world, const ArenaConfig& arena,
                                   const std::vector<immune_core::PeerSignal>& peers,
                                   std::vector<immune_core::PeerSignal>* signals) override;
  const std::vector<std::uint32_t>& robot_ids() const override { return ids_; }
  bool exchanges_signals() const override { return true; }
  void reset() override { strategy_->reset(); }
  // Saves the memory base to config.memory.save_dir/dog_<id>.memory (if set).
  void finish() override;
  // The strategy's memory base; nullptr for a strategy without one.
  const immune_core::MemoryBase* memory() const { return strategy_->memory_base(); }
  static std::string memory_file(const std::string& dir, std::uint32_t robot_id);

  // The observation built for the last decision (perception applied) and the decision.
  immune_core::Observation observe(const WorldSnapshot& world, const ArenaConfig& arena) const;
  const immune_core::Decision& last_decision() const { return last_decision_; }
  immune_core::DogStrategy& strategy() { return *strategy_; }

 private:
  std::vector<std::uint32_t> ids_;
  std::unique_ptr<immune_core::DogStrategy> strategy_;
  PerceptionModel perception_;
  FaultSchedule faults_;
  HeadingController controller_;
  double robot_radius_m_;
  std::string memory_save_dir_;
  immune_core::Decision last_decision_;
};

}  // namespace herding_control
