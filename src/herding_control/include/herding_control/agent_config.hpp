// The agent YAML file (docs/agents.md): one format for dog_agent and sheep_agent.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "herding_config/config_error.hpp"
#include "herding_config/map_schema.hpp"

namespace herding_control {

// A bad configuration: what() reads "<file>:<line>:<column>: <key>: <what was expected>", the
// error of every configuration file of the workspace.
using ConfigError = herding_config::ConfigError;

// How a robot sees the others (Section 4.1: azimuth and distance of what is in range).
struct PerceptionConfig {
  double detection_range_m = 10.0;     // robots farther than this are not seen
  double bearing_noise_std_rad = 0.0;  // Gaussian noise on the world-frame azimuth
  double distance_noise_std_m = 0.0;   // Gaussian noise on the distance
  double dropout_probability = 0.0;    // each detection is missed with this probability
};

// Heading controller and speed limits of a differential-drive robot.
struct ControlConfig {
  double max_linear_mps = 0.5;
  double max_angular_radps = 6.0;
  double heading_gain = 5.0;           // angular = heading_gain * heading error (rad/s per rad)
  double position_gain = 2.0;          // target point: desired speed = gain * distance (1/s)
  double arrival_tolerance_m = 0.005;  // target point closer than this: stop
  bool allow_reverse = true;           // drive backwards when the goal is behind
  double default_dt_s = 0.02;          // control period until two WorldStates give one
  double robot_radius_m = 0.0375;      // failed robots become obstacles of this radius
};

// Bus and lockstep timing.
struct CommConfig {
  double liveliness_lease_s = 0.5;    // offered on the ImmuneSignal and VelocityCommand writers
  double peer_wait_timeout_s = 0.05;  // lockstep: longest wait for a peer's previous-tick signal
  // Lockstep, tick 1: longest wait for a peer's tick-0 signal, which a reader that matched the
  // peer's writer a moment before gets only with the writer's next heartbeat (issue 28).
  double first_peer_wait_s = 0.05;
  double resend_interval_s = 0.05;  // a republished WorldState tick is re-answered this often
  double warn_interval_s = 1.0;     // rate limit of bad-input warnings (per kind)
  // Lockstep start barrier: the dogs of the episode (this one may be listed too). A dog holds
  // its answer to the first tick until it hears every other one on the bus (their signal
  // writers live), at most startup_peer_wait_s, so that whether a peer's first signal counts at
  // tick 1 does not depend on how fast discovery was. Empty: no barrier.
  std::vector<std::uint32_t> start_with_dogs;
  double startup_peer_wait_s = 5.0;
  // Also held (as long, at most) until the VelocityCommand writer has matched this many
  // readers: experiment_runner asks for 2, the world and its recorder, so that the recording
  // has the commands of the first ticks too (a reader that matches late never gets what was
  // written before). 0: no wait.
  std::uint32_t command_readers = 0;
  // Dogs: likewise until the ImmuneSignal writer has matched, besides the other dogs of
  // start_with_dogs, this many readers (experiment_runner asks for 1, its recorder, whose
  // per-dog decision figures come from these signals and would miss the first ones).
  std::uint32_t signal_readers = 0;
  // The world session this agent belongs to (the agents' --session, which experiment_runner
  // hands out per episode): WorldStates of any other session, and any writer but the first
  // of this one, are dropped. 0: follow whatever world publishes (a restart is a new session).
  std::uint32_t session_id = 0;
  // Every robot of the world this agent is in, those joining later too (experiment_runner
  // writes the scenario's): a WorldState of more robots, or of one not listed, is refused
  // before any robot of it is read, counted and warned about (issue 28: a rogue's flood of
  // 3000-robot states on an unsecured bus). Empty: any robots (a fleet of unknown size).
  std::vector<std::uint32_t> world_robots;
  std::string stats_path;  // the agents' --stats: counters as JSON at exit; empty: none
  // The agents' --exit-with-world: run() returns once the world it followed has left the bus
  // (no WorldState writer matched any more), as a hand-started agent should when the world
  // ends. Off for experiment_runner's agents, which it stops, and which must outlive a
  // restarted world.
  bool exit_with_world = false;
};

// A timed fault window [start_s, end_s) in sim time (WorldState stamp).
struct FaultWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  double signal_drop_rate = 0.0;  // probability an incoming peer signal is withheld
  // Perception while the window is active; fields not given keep the base value.
  bool has_detection_range = false, has_bearing_noise = false, has_distance_noise = false,
       has_dropout = false;
  PerceptionConfig perception;
};

// A strategy (dogs) or sheep model by registry name with its parameter map.
struct BehaviourConfig {
  std::string name;
  std::map<std::string, double> params;
};

// A dog's immune memory base across episodes (docs/agents.md): loaded from
// load_dir/dog_<id>.memory when the dog is made, saved to save_dir/dog_<id>.memory when its
// episode ends (RobotController::finish). Empty: fresh, not kept.
struct MemoryConfig {
  std::string load_dir, save_dir;
};

struct AgentConfig {
  std::string source = "<defaults>";  // file name, for messages
  std::uint64_t seed = 1;
  BehaviourConfig strategy{"immune", {}};
  BehaviourConfig sheep_model{"paper", {}};
  std::vector<std::string> plugins;  // shared libraries that register strategies or models
  PerceptionConfig perception;
  ControlConfig control;
  CommConfig comm;
  std::vector<FaultWindow> faults;  // sorted by start_s
  MemoryConfig memory;
};

// The keys of the perception section and the speed limits of the control section, with their
// one set of types and ranges, declared on a schema being read: an agent file and a scenario's
// team sections (herding_scenario) read them through these, so the two cannot accept different
// values. Inside a fault window (`window`), each key given also marks its field as overridden
// once the schema has been read (mark_perception_overrides).
herding_config::MapSchema& perception_keys(herding_config::MapSchema& schema,
                                           PerceptionConfig* perception);
void mark_perception_overrides(const herding_config::Node& section, FaultWindow* window);
herding_config::MapSchema& speed_limit_keys(herding_config::MapSchema& schema,
                                            ControlConfig* control);

// Parses `text` (the file content); `file` is used in messages. Throws ConfigError.
AgentConfig parse_agent_config(const std::string& text, const std::string& file = "<string>");
// Reads and parses a file. Throws ConfigError (also for an unreadable file).
AgentConfig load_agent_config(const std::string& path);

}  // namespace herding_control
