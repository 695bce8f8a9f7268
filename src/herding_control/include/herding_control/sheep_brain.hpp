// Many sheep in one process: perception -> one immune_core::SheepModel per robot -> heading
// controller.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "herding_control/agent_config.hpp"
#include "herding_control/fault_schedule.hpp"
#include "herding_control/heading_controller.hpp"
#include "herding_control/perception_model.hpp"
#include "herding_control/robot_controller.hpp"
#include "immune_core/strategy.hpp"

namespace herding_control {

class SheepBrain : public RobotController {
 public:
  using ModelFactory = std::function<std::unique_ptr<immune_core::SheepModel>(std::uint32_t id)>;
  // `make_model` is called once per robot id (so each sheep has its own state and stream).
  SheepBrain(std::vector<std::uint32_t> robot_ids, const ModelFactory& make_model,
             const AgentConfig& config);
  // The sheep the agent configuration describes: config.sheep_model for every robot, each
  // seeded by make_seeded_sheep_model, as sheep_agent and the in-process engine both build
  // them. Throws std::invalid_argument for an unknown model or a refused parameter.
  static std::unique_ptr<SheepBrain> make(std::vector<std::uint32_t> robot_ids,
                                          const AgentConfig& config);

  // A sheep missing from the world or failed is told to stand still.
  std::vector<RobotCommand> decide(const WorldSnapshot& world, const ArenaConfig& arena,
                                   const std::vector<immune_core::PeerSignal>& peers,
                                   std::vector<immune_core::PeerSignal>* signals) override;
  const std::vector<std::uint32_t>& robot_ids() const override { return ids_; }
  bool exchanges_signals() const override { return false; }
  void reset() override;

  immune_core::SheepObservation observe(std::uint32_t id, const WorldSnapshot& world,
                                        const ArenaConfig& arena, double dt_s) const;

 private:
  // The same, perceiving through `grid` (built on `world`) when it is given.
  immune_core::SheepObservation observe(std::uint32_t id, const WorldSnapshot& world,
                                        const ArenaConfig& arena, double dt_s,
                                        const NeighbourGrid* grid) const;

  std::vector<std::uint32_t> ids_;
  std::map<std::uint32_t, std::unique_ptr<immune_core::SheepModel>> models_;
  bool sheep_perceive_sheep_ = true;  // false: no model reads other sheep; only dogs are sought
  PerceptionModel perception_;
  FaultSchedule faults_;
  HeadingController controller_;
  double default_dt_s_;
  double last_time_s_ = -1.0;
  mutable std::vector<std::size_t> candidates_;  // the grid's answer, kept between sheep
};

// Makes the model `name` for robot `id`: the config's params plus, if the params give no
// "seed" and the model accepts one, seed = mix of the config seed and the id.
std::unique_ptr<immune_core::SheepModel> make_seeded_sheep_model(const BehaviourConfig& model,
                                                                 std::uint64_t seed,
                                                                 std::uint32_t id);

}  // namespace herding_control
