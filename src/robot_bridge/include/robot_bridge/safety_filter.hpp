// Always-on safety between the agents' commands and the fleet. Pure logic on an injected
// clock (seconds), so every rule is testable without timing races:
//  - rejection: NaN/infinite commands, or beyond reject_factor x the limits, are refused and
//    the robot brakes (as a fresh zero command);
//  - limits: |linear| and |angular| clamped to the robot's maxima, then rate limited by its
//    acceleration limits (speeding up or slowing down, so a reversal is smooth);
//  - watchdog: zero velocity once command_timeout_s passed since the last fresh command;
//  - geofence: a robot outside the fence may turn in place and drive back in, nothing else;
//  - no measurement: a robot whose pose is unknown or stale is stopped;
//  - e-stop: latched; every robot stopped until cleared, and after clearing a robot moves
//    again only on a command received after the clear.
// Stops (watchdog, geofence, e-stop, no measurement, rejection) take effect at once instead
// of ramping down: a ramp would keep a robot moving past the event that called for the stop.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "robot_bridge/fleet_config.hpp"

namespace robot_bridge {

enum class CommandVerdict : std::uint8_t {
  kAccepted,
  kClamped,       // accepted, scaled to the limits
  kUnknownRobot,  // no such robot in the fleet: ignored
  kNotFinite,     // rejected, robot brakes
  kOutOfRange,    // rejected, robot brakes
};
const char* to_string(CommandVerdict verdict);

enum class StopReason : std::uint8_t {
  kNone,           // driving the (limited) command
  kNoCommand,      // no fresh command since start or since the e-stop was cleared
  kWatchdog,       // last fresh command older than command_timeout_s
  kRejected,       // last command was rejected
  kEStop,          // emergency stop latched
  kGeofence,       // outside the geofence and not heading back in
  kNoMeasurement,  // pose unknown or stale
};
const char* to_string(StopReason reason);

struct SafeCommand {
  std::uint32_t robot_id = 0;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  StopReason reason = StopReason::kNoCommand;
};

struct SafetyCounters {
  std::uint64_t accepted = 0;
  std::uint64_t clamped = 0;
  std::uint64_t unknown_robot = 0;
  std::uint64_t not_finite = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t watchdog_stops = 0;  // transitions into kWatchdog
  std::uint64_t geofence_stops = 0;  // transitions into kGeofence
  std::uint64_t estops = 0;          // times the e-stop was engaged
};

class SafetyFilter {
 public:
  SafetyFilter(const SafetyConfig& config, const std::vector<RobotConfig>& robots);

  // A new command from an agent at now_s.
  CommandVerdict submit(std::uint32_t robot_id, double linear_mps, double angular_radps,
                        double now_s);
  // Latest pose of a robot; nullopt when unknown or stale.
  struct Pose {
    double x_m;
    double y_m;
    double yaw_rad;
  };
  void set_pose(std::uint32_t robot_id, const std::optional<Pose>& pose);

  void set_estop(bool engaged, double now_s);
  bool estop_engaged() const { return estop_; }

  // The command every robot should follow at now_s (sorted by id). The acceleration limit
  // uses the time since the previous update (capped at max_dt_s).
  const std::vector<SafeCommand>& update(double now_s);
  const std::vector<SafeCommand>& last_output() const { return output_; }
  const SafetyCounters& counters() const { return counters_; }

 private:
  struct Slot {
    RobotConfig config;
    bool have_command = false;
    bool rejected = false;
    double linear_mps = 0.0;
    double angular_radps = 0.0;
    double command_time_s = 0.0;
    std::optional<Pose> pose;
  };
  Slot* find(std::uint32_t robot_id);

  SafetyConfig config_;
  std::vector<Slot> slots_;
  std::vector<SafeCommand> output_;
  SafetyCounters counters_;
  bool estop_ = false;
  double estop_cleared_s_ = -1e300;
  std::optional<double> last_update_s_;
  static constexpr double kMaxDtS = 0.1;
};

}  // namespace robot_bridge
