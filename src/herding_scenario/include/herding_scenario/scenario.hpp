// A scenario file (scenarios/*.yaml, format in docs/scenarios.md): arena, safety zone, robot
// model, robots (fixed poses or random placement regions), dog strategies and sheep model
// with their parameters, perception, control limits, clocks, episode limits and timed events.
// Loading is strict: an unknown key, a wrong type, a missing field or an impossible value is a
// ScenarioError naming file, line and key, and nothing starts.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "herding_config/config_error.hpp"
#include "herding_control/agent_config.hpp"
#include "herding_geometry/arena.hpp"
#include "herding_geometry/role.hpp"

namespace herding_scenario {

// what(): "<file>:<line>:<column>: <key>: <message>": the error of every configuration file of
// the workspace, so a world file named by a scenario fails the same way.
using ScenarioError = herding_config::ConfigError;

// The workspace's one Role (herding_geometry); to_string(Role) comes with it.
using herding_geometry::Role;

struct Pose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// A placement region: the workspace's one rectangle (herding_geometry).
using Region = herding_geometry::Rect;

struct RobotSpec {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  std::string name;              // "D1", "S2": figure labels; default role letter + index
  std::optional<Pose> pose;      // fixed start pose, or
  std::optional<Region> region;  // uniform random position (and yaw) per seed
  bool present_at_start = true;  // false: joins by a spawn event
  int line = 0;
};

// The agents' own configuration types (herding_control), with their one set of key ranges: a
// scenario's team section is read by the same schema functions as an agent file's.
using BehaviourSpec = herding_control::BehaviourConfig;

struct TeamSpec {
  std::string strategy;  // dogs: default strategy name; sheep: model name
  // Parameters per strategy/model name; --strategy S picks params[S] (empty if absent).
  std::map<std::string, std::map<std::string, double>> params;
  herding_control::PerceptionConfig perception;
  // The speed limits only (control.max_linear_mps, max_angular_radps); the runner sets the
  // control period and robot radius from the clock and the robot model.
  herding_control::ControlConfig control;
  BehaviourSpec behaviour(const std::string& override_name = "") const;
};

// kKillAgent: the agent process of a robot dies (SIGKILL over DDS); both engines end the
// episode child_failed at that tick (docs/reliability.md, issue 28's fault model).
enum class EventKind { kFail, kRevive, kSpawn, kDespawn, kCommLoss, kSensorNoise, kKillAgent };
const char* to_string(EventKind kind);

struct EventSpec {
  double at_s = 0.0;
  EventKind kind = EventKind::kFail;
  std::uint32_t robot_id = 0;  // fail, revive, spawn, despawn, kill_agent
  // comm_loss / sensor_noise: a window [at_s, at_s + duration_s).
  double duration_s = 0.0;
  double drop_rate = 0.0;  // comm_loss: probability a peer signal is lost
  std::optional<double> detection_range_m, bearing_noise_std_rad, distance_noise_std_m,
      dropout_probability;  // sensor_noise: replaced perception values
  int line = 0;
};

// Random layout per seed beyond robot regions (the `placement:` section): where the safety zone
// may be, and the clearances every placement keeps.
struct PlacementSpec {
  std::optional<Region> zone_region;    // the zone's centre, uniform in here per seed
  double min_separation_m = 0.0;        // robot centres apart; 0: two radii + 2 cm
  double dog_sheep_separation_m = 0.0;  // a dog's centre from every sheep's at the start
  double sheep_zone_clearance_m = 0.0;  // a sheep's edge this far outside the zone's edge
  double wall_clearance_m = 0.0;        // a sampled robot's edge this far inside the walls
  int line = 0;
};

struct Scenario {
  std::string source;  // file path (for messages)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  // The workspace's one arena type, the MiroSot field by default. Obstacles of the default
  // height (the file gives none); the safety zone as written: scenario_for_seed() draws it.
  herding_geometry::ArenaConfig arena;
  PlacementSpec placement;
  std::string robot_urdf;  // empty: ode_world's shipped MiroSot model
  // The URDF's drive wheel joints; empty: ode_world finds the two wheels itself.
  std::string left_wheel_joint, right_wheel_joint;
  // ode_world's physics.robot_dynamics: "wheeled" (the URDF's wheels on the floor) or "planar"
  // (one body per robot on the floor plane; cheaper for dense flocks).
  std::string robot_dynamics = "wheeled";
  // ode_world's physics.solver: "exact" (the default: dWorldStep for islands of up to two
  // robots, QuickStep for bigger piles) or "quick" (QuickStep everywhere, solver_iterations
  // sweeps: several times cheaper for wheeled robots, approximate; docs/performance.md).
  std::string physics_solver = "exact";
  int solver_iterations = 10;
  // Strategy plugins, loaded when the scenario is (their names are checked with the built-ins):
  // a path made absolute against the scenario's folder, or a bare file name that dlopen() finds
  // through LD_LIBRARY_PATH. Handed to the agents as strategy.plugins.
  std::vector<std::string> plugins;
  double robot_radius_m = 0.0375;
  std::vector<RobotSpec> robots;  // sorted by id
  TeamSpec dogs, sheep;
  // dogs.memory: the immune memory base's folders (dog_<id>.memory), absolute; empty: none.
  std::string memory_load_dir, memory_save_dir;
  // 200 Hz with ode_world's exact solver drives like 1 kHz (ode_world's driving tests pass at 1 kHz
  // and 250 Hz) at about 7x the speed: docs/performance.md, ode_world.
  double physics_rate_hz = 200.0;
  double control_rate_hz = 50.0;
  double time_limit_s = 60.0;
  double hold_time_s = 1.0;
  double border_margin_m = 0.02;  // a robot this close to a wall counts as a border contact
  std::string engine = "ode";     // in-process engine: "ode" (physics) or "point" (kinematic)
  bool pen_sheep = false;         // point engine: freeze sheep on entering the zone
  // Fixed start poses shifted by up to this much (uniform in a disc) and given a random yaw,
  // per seed: Monte Carlo around the paper's positions. 0: exactly as written.
  double start_jitter_m = 0.0;
  std::vector<EventSpec> events;  // sorted by at_s

  std::vector<const RobotSpec*> dogs_list() const;
  std::vector<const RobotSpec*> sheep_list() const;
  const RobotSpec* find(std::uint32_t id) const;
  // The absolute folder of `source`, against which relative paths in the file resolve.
  std::string base_dir() const;
  // robot_urdf resolved against base_dir(); empty when the scenario names none.
  std::string robot_urdf_path() const;
};

// Loads and validates; throws ScenarioError. Loads the scenario's plugins, and checks every
// strategy and sheep model name and parameter against immune_core's registry, so a typo is an
// error naming its line before any process starts.
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name);
class StrategyChoiceError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// For a strategy picked on the command line (--strategy, --strategies): throws
// StrategyChoiceError naming `option` when no dog strategy has that name, or when the
// scenario's dogs.params for it do not fit it.
void check_dog_strategy(const Scenario& s, const std::string& name, const std::string& option);

}  // namespace herding_scenario
