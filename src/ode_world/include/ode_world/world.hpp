// An ODE world of differential-drive robots on an arena, stepped by the caller. No DDS and no
// threads: a lockstep server publishes robot_states() for tick k, calls set_command() for each
// command tagged k, then step_control_period(); a real-time server calls the same on a timer.
// Same configuration, seed and call sequence give bit-identical trajectories.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "herding_geometry/arena.hpp"
#include "herding_geometry/role.hpp"
#include "ode_world/diff_drive.hpp"
#include "ode_world/robot_model.hpp"
#include "ode_world/world_config.hpp"

namespace ode_world {

// The workspace's one Role (herding_geometry); to_string(Role) comes with it.
using herding_geometry::Role;

enum class DriveState : std::uint8_t {
  kDriving,  // following the last accepted command
  kBraking,  // no command yet, command timed out, or last command rejected
  kFailed,   // marked failed: wheels locked, commands ignored, still a physical obstacle
};
const char* to_string(DriveState state);

// Thrown by spawn/despawn/set_failed for an unknown or duplicate id, unknown model or a pose
// outside the field, and by the constructor for a bad configuration or model.
class WorldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Pose and velocity of the robot's root link frame, REP-103 world frame, SI units.
struct RobotState {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;        // counter-clockwise from +x, in (-pi, pi]
  double linear_mps = 0.0;     // along the robot's heading
  double angular_radps = 0.0;  // about +z
  DriveState drive = DriveState::kBraking;
  bool failed() const { return drive == DriveState::kFailed; }
  std::uint64_t commands_rejected = 0;
  std::uint64_t command_timeouts = 0;
  std::uint64_t physics_resets = 0;  // times the state diverged and the robot was reset
  bool asleep = false;               // at rest and auto-disabled (not simulated until woken)
};

// Mass properties of a spawned robot as ODE holds them (read back from the bodies).
struct MassReport {
  double total_mass_kg = 0.0;
  double root_mass_kg = 0.0;
  std::array<double, 6> root_inertia_kgm2{};  // ixx, iyy, izz, ixy, ixz, iyz about the CoM
  std::size_t body_count = 0;
  std::size_t joint_count = 0;
};

enum class LogLevel { kInfo, kWarning, kError };
using LogSink = std::function<void(LogLevel, const std::string&)>;

// Process-wide count of ODE's benign "LCP internal error, s <= 0" messages (degenerate
// pivots ODE recovers from), which are counted instead of printed.
std::uint64_t ode_lcp_warning_count();

class World {
 public:
  // Loads every configured robot model (or the shipped MiroSot URDF). Throws WorldError,
  // ModelError or ConfigError on bad input.
  explicit World(const WorldConfig& config);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Warnings (rejected commands, timeouts) go here; the default writes to stderr.
  void set_log_sink(LogSink sink);

  // Adds a model under a name usable by spawn(); throws WorldError if the name exists.
  void add_model(const std::string& name, RobotModel model);
  const RobotModel& model(const std::string& name = "") const;

  // Places a robot with its root link at (x, y) on the floor, heading yaw. It brakes until its
  // first command. model: a configured model name; empty uses the default.
  void spawn(std::uint32_t id, Role role, double x_m, double y_m, double yaw_rad,
             const std::string& model = "");
  // Moves a robot to (x, y, yaw) at rest, keeping id, role, counters and failed state; a
  // driving robot brakes until its next command. Same checks as spawn except overlap.
  void place(std::uint32_t id, double x_m, double y_m, double yaw_rad);
  void despawn(std::uint32_t id);
  // The robot stops (wheels locked) and stays as an obstacle; commands are then rejected.
  void set_failed(std::uint32_t id);
  bool has_robot(std::uint32_t id) const;
  std::size_t robot_count() const;

  // Sets the body twist a robot follows from the next physics step on. Rejected commands
  // (kNotFinite, kOutOfRange) brake the robot and log a warning.
  CommandStatus set_command(std::uint32_t id, double linear_mps, double angular_radps);

  // Advances one control period: physics_rate / control_rate physics steps.
  void step_control_period();

  std::uint64_t tick() const;           // control periods stepped so far
  std::uint64_t physics_steps() const;  // physics steps so far
  double time_s() const;                // simulated time
  double physics_dt_s() const;
  double control_period_s() const;

  // All robots sorted by id.
  std::vector<RobotState> robot_states() const;
  std::optional<RobotState> robot_state(std::uint32_t id) const;
  MassReport mass_report(std::uint32_t id) const;

  const herding_geometry::Arena& arena() const;
  const WorldConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ode_world
