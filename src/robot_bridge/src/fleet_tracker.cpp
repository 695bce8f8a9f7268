#include "robot_bridge/fleet_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "herding_geometry/angle.hpp"

namespace robot_bridge {

using herding_geometry::wrap_angle;

FleetTracker::FleetTracker(const std::vector<RobotConfig>& robots, int stale_frames,
                           double stale_timeout_s)
    : stale_frames_(stale_frames), stale_timeout_s_(stale_timeout_s) {
  for (const RobotConfig& rc : robots) {
    TrackedRobot r;
    r.id = rc.id;
    r.role = rc.role;
    r.transport = rc.transport;
    robots_.push_back(r);
  }
  std::sort(robots_.begin(), robots_.end(),
            [](const TrackedRobot& a, const TrackedRobot& b) { return a.id < b.id; });
}

TrackedRobot* FleetTracker::find(std::uint32_t id) {
  const auto it = std::lower_bound(robots_.begin(), robots_.end(), id,
                                   [](const TrackedRobot& r, std::uint32_t i) { return r.id < i; });
  return it != robots_.end() && it->id == id ? &*it : nullptr;
}

const TrackedRobot* FleetTracker::robot(std::uint32_t id) const {
  return const_cast<FleetTracker*>(this)->find(id);
}

void FleetTracker::mark_stale(TrackedRobot* r) {
  if (r->alive) ++counters_.went_stale;
  r->alive = false;
  r->linear_mps = 0.0;
  r->angular_radps = 0.0;
}

void FleetTracker::on_vision_frame(const VisionFrame& frame, double capture_time_s, double now_s) {
  seen_in_frame_.clear();
  for (const Detection& d : frame.detections) {
    TrackedRobot* r = find(d.robot_id);
    if (!r) {
      ++counters_.unknown_id;
      continue;
    }
    if (r->transport != Transport::kUdp) {
      ++counters_.wrong_transport;
      continue;
    }
    if (std::find(seen_in_frame_.begin(), seen_in_frame_.end(), d.robot_id) !=
        seen_in_frame_.end()) {
      ++counters_.duplicate_id;
      continue;
    }
    seen_in_frame_.push_back(d.robot_id);
    ++counters_.detections;
    const double yaw = wrap_angle(d.yaw_rad);
    const double dt = capture_time_s - r->stamp_s;
    if (r->alive && dt > 1e-6) {
      // Finite differences, projected on the heading, lightly low-passed against noise.
      const double vx = (d.x_m - r->x_m) / dt;
      const double vy = (d.y_m - r->y_m) / dt;
      const double mid_yaw = r->yaw_rad + 0.5 * wrap_angle(yaw - r->yaw_rad);
      const double v = vx * std::cos(mid_yaw) + vy * std::sin(mid_yaw);
      const double w = wrap_angle(yaw - r->yaw_rad) / dt;
      constexpr double kAlpha = 0.5;
      r->linear_mps += kAlpha * (v - r->linear_mps);
      r->angular_radps += kAlpha * (w - r->angular_radps);
    } else {
      r->linear_mps = 0.0;
      r->angular_radps = 0.0;
    }
    r->x_m = d.x_m;
    r->y_m = d.y_m;
    r->yaw_rad = yaw;
    r->stamp_s = capture_time_s;
    r->received_s = now_s;
    r->last_frame = frame.frame_number;
    r->seen = true;
    r->alive = true;
  }
  for (TrackedRobot& r : robots_) {
    if (r.transport != Transport::kUdp || !r.alive) continue;
    const auto missed =
        static_cast<std::int64_t>(static_cast<std::int32_t>(frame.frame_number - r.last_frame));
    if (missed >= stale_frames_) mark_stale(&r);
  }
  refresh(now_s);
}

void FleetTracker::on_pose(std::uint32_t robot_id, double x_m, double y_m, double yaw_rad,
                           std::optional<double> linear_mps, std::optional<double> angular_radps,
                           double now_s) {
  TrackedRobot* r = find(robot_id);
  if (!r) {
    ++counters_.unknown_id;
    return;
  }
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad) ||
      (linear_mps && !std::isfinite(*linear_mps)) ||
      (angular_radps && !std::isfinite(*angular_radps))) {
    ++counters_.not_finite;
    return;
  }
  const double yaw = wrap_angle(yaw_rad);
  const double dt = now_s - r->stamp_s;
  if (linear_mps && angular_radps) {
    r->linear_mps = *linear_mps;
    r->angular_radps = *angular_radps;
  } else if (r->alive && dt > 1e-6) {
    const double v = ((x_m - r->x_m) * std::cos(yaw) + (y_m - r->y_m) * std::sin(yaw)) / dt;
    r->linear_mps += 0.5 * (v - r->linear_mps);
    r->angular_radps += 0.5 * (wrap_angle(yaw - r->yaw_rad) / dt - r->angular_radps);
  }
  r->x_m = x_m;
  r->y_m = y_m;
  r->yaw_rad = yaw;
  r->stamp_s = now_s;
  r->received_s = now_s;
  r->seen = true;
  r->alive = true;
  ++counters_.detections;
}

void FleetTracker::refresh(double now_s) {
  for (TrackedRobot& r : robots_) {
    if (r.alive && now_s - r.received_s > stale_timeout_s_) mark_stale(&r);
  }
}

}  // namespace robot_bridge
