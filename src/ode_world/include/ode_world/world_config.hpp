// Configuration of a World, in code or from YAML (load_world_config). Every field has a
// documented default; the YAML loader rejects unknown keys instead of ignoring them.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "herding_config/config_error.hpp"
#include "herding_geometry/arena.hpp"
#include "ode_world/robot_model.hpp"

namespace ode_world {

// Thrown by load_world_config (and every other configuration reader of the workspace);
// what() is "file:line:column: key: problem", the key a dotted path such as "physics.rate_hz".
using ConfigError = herding_config::ConfigError;

// kExact: dWorldStep (direct LCP per island: exact, symmetric) for islands of up to
// exact_island_max_robots robots, dWorldQuickStep for bigger piles (the direct solver's cost
// grows with the cube of an island's rows). kQuick: dWorldQuickStep everywhere (iterative SOR:
// cost linear in rows x iterations, approximate).
enum class Solver { kExact, kQuick };

// How a robot is simulated. kWheeled: its URDF's bodies and joints, carried by its wheel hinges'
// motors through wheel-floor friction (wheel slip, tipping, the URDF's masses per link).
// kPlanar: one rigid body per robot (the URDF's total mass and yaw inertia, its chassis shapes)
// held on the floor plane by ODE's plane-2D joint, whose motors follow the commanded twist with
// at most the force the wheels can put down: no floor contacts and no wheel joints, about a
// quarter of the solver rows per robot. Robot-robot and robot-wall contacts are the same boxes
// in both; a dense flock is where the difference in cost shows (docs/ode_world.md, "Planar
// robots"), the way ARGoS offers a 2-D dynamics engine beside its 3-D one.
enum class RobotDynamics { kWheeled, kPlanar };

struct PhysicsConfig {
  double rate_hz = 1000.0;        // physics steps per simulated second
  double control_rate_hz = 50.0;  // control ticks per simulated second (rate_hz / this: integer)
  Solver solver = Solver::kExact;
  int solver_iterations = 10;  // dWorldQuickStep iterations (kQuick only)
  double gravity_mps2 = 9.81;
  std::uint64_t seed = 1;  // seeds ODE's constraint-reordering RNG (kQuick only)
  // Robots at rest (speed < 2 mm/s, 0.02 rad/s) for auto_disable_time_s are taken out of the
  // step until a new command or a contact with a moving robot wakes them.
  bool auto_disable = true;
  double auto_disable_time_s = 0.25;
  // kExact only: islands (robots linked by contacts) of more robots than this are stepped with
  // QuickStep, because the exact solver's cost grows with the cube of an island's rows.
  int exact_island_max_robots = 2;
  RobotDynamics robot_dynamics = RobotDynamics::kWheeled;
};

// Contact softness as a spring-damper, converted to ERP/CFM for the step size so that it does
// not change with the physics rate. Friction of a pair is the smaller of the two coefficients.
struct ContactConfig {
  double wheel_mu = 1.0;   // rubber tyre
  double caster_mu = 0.0;  // skid: frictionless (saves 2 solver rows per robot, see docs)
  double body_mu = 0.3;    // chassis plastic
  double floor_mu = 1.0;
  double wall_mu = 0.3;
  double stiffness_npm = 5.0e4;  // N/m per contact
  double damping_nspm = 100.0;   // N s/m per contact
  int max_contacts = 4;          // per colliding geom pair (wheel/floor and skid/floor give 1)
};

struct DriveConfig {
  double command_timeout_s = 0.5;  // brake when no command arrived for this long
  double reject_factor = 1.5;      // reject commands beyond this x the robot's limits
};

struct ModelConfig {
  std::string urdf_path;
  WheelJointNames wheels;  // empty: find the wheel joints in the model
};

struct WorldConfig {
  PhysicsConfig physics;
  ContactConfig contact;
  DriveConfig drive;
  herding_geometry::ArenaConfig arena;
  // Robot models by name; default_model names the one spawn() uses when none is given.
  // Empty models: {"mirosot": the URDF shipped in share/ode_world/urdf}.
  std::map<std::string, ModelConfig> models;
  std::string default_model = "mirosot";
};

// Path of the shipped MiroSot URDF: $ODE_WORLD_SHARE_DIR/urdf/mirosot_robot.urdf if that
// variable is set, else the installed share directory.
std::string default_robot_urdf_path();

// Loads a YAML world configuration. Relative URDF paths are resolved against the directory of
// the YAML file. Throws ConfigError naming file, line, column and key.
WorldConfig load_world_config(const std::string& path);
// Same from text; source_name stands for the file in messages, base_dir resolves URDF paths.
WorldConfig parse_world_config(const std::string& yaml_text, const std::string& source_name,
                               const std::string& base_dir);

}  // namespace ode_world
