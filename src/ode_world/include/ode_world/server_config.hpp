// Configuration of the `ode_world` executable: which world, which robots at start, which clock.
// The world itself is configured by a world YAML (world_config.hpp) the server file points at.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ode_world/world.hpp"
#include "ode_world/world_config.hpp"

namespace ode_world {

enum class ClockMode { kLockstep, kRealtime };

struct SpawnSpec {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  std::string model;  // empty: the world's default model
};

struct ServerConfig {
  WorldConfig world;
  ClockMode clock = ClockMode::kLockstep;
  double command_deadline_s = 1.0;  // lockstep: wall-clock wait for one tick's commands
  double startup_timeout_s = 30.0;  // lockstep: wait for expected controllers before tick 0
  double republish_s = 0.05;        // lockstep: WorldState resent while waiting
  double realtime_factor = 1.0;     // realtime: sim seconds per wall second
  // Both clocks: publish tick 0 only after a WorldControl START and once the state and event
  // writers have matched readers of control_participant (within startup_timeout_s), so a
  // recorder that matched every writer first misses nothing of the episode.
  bool wait_for_start = false;
  std::uint64_t max_ticks = 0;                      // 0: until stopped
  std::vector<std::uint32_t> expected_controllers;  // robot ids lockstep waits for at start
  std::vector<SpawnSpec> robots;
  // Set by the command line (ode_world --session, --control-from), not the file:
  std::uint32_t session_id = 0;     // WorldState.session_id; 0: a random one
  std::string control_participant;  // GUID of the only participant obeyed; empty: any
};

// Loads a server YAML; a relative `world:` path is resolved against the file's directory.
// Throws ConfigError "file:line:column: key: problem" (or the world file's own error).
ServerConfig load_server_config(const std::string& path);
ServerConfig parse_server_config(const std::string& yaml_text, const std::string& source_name,
                                 const std::string& base_dir);

}  // namespace ode_world
