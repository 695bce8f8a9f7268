// Serves a World over DDS (herding_msgs): WorldState, Clock, ArenaInfo and EpisodeEvent out,
// VelocityCommand and WorldControl in, with the lockstep protocol of docs/architecture.md or on
// the wall clock. This is the only part of ode_world that knows DDS.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "herding_dds/participant.hpp"
#include "ode_world/server_config.hpp"
#include "ode_world/world.hpp"

namespace ode_world {

struct ServerStats {
  std::uint64_t ticks = 0;
  std::uint64_t deadline_misses = 0;  // lockstep ticks stepped without every command
  std::uint64_t commands_applied = 0;
  std::uint64_t stale_commands = 0;   // answered an older tick
  std::uint64_t future_commands = 0;  // stamped with a tick not reached yet
  std::uint64_t unknown_robot_commands = 0;
  std::uint64_t controllers_lost = 0;
  std::uint64_t controls_applied = 0;  // WorldControl actions
  std::uint64_t controls_rejected = 0;
  std::uint64_t foreign_controls = 0;  // WorldControl from a participant not obeyed
  std::uint64_t foreign_commands = 0;  // a robot's command from a second writer
  // A robot's command from a writer not of its identity (dog_<id>, sheep): a valid key of
  // another robot (docs/reliability.md, "One identity per robot").
  std::uint64_t wrong_identity_commands = 0;
  double physics_s = 0.0;  // wall time inside World::step_control_period, all ticks
};

class WorldServer {
 public:
  WorldServer(const ServerConfig& config, const herding_dds::Participant& participant);
  ~WorldServer();
  WorldServer(const WorldServer&) = delete;
  WorldServer& operator=(const WorldServer&) = delete;

  // Runs until max_ticks or stop(); returns what happened. Throws on DDS errors.
  ServerStats run();
  // Thread-safe: ends run() at the next wake-up.
  void stop();
  // Between two run()s (a process kept across the episodes of a batch): the next episode of
  // `config`, in a new ODE world built as a new process would build it, on the same DDS
  // entities, which stay matched with the agents' and the runner's. Counters start over.
  // Throws what the World constructor throws for a bad configuration.
  void start_episode(const ServerConfig& config);

  const World& world() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ode_world
