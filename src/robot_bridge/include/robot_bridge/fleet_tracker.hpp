// What the bridge knows about each robot's pose: from vision frames (UDP robots) or from
// Odometry/PoseStamped (ROS 2 robots). Estimates body velocities from successive camera
// detections, and marks a robot not alive when it went unseen for stale_frames camera frames
// or for stale_timeout_s (the camera itself may go silent).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "robot_bridge/fleet_config.hpp"
#include "robot_bridge/wire_frames.hpp"

namespace robot_bridge {

struct TrackedRobot {
  std::uint32_t id = 0;
  Role role = Role::kSheep;
  Transport transport = Transport::kUdp;
  bool seen = false;   // ever measured
  bool alive = false;  // measured recently enough
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double linear_mps = 0.0;
  double angular_radps = 0.0;
  double stamp_s = 0.0;          // measurement time (capture time for vision), bridge clock
  double received_s = 0.0;       // when the bridge received it
  std::uint32_t last_frame = 0;  // camera frame of the last detection
};

struct TrackerCounters {
  std::uint64_t detections = 0;
  std::uint64_t unknown_id = 0;       // detections of ids not in the fleet
  std::uint64_t duplicate_id = 0;     // second detection of an id in one frame (ignored)
  std::uint64_t wrong_transport = 0;  // a detection of a ROS 2 robot (ignored)
  std::uint64_t went_stale = 0;       // alive -> not alive transitions
  std::uint64_t not_finite = 0;       // ROS 2 poses with NaN/inf (ignored)
};

class FleetTracker {
 public:
  FleetTracker(const std::vector<RobotConfig>& robots, int stale_frames, double stale_timeout_s);

  // One vision frame (already checked for sequence). capture_time_s is on the bridge clock.
  void on_vision_frame(const VisionFrame& frame, double capture_time_s, double now_s);
  // One ROS 2 pose measurement; velocities when the source gives them (Odometry).
  void on_pose(std::uint32_t robot_id, double x_m, double y_m, double yaw_rad,
               std::optional<double> linear_mps, std::optional<double> angular_radps, double now_s);
  // Applies the time-based staleness bound.
  void refresh(double now_s);

  const std::vector<TrackedRobot>& robots() const { return robots_; }
  const TrackedRobot* robot(std::uint32_t id) const;
  const TrackerCounters& counters() const { return counters_; }

 private:
  TrackedRobot* find(std::uint32_t id);
  void mark_stale(TrackedRobot* r);

  std::vector<TrackedRobot> robots_;
  std::vector<std::uint32_t> seen_in_frame_;  // scratch
  int stale_frames_;
  double stale_timeout_s_;
  TrackerCounters counters_;
};

}  // namespace robot_bridge
