// What an agent process does around its RobotController on every tick, transport aside: it
// hears the peers' ImmuneSignals (communication-loss faults applied), picks the signals a tick
// is decided on (each live peer's newest before it, from dogs of this world only), runs the
// controller and stamps what it broadcasts. herding_agents' AgentRuntime drives it from DDS;
// experiment_runner's in-process engine drives it directly, so both paths run the same code on
// the same inputs (ARGoS's controller, which neither knows nor cares what carries its data).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "herding_control/agent_config.hpp"
#include "herding_control/fault_schedule.hpp"
#include "herding_control/peer_tracker.hpp"
#include "herding_control/robot_controller.hpp"
#include "herding_control/world_snapshot.hpp"
#include "immune_core/types.hpp"

namespace herding_control {

class ControllerHost {
 public:
  struct Answer {
    std::vector<RobotCommand> commands;            // one per controlled robot, in robot_ids order
    std::vector<immune_core::PeerSignal> signals;  // to broadcast, stamped (sender, tick)
    // Peers' signals kept from the controller because their sender is no dog of this world.
    std::vector<std::uint32_t> unknown_senders;
    // Controlled robots missing from the world: they are told to stop.
    std::vector<std::uint32_t> absent_robots;
    // Non-empty when the controller threw: every robot is told to stop, nothing is broadcast.
    // Worded alike for both engines, which end the episode `error` with it (issue 28):
    // "dog strategy 'NAME' (robot 1) threw at tick 7: WHAT".
    std::string error;
  };

  ControllerHost(const AgentConfig& config, std::unique_ptr<RobotController> controller);

  // A peer's signal of tick signal.tick arrived; `tick_time_s` is that tick's sim time (the
  // fault windows are in sim time). Communication loss may withhold it from the controller,
  // but it still counts as heard. Own signals are ignored. True when its sender just joined.
  bool hear(const immune_core::PeerSignal& signal, double tick_time_s);
  // The sender is gone (its writer lost liveliness): no decision depends on it any more.
  bool forget(std::uint32_t sender);
  // A new world session whose first tick is `tick`: per-episode state is forgotten.
  void start_session(std::uint64_t tick);

  // Decides `world.tick`.
  Answer answer(const WorldSnapshot& world, const ArenaConfig& arena);

  const PeerTracker& peers() const { return tracker_; }
  RobotController& controller() { return *controller_; }
  const std::vector<std::uint32_t>& robot_ids() const { return controller_->robot_ids(); }
  bool exchanges_signals() const { return controller_->exchanges_signals(); }
  // The first controlled robot: a dog's own id, the sender of its signals.
  std::uint32_t self_id() const { return self_id_; }

 private:
  std::unique_ptr<RobotController> controller_;
  std::string behaviour_;  // "dog strategy 'immune'", "sheep model 'paper'", for Answer::error
  std::uint32_t self_id_;
  FaultSchedule faults_;
  PeerTracker tracker_;
  std::vector<immune_core::PeerSignal> peers_;  ///< answer()'s signals of the peers, reused
};

}  // namespace herding_control
